#include "parameters.hpp"

#include <CLI/CLI.hpp>

#include "input_limits.hpp"

namespace ehctl::cli {

ParameterStore::ParameterStore(const std::string& set) {
  if (set == "ehb")
    register_ehb_parameters(schema_, values_.ehb);
  else if (set == "ehs")
    register_ehs_parameters(schema_, values_.ehs);
  else if (set == "dcm")
    register_dcm_parameters(schema_, values_.dcm);
  else
    register_friction_parameters(schema_, values_.friction);
}

void add_param_options(CLI::App& command, ParamOptions& options) {
  command
      .add_option("--params", options.file,
                  "YAML parameter file (format: `ehctl params friction`); any subset of keys, "
                  "the rest keep their defaults")
      ->type_name("FILE");
  command
      .add_option("--set", options.sets,
                  "override one parameter after --params, e.g. "
                  "--set friction.lugre.positive.f_c=170 (repeatable)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);  // one value per --set; every occurrence is kept
}

CLI::Option* add_seed_option(CLI::App& command, std::uint64_t& seed) {
  return command.add_option("--seed", seed, "seed of the sensor noise (default 1)")
      ->check(CLI::Validator(
          [](std::string& text) {
            // CLI11 would read "-1" as 2^64 - 1.
            return text.find_first_not_of("0123456789") == std::string::npos && !text.empty()
                       ? std::string()
                       : "must be a whole number >= 0, got '" + text + "'";
          },
          "UINT"));
}

std::unique_ptr<ParameterStore> load_parameters(const ParamOptions& options,
                                                const std::string& set) {
  auto store = std::make_unique<ParameterStore>(set);
  if (!options.file.empty()) {
    store->schema().load_yaml_text(
        read_bounded_text(options.file, InputLimits::kMaxSmallFileBytes, "parameter file"),
        options.file);
  }
  for (const auto& assignment : options.sets) store->schema().apply_set(assignment);
  store->schema().validate();
  return store;
}

const std::vector<ParameterSetInfo>& parameter_sets() {
  static const std::vector<ParameterSetInfo> sets = {
      {"friction", "friction", true,
       "friction models: coulomb_viscous, tustin, four_line, lugre (paper B Table 2)",
       &friction_parameter_header},
      {"ehb", "", true,
       "EHB plant, true friction, sensors and controller (paper A); keys plant.*, sensors.*, "
       "controller.* of `ehctl sim ehb-*`",
       &ehb_parameter_header},
      {"ehs", "", true,
       "EHS plant, true friction, sensors and controllers (paper B); keys plant.*, sensors.*, "
       "controller.* of `ehctl sim ehs-*`",
       &ehs_parameter_header},
      {"dcm", "", true,
       "DC-motor position servo: motor, true friction, sensors and controller; keys plant.*, "
       "sensors.*, controller.* of `ehctl sim dcm-*`",
       &dcm_parameter_header},
  };
  return sets;
}

std::string available_parameter_sets() {
  std::string out;
  for (const auto& set : parameter_sets()) {
    if (!set.available) continue;
    if (!out.empty()) out += ", ";
    out += set.name;
  }
  return out;
}

}  // namespace ehctl::cli
