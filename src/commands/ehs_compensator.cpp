#include "commands/ehs_compensator.hpp"

#include <fstream>
#include <string>
#include <vector>

#include "csv.hpp"
#include "errors.hpp"
#include "number_format.hpp"
#include "output_file.hpp"
#include "param_schema.hpp"

namespace ehctl::cli {

namespace {

// The compensator block in the parameter-file format, each key's comment saying how
// it was obtained.
void write_ehs_compensator(const ParamOptions& params, const friction::LugreParams<double>& lugre,
                           const std::vector<std::string>& header, const std::string& how,
                           const std::string& out) {
  auto store = load_parameters(params, "ehs");
  store->values().ehs.options.controller.compensator = lugre;
  write_text_file(out, store->schema().to_yaml(
                           "controller.compensator", header, [&](const ParamSchema::Field& f) {
                             const auto bracket = f.comment.find(']');
                             return (bracket == std::string::npos
                                         ? f.comment
                                         : f.comment.substr(0, bracket + 1)) +
                                    ", " + how;
                           }));
}

}  // namespace

void identify_rig_ehs(const ParamOptions& params, const std::string& out) {
  check_outputs({{"--out", out}});
  auto store = load_parameters(params, "ehs");
  const sim::EhsRigCompensator c =
      sim::identify_ehs_rig(store->values().ehs.identification_options());
  write_ehs_compensator(
      params, c.lugre,
      {"ehctl identify rig ehs: paper B 3.2 on the simulated rig, spring unhooked,",
       "friction = (p1 - p2)*A - m*a from the pressure sensors and the encoder only.",
       "Steady part (f_c, f_s, v_s, sigma2): " + std::to_string(c.steady_runs) +
           " constant-velocity runs, " + std::to_string(c.steady_damped) +
           " re-run with the damping loop, " + std::to_string(c.steady_left_out) + " left out.",
       "sigma0, sigma1: constant-acceleration start-ups; rms residual positive " +
           format_double(c.dynamic_rms_positive) + " N, negative " +
           format_double(c.dynamic_rms_negative) + " N.",
       "Use it with ehctl sim --compensator FILE (or --params FILE)."},
      "identified on the simulated rig (ehctl identify rig ehs)", out);
}

std::string write_rig_ehs_compensator(const ParamOptions& params, const std::string& out) {
  sim::EhsScenarioOptions options;
  const std::string source = use_rig_ehs_compensator(options, params, "");
  write_ehs_compensator(params, options.controller.compensator, {"ehctl hil: " + source},
                        "identified on the simulated rig (ehctl identify rig ehs)", out);
  return source;
}

friction::LugreParams<double> read_ehs_compensator(const std::string& file) {
  // Named as what it is for (the parameter loader below would call it a parameter file).
  if (!std::ifstream(file)) throw InputError(file + ": cannot open compensator file for reading");
  ParamOptions only_file;
  only_file.file = file;
  const auto store = load_parameters(only_file, "ehs");
  return store->values().ehs.options.controller.compensator;
}

std::string use_rig_ehs_compensator(sim::EhsScenarioOptions& options, const ParamOptions& params,
                                    const std::string& compensator_file) {
  if (!compensator_file.empty()) {
    options.controller.compensator = read_ehs_compensator(compensator_file);
    return "file " + compensator_file;
  }
  const auto store = load_parameters(params, "ehs");
  const sim::EhsRigCompensator c =
      sim::cached_ehs_rig_compensator(store->values().ehs.identification_options());
  options.controller.compensator = c.lugre;
  return c.source;
}

}  // namespace ehctl::cli
