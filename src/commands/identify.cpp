// ehctl identify four-line|lugre-steady|lugre-dynamic --data IN.csv [--params F] [--set K=V]...
//                [--out FILE.yaml]
// ehctl identify ps-curve [--params F] [--set K=V]... [--out FILE.yaml]
// ehctl identify rig ehb|ehs [--params F] [--set K=V]... --out FILE.yaml
#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

#include "commands/commands.hpp"
#include "commands/identify_ps_curve.hpp"
#include "commands/identify_rig.hpp"
#include "commands/ehs_compensator.hpp"
#include "csv.hpp"
#include "ehctl/identification/identification.hpp"
#include "errors.hpp"
#include "number_format.hpp"
#include "parameters.hpp"

namespace ehctl::cli {
namespace {

struct IdentifyOptions {
  std::string method;
  std::string plant;  // identify rig ehb|ehs
  std::string data;
  std::string out = "-";
  ParamOptions params;
};

// A fit's Status: bad data (too few samples, one direction missing, ...) is the
// user's to fix → exit 2; anything else (no convergence, ...) is a failure → exit 1.
void check_fit(const Status& status, const std::string& method, const std::string& data) {
  if (status) return;
  const std::string message = data + ": identify " + method + ": " +
                              (*status.field() ? std::string(status.field()) + ": " : "") +
                              status.rule() + " (" + to_string(status.code()) + ")";
  if (status.code() == StatusCode::kInvalidInput) throw InputError(message);
  throw RunError(message);
}

// "what [unit]" of a schema comment, followed by `how`.
std::string retag(const std::string& comment, const std::string& how) {
  const auto bracket = comment.find(']');
  return (bracket == std::string::npos ? comment : comment.substr(0, bracket + 1)) + ", " + how;
}

std::string count_line(const std::vector<double>& v) {
  std::size_t positive = 0, negative = 0;
  for (double x : v) {
    if (x > 0) ++positive;
    if (x < 0) ++negative;
  }
  return std::to_string(v.size()) + " samples (" + std::to_string(positive) + " with v > 0, " +
         std::to_string(negative) + " with v < 0)";
}

std::string rms_line(double positive, double negative) {
  return "rms residual: positive " + format_double(positive) + " N, negative " +
         format_double(negative) + " N";
}

// The fitted values must themselves be physical; a fit that produced something else
// failed (exit 1), whatever its status said.
void check_fitted(const ParameterStore& store, const std::string& method) {
  try {
    store.schema().validate();
  } catch (const InputError& e) {
    throw RunError("identify " + method + ": the fitted parameters are not physical: " + e.what());
  }
}

void run_four_line(const IdentifyOptions& options, ParameterStore& store) {
  const CsvTable table = CsvTable::read(options.data);
  table.require_columns({"v", "F"});
  const std::vector<double> v = table.numbers("v");
  const std::vector<double> f = table.numbers("F");
  const auto fit = identification::fit_four_line(v.data(), f.data(), v.size());
  check_fit(fit.status, "four-line", table.path());
  store.values().friction.four_line = fit.params;
  check_fitted(store, "four-line");
  const std::string how = "fitted by ehctl identify four-line from " + table.path();
  write_text_file(
      options.out,
      store.schema().to_yaml(
          "friction.four_line",
          {"ehctl identify four-line: least-squares fit of the four lines (paper A 5.2)",
           "data: " + table.path() + ", " + count_line(v),
           rms_line(fit.rms_residual_positive, fit.rms_residual_negative),
           "Load it with --params FILE."},
          [&](const ParamSchema::Field& field) { return retag(field.comment, how); }));
}

bool is_steady_field(const std::string& key) {
  for (const char* name : {".f_c", ".f_s", ".v_s", ".sigma2"}) {
    const std::string suffix(name);
    if (key.size() > suffix.size() &&
        key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0)
      return true;
  }
  return false;
}

void run_lugre_steady(const IdentifyOptions& options, ParameterStore& store) {
  const CsvTable table = CsvTable::read(options.data);
  table.require_columns({"v", "F"});
  const std::vector<double> v = table.numbers("v");
  const std::vector<double> f = table.numbers("F");
  auto& lugre = store.values().friction.lugre;
  const auto fit = identification::fit_lugre_steady(v.data(), f.data(), v.size(), lugre);
  check_fit(fit.status, "lugre-steady", table.path());
  // Only the steady-state parameters are fitted; sigma0, sigma1 stay as given.
  for (auto [out, in] : {std::pair{&lugre.positive, &fit.params.positive},
                         std::pair{&lugre.negative, &fit.params.negative}}) {
    out->f_c = in->f_c;
    out->f_s = in->f_s;
    out->v_s = in->v_s;
    out->sigma2 = in->sigma2;
  }
  check_fitted(store, "lugre-steady");
  const std::string how = "fitted by ehctl identify lugre-steady from " + table.path();
  write_text_file(
      options.out,
      store.schema().to_yaml(
          "friction.lugre",
          {"ehctl identify lugre-steady: nonlinear least squares of F_ss(v) = sgn(v)*g(v) + "
           "sigma2*v per direction (paper B 3.2)",
           "data: " + table.path() + ", " + count_line(v),
           rms_line(fit.rms_residual_positive, fit.rms_residual_negative) +
               "; iterations: positive " + std::to_string(fit.iterations_positive) + ", negative " +
               std::to_string(fit.iterations_negative),
           "sigma0 and sigma1 are not fitted here (from --params/defaults); fit them with "
           "ehctl identify lugre-dynamic.",
           "Load it with --params FILE."},
          [&](const ParamSchema::Field& field) {
            return retag(field.comment,
                         is_steady_field(field.key) ? how : "not fitted (from --params/defaults)");
          }));
}

void run_lugre_dynamic(const IdentifyOptions& options, ParameterStore& store) {
  const CsvTable table = CsvTable::read(options.data);
  table.require_columns({"run", "t", "v", "F"});
  const std::vector<int> run = table.integers("run");
  const std::vector<double> t = table.numbers("t");
  const std::vector<double> v = table.numbers("v");
  const std::vector<double> f = table.numbers("F");
  for (std::size_t k = 1; k < t.size(); ++k) {
    if (run[k] == run[k - 1] && !(t[k] > t[k - 1])) {
      throw InputError(table.where(k, "t") + ": column 't': " + format_double(t[k]) +
                       " is not greater than the previous time " + format_double(t[k - 1]) +
                       " of run " + std::to_string(run[k]) +
                       " (t must be strictly increasing within a run)");
    }
  }
  auto& lugre = store.values().friction.lugre;
  const auto fit =
      identification::fit_lugre_dynamic(t.data(), v.data(), f.data(), run.data(), t.size(), lugre);
  check_fit(fit.status, "lugre-dynamic", table.path());
  // Only sigma0, sigma1 are fitted; the steady-state part stays as given.
  lugre.positive.sigma0 = fit.params.positive.sigma0;
  lugre.positive.sigma1 = fit.params.positive.sigma1;
  lugre.negative.sigma0 = fit.params.negative.sigma0;
  lugre.negative.sigma1 = fit.params.negative.sigma1;
  check_fitted(store, "lugre-dynamic");
  std::size_t runs = t.empty() ? 0 : 1;
  for (std::size_t k = 1; k < run.size(); ++k) runs += run[k] != run[k - 1] ? 1 : 0;
  const std::string how = "fitted by ehctl identify lugre-dynamic from " + table.path();
  write_text_file(
      options.out,
      store.schema().to_yaml(
          "friction.lugre",
          {"ehctl identify lugre-dynamic: sigma0, sigma1 from constant-acceleration start-up "
           "runs (paper B 3.2)",
           "data: " + table.path() + ", " + std::to_string(runs) + " runs, " + count_line(v),
           rms_line(fit.rms_residual_positive, fit.rms_residual_negative),
           "f_c, f_s, v_s, sigma2 are not fitted here (steady-state part from "
           "--params/defaults).",
           "Load it with --params FILE."},
          [&](const ParamSchema::Field& field) {
            return retag(field.comment,
                         is_steady_field(field.key)
                             ? "not fitted (steady-state part from --params/defaults)"
                             : how);
          }));
}

// The rig experiments of one plant; each writes the compensator's parameter file.
void run_identify_rig(const IdentifyOptions& options) {
  if (!options.data.empty())
    throw InputError("identify rig: --data does not apply (the rig experiments are simulated)");
  if (options.out == "-" || options.out.empty())
    throw InputError("identify rig " + options.plant + ": needs --out FILE");
  if (options.plant == "ehb") return identify_rig_ehb(options.params, options.out);
  if (options.plant == "ehs") return identify_rig_ehs(options.params, options.out);
  throw InputError("identify rig '" + options.plant + "': the rigs are ehb, ehs");
}

void run_identify(const IdentifyOptions& options) {
  check_outputs({{"--out", options.out}});
  if (options.method == "ps-curve") return run_identify_ps_curve(options.params, options.out);
  if (options.method == "rig") return run_identify_rig(options);
  if (!options.plant.empty())
    throw InputError("identify " + options.method + ": unexpected argument '" + options.plant + "'");
  if (options.data.empty()) throw InputError("identify " + options.method + ": needs --data IN.csv");
  static const std::vector<
      std::pair<std::string, void (*)(const IdentifyOptions&, ParameterStore&)>>
      methods = {{"four-line", &run_four_line},
                 {"lugre-steady", &run_lugre_steady},
                 {"lugre-dynamic", &run_lugre_dynamic}};
  for (const auto& [name, run] : methods) {
    if (name != options.method) continue;
    auto store = load_parameters(options.params);
    run(options, *store);
    return;
  }
  throw InputError("unknown identification '" + options.method +
                   "' (valid: four-line, lugre-steady, lugre-dynamic, ps-curve, rig)");
}

}  // namespace

void register_identify_command(CLI::App& app) {
  auto options = std::make_shared<IdentifyOptions>();
  CLI::App* command = app.add_subcommand(
      "identify",
      "Fit friction parameters to measurements, or measure the EHB's P-S curve; print them as "
      "a YAML parameter file");
  command
      ->add_option("method", options->method,
                   "what to fit: four-line | lugre-steady | lugre-dynamic (from --data), ps-curve, "
                   "or rig (the simulated rig's experiments, then ehb | ehs)")
      ->required()
      ->type_name("METHOD");
  command->add_option("plant", options->plant, "with rig: ehb (paper A 5.2) | ehs (paper B 3.2)")
      ->type_name("PLANT");
  command->add_option("--data", options->data, "input CSV (columns below); '-' = standard input; not for ps-curve, rig")
      ->type_name("IN.csv");
  command->add_option("--out", options->out, "write the YAML here instead of standard output")
      ->type_name("FILE.yaml");
  add_param_options(*command, options->params);
  command->footer(
      "Input columns (a header line names them; order free, extra columns ignored):\n"
      "  four-line     v,F        constant-velocity samples: v [m/s], friction F [N] (signed)\n"
      "  lugre-steady  v,F        as four-line; fits f_c, f_s, v_s, sigma2 per direction,\n"
      "                           starting from friction.lugre of --params/defaults\n"
      "  lugre-dynamic run,t,v,F  constant-acceleration start-up runs: run index (integer),\n"
      "                           t [s] increasing within a run, v [m/s], F [N]; fits sigma0,\n"
      "                           sigma1 with f_c, f_s, v_s, sigma2 from --params/defaults\n"
      "  ps-curve      (no data)  runs paper A 4.2's P-S experiment on the simulated brake\n"
      "                           (--params/--set plant.*): backup braking, slow push-rod\n"
      "                           ramp; fits the idle stroke and the quadratic of\n"
      "                           controller.map (the map the controller uses)\n"
      "  rig ehb       no data: paper A 5.2's sweep on the simulated EHB rig (master cylinder\n"
      "                vented, PI velocity loop, +-5..100 mm/s, 5 runs each; identification.*\n"
      "                keys), four lines fitted; --out gets controller.compensator.*, the file\n"
      "                `ehctl sim|hil --compensator` takes\n"
      "  rig ehs       no --data: runs paper B 3.2's constant-velocity and constant-\n"
      "                acceleration experiments on the simulated rig (sensors only) and\n"
      "                writes controller.compensator (use with ehctl sim --compensator)\n"
      "Output: only the fitted model's block (friction.four_line or friction.lugre) in the\n"
      "parameter-file format, with the RMS residuals as comments; usable as --params.\n"
      "Exit status: 2 for bad input (file, columns, cells, or data a fit cannot use, e.g. no\n"
      "samples in one direction); 1 when the fit fails on usable data (no convergence, or\n"
      "fitted values that fail validation).");
  command->callback([options] { run_identify(*options); });
}

}  // namespace ehctl::cli
