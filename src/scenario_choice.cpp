#include "scenario_choice.hpp"

#include <cmath>
#include <type_traits>

#include "ehb_compensator_file.hpp"
#include "errors.hpp"
#include "number_format.hpp"
#include "sim/ehb_rig_identification.hpp"

namespace ehctl::cli {

void check_run_duration(double duration_s, const char* option) {
  static_assert(sim::kEhbTick == sim::kEhsTick && sim::kEhbTick == sim::kDcmTick,
                "one tick for every plant");
  const std::string given = std::string(option) + " " + format_double(duration_s);
  if (!std::isfinite(duration_s) || duration_s < 0)
    throw InputError(given + ": must be a finite number of seconds >= 0 (0: the scenario's length)");
  if (duration_s > 0 && duration_s < sim::kEhbTick)
    throw InputError(given + ": shorter than one 1 ms tick (0 runs the scenario's length)");
}

ScenarioChoice resolve_scenario_choice(const std::string& scenario, const std::string& controller,
                                       const std::string& friction_comp) {
  ScenarioChoice c{scenario, controller, friction_comp,
                   sim::is_ehs_scenario(scenario)   ? "ehs"
                   : sim::is_dcm_scenario(scenario) ? "dcm"
                                                    : "ehb"};
  if (c.plant == "dcm") {
    if (c.friction_comp.empty()) c.friction_comp = "on";
    if (c.controller.empty()) c.controller = "cascade";
    if (c.friction_comp != "on" && c.friction_comp != "off")
      throw InputError("--friction-comp " + c.friction_comp + ": the DC-motor scenarios take on|off");
    if (c.controller != "cascade")
      throw InputError("--controller " + c.controller + ": the DC-motor scenarios take cascade");
    return c;
  }
  if (c.plant == "ehs") {
    if (c.friction_comp.empty()) c.friction_comp = "steady";
    if (c.controller.empty()) c.controller = "pid";
    if (c.friction_comp == "off") c.friction_comp = "none";
    if (c.friction_comp != "none" && c.friction_comp != "steady" && c.friction_comp != "dynamic") {
      throw InputError("--friction-comp " + c.friction_comp +
                       ": the EHS scenarios take none|steady|dynamic (off = none): steady is the "
                       "LuGre steady-state curve F_ss(v), dynamic the LuGre model integrated with "
                       "the measured velocity; 'on' is ambiguous here");
    }
    if (c.controller != "pid" && c.controller != "fuzzy" && c.controller != "smc")
      throw InputError("--controller " + c.controller + ": the EHS scenarios take pid|fuzzy|smc");
    return c;
  }
  if (c.friction_comp.empty()) c.friction_comp = "on";
  if (c.controller.empty()) c.controller = "smc";
  if (!sim::is_ehb_scenario(c.scenario)) {
    throw InputError("unknown scenario '" + c.scenario +
                     "' (available: ehb-rect, ehb-step, ehb-pedal, ehb-can-aeb, ehs-sine, ehs-square, dcm-step)");
  }
  if (c.friction_comp != "on" && c.friction_comp != "off") {
    throw InputError("--friction-comp " + c.friction_comp +
                     ": the EHB scenarios take on|off (steady|dynamic are the EHS's LuGre "
                     "compensators)");
  }
  sim::ehb_controller_type(c.controller);  // smc|pid|fuzzy, else InputError
  return c;
}

namespace {
// The named set with --params/--set applied, then the scenario, seed and scalar.
template <typename Options>
Options base_options(const ScenarioChoice& c, const ParamOptions& params, std::uint64_t seed,
                     sim::Scalar scalar) {
  const auto store = load_parameters(params, c.parameter_set());
  const auto& values = store->values();
  Options options;
  if constexpr (std::is_same_v<Options, sim::EhsScenarioOptions>)
    options = values.ehs.scenario_options();
  else if constexpr (std::is_same_v<Options, sim::DcmScenarioOptions>)
    options = values.dcm.scenario_options();
  else
    options = values.ehb.scenario_options();
  options.scenario = c.scenario;
  options.seed = seed;
  options.scalar = scalar;
  return options;
}
}  // namespace

sim::EhbScenarioOptions ehb_scenario_options(const ScenarioChoice& c, const ParamOptions& params,
                                             std::uint64_t seed, sim::Scalar scalar,
                                             const std::string& compensator_file) {
  auto options = base_options<sim::EhbScenarioOptions>(c, params, seed, scalar);
  if (!compensator_file.empty()) {
    options.compensator = cli::read_ehb_compensator_file(compensator_file);
    options.compensator_source = "file " + compensator_file;
  }
  options.controller.friction_compensation = c.friction_comp == "on";
  options.controller.controller = sim::ehb_controller_type(c.controller);
  return options;
}

sim::EhsScenarioOptions ehs_scenario_options(const ScenarioChoice& c, const ParamOptions& params,
                                             std::uint64_t seed, sim::Scalar scalar) {
  auto options = base_options<sim::EhsScenarioOptions>(c, params, seed, scalar);
  options.controller.compensation =
      c.friction_comp == "steady"    ? control::EhsFrictionCompensation::kSteady
      : c.friction_comp == "dynamic" ? control::EhsFrictionCompensation::kDynamic
                                     : control::EhsFrictionCompensation::kNone;
  options.controller.type = c.controller == "fuzzy" ? control::EhsControllerType::kFuzzy
                            : c.controller == "smc" ? control::EhsControllerType::kSlidingMode
                                                    : control::EhsControllerType::kPid;
  return options;
}

sim::DcmScenarioOptions dcm_scenario_options(const ScenarioChoice& c, const ParamOptions& params,
                                             std::uint64_t seed, sim::Scalar scalar) {
  auto options = base_options<sim::DcmScenarioOptions>(c, params, seed, scalar);
  options.controller.friction_compensation = c.friction_comp == "on";
  return options;
}

}  // namespace ehctl::cli
