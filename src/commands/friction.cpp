// ehctl friction --model NAME --velocity IN.csv --out OUT.csv [--params FILE] [--set K=V]...
#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

#include "commands/commands.hpp"
#include "csv.hpp"
#include "ehctl/friction/friction.hpp"
#include "errors.hpp"
#include "number_format.hpp"
#include "parameters.hpp"

namespace ehctl::cli {
namespace {

struct FrictionOptions {
  std::string model;
  std::string velocity;
  std::string out;
  ParamOptions params;
};

struct Trajectory {
  std::vector<double> t;
  std::vector<double> v;
};

Trajectory read_trajectory(const std::string& path) {
  const CsvTable table = CsvTable::read(path);
  table.require_columns({"t", "v"});
  Trajectory trajectory{table.numbers("t"), table.numbers("v")};
  for (std::size_t k = 1; k < trajectory.t.size(); ++k) {
    if (!(trajectory.t[k] > trajectory.t[k - 1])) {
      throw InputError(table.where(k, "t") + ": column 't': " + format_double(trajectory.t[k]) +
                       " is not greater than the previous time " +
                       format_double(trajectory.t[k - 1]) + " (t must be strictly increasing)");
    }
  }
  return trajectory;
}

// Row k: F(t_k) from z(t_k) and v_k, then z steps over t_{k+1} − t_k (v_k held).
// The last row has no next time, so its state is not stepped.
template <typename Model, typename StateColumn>
void simulate(const Model& model, const Trajectory& in, CsvWriter& out, StateColumn state_column) {
  auto state = model.initial_state();
  const std::size_t n = in.t.size();
  for (std::size_t k = 0; k < n; ++k) {
    const double force = model.force(state, in.v[k]);
    state_column(out, in.t[k], in.v[k], force, state);
    if (k + 1 < n) model.step(state, in.v[k], in.t[k + 1] - in.t[k]);
  }
}

template <typename Model>
void run_static(const Model& model, const Trajectory& in, const std::string& out_path) {
  CsvWriter out(out_path, {"t", "v", "F"});
  simulate(model, in, out,
           [](CsvWriter& w, double t, double v, double f, const auto&) { w.row({t, v, f}); });
  out.close();
}

void run_lugre(const friction::Lugred& model, const Trajectory& in, const std::string& out_path) {
  CsvWriter out(out_path, {"t", "v", "F", "z"});
  simulate(model, in, out,
           [](CsvWriter& w, double t, double v, double f, const friction::Lugred::State& s) {
             w.row({t, v, f, s.z});
           });
  out.close();
}

struct ModelEntry {
  const char* name;
  void (*run)(const Parameters&, const Trajectory&, const std::string&);
};

const std::vector<ModelEntry>& models() {
  static const std::vector<ModelEntry> entries = {
      {"coulomb-viscous",
       [](const Parameters& p, const Trajectory& in, const std::string& out) {
         run_static(friction::CoulombViscousd(p.friction.coulomb_viscous), in, out);
       }},
      {"tustin",
       [](const Parameters& p, const Trajectory& in, const std::string& out) {
         run_static(friction::Tustind(p.friction.tustin), in, out);
       }},
      {"four-line",
       [](const Parameters& p, const Trajectory& in, const std::string& out) {
         run_static(friction::FourLined(p.friction.four_line), in, out);
       }},
      {"lugre",
       [](const Parameters& p, const Trajectory& in, const std::string& out) {
         run_lugre(friction::Lugred(p.friction.lugre), in, out);
       }},
      {"lugre-steady",
       [](const Parameters& p, const Trajectory& in, const std::string& out) {
         run_static(friction::LugreSteadyd(p.friction.lugre), in, out);
       }},
  };
  return entries;
}

std::string model_names() {
  std::string out;
  for (const auto& entry : models()) out += (out.empty() ? "" : ", ") + std::string(entry.name);
  return out;
}

void run_friction(const FrictionOptions& options) {
  check_outputs({{"--out", options.out}});
  const ModelEntry* entry = nullptr;
  for (const auto& candidate : models())
    if (options.model == candidate.name) entry = &candidate;
  if (entry == nullptr) {
    throw InputError("--model: unknown model '" + options.model + "' (valid: " + model_names() +
                     ")");
  }
  const auto store = load_parameters(options.params);
  const Trajectory trajectory = read_trajectory(options.velocity);
  entry->run(store->values(), trajectory, options.out);
}

}  // namespace

void register_friction_command(CLI::App& app) {
  auto options = std::make_shared<FrictionOptions>();
  CLI::App* command = app.add_subcommand("friction", "Friction force along a velocity trajectory");
  command->add_option("--model", options->model, "model: " + model_names())
      ->required()
      ->type_name("NAME");
  command
      ->add_option("--velocity", options->velocity,
                   "input CSV with a header naming columns t [s] and v [m/s]; "
                   "'-' = standard input")
      ->required()
      ->type_name("IN.csv");
  command->add_option("--out", options->out, "output CSV; '-' = standard output")
      ->required()
      ->type_name("OUT.csv");
  add_param_options(*command, options->params);
  command->footer(
      "Input: a header line, then one row per sample. Columns are found by name (t in s,\n"
      "v in m/s); other columns are ignored. t must be strictly increasing; every cell\n"
      "finite. v_k holds over [t_k, t_{k+1}).\n"
      "Output: header t,v,F (t,v,F,z for lugre; F in N, z in m). Row k is the force at t_k\n"
      "with the state z(t_k) (z(t_0) = 0) and velocity v_k; then the state steps over\n"
      "t_{k+1} - t_k with v_k held (LuGre: exact exponential update). Double precision;\n"
      "numbers are printed as the shortest decimal that reads back to the same double\n"
      "(at most 17 significant digits).\n"
      "Parameters: the friction.<model> block of the parameter file (ehctl params friction);\n"
      "lugre-steady uses friction.lugre (sigma0, sigma1 unused).");
  command->callback([options] { run_friction(*options); });
}

}  // namespace ehctl::cli
