// ehctl params NAME [--params FILE] [--set KEY=VALUE]... [--out FILE]
#include <CLI/CLI.hpp>

#include <memory>
#include <string>

#include "commands/commands.hpp"
#include "csv.hpp"
#include "ecu_calibration.hpp"
#include "errors.hpp"
#include "parameters.hpp"

namespace ehctl::cli {
namespace {

struct ParamsOptions {
  std::string name;
  ParamOptions params;
  std::string out = "-";
  std::string emit_c;  // ECU calibration header (ecu_calibration.hpp)
};

void run_params(const ParamsOptions& options) {
  check_outputs({{"--out", options.out}});
  const ParameterSetInfo* set = nullptr;
  for (const auto& candidate : parameter_sets())
    if (candidate.name == options.name) set = &candidate;
  if (set == nullptr) {
    throw InputError("unknown parameter set '" + options.name +
                     "' (available: " + available_parameter_sets() + ")");
  }
  if (!set->available) {
    throw InputError("parameter set '" + options.name +
                     "' is not available yet (available: " + available_parameter_sets() + ")");
  }
  if (!options.emit_c.empty()) return write_ecu_calibration(set->name, options.params, options.emit_c);
  const auto store = load_parameters(options.params, set->name);
  const std::string text = store->schema().to_yaml(
      set->section, set->header ? set->header() : std::vector<std::string>{});
  write_text_file(options.out, text);
}

}  // namespace

void register_params_command(CLI::App& app) {
  auto options = std::make_shared<ParamsOptions>();
  CLI::App* command = app.add_subcommand(
      "params", "Print a parameter set as a YAML parameter file (units and sources as comments)");
  std::string names;
  for (const auto& set : parameter_sets()) names += "\n  " + set.name + ": " + set.description;
  command->add_option("name", options->name, "parameter set:" + names)
      ->required()
      ->type_name("NAME");
  add_param_options(*command, options->params);
  command->add_option("--out", options->out, "write the YAML here instead of standard output")
      ->type_name("FILE");
  command->add_option("--emit-c", options->emit_c,
                      "ehb|ehs: write the ECU image's calibration (a C++ header of exact "
                      "float constants, examples/ecu_m4f) instead of the YAML")
      ->type_name("FILE");
  command->footer(
      "The output is a valid --params file. With --params/--set it prints the effective "
      "values (defaults overridden by the file, then by each --set), so\n"
      "  ehctl params friction > p.yaml && ehctl params friction --params p.yaml\n"
      "prints the same text twice. Numbers are the shortest decimals that read back exactly.");
  command->callback([options] { run_params(*options); });
}

}  // namespace ehctl::cli
