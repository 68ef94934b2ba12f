#pragma once
// The scenario, controller and friction compensation as `ehctl sim`, `ehctl hil` and
// the HIL nodes take them on the command line: one parser, so that the three accept
// and refuse the same combinations with the same messages (exit 2).
#include <cstdint>
#include <string>

#include "parameters.hpp"
#include "sim/dcm_scenario.hpp"
#include "sim/ehb_scenario.hpp"
#include "sim/ehs_scenario.hpp"

namespace ehctl::cli {

struct ScenarioChoice {
  std::string scenario;
  std::string controller;     ///< resolved: EHB smc|pid|fuzzy, EHS pid|fuzzy|smc, DCM cascade
  std::string friction_comp;  ///< resolved: EHB on|off, EHS none|steady|dynamic, DCM on|off
  /// The plant the scenario runs, "ehb" (paper A), "ehs" (paper B) or "dcm" (the DC-motor
  /// servo); also the name of the parameter set it reads (`ehctl params ehb|ehs|dcm`).
  std::string plant;
  const char* parameter_set() const { return plant.c_str(); }
};

/// Fills in the scenario's defaults for empty `controller` / `friction_comp` (EHB smc
/// and on, EHS pid and steady, DCM cascade and on; on the EHS `off` means none) and
/// checks the combination. Throws InputError naming the option.
ScenarioChoice resolve_scenario_choice(const std::string& scenario, const std::string& controller,
                                       const std::string& friction_comp);

/// A run length given as `--duration` [s]: 0 is the scenario's own length; otherwise
/// finite and at least one 1 ms tick (a shorter one would round to no tick at all).
/// Throws InputError naming `option`.
void check_run_duration(double duration_s, const char* option = "--duration");

/// The EHB scenario's options: the `ehb` parameter set with --params/--set applied,
/// then the choice, seed and scalar. Throws InputError.
/// `compensator_file` (--compensator): the four lines to use; empty: identified on the
/// simulated rig when the controller is built (sim/ehb_rig_identification.hpp).
sim::EhbScenarioOptions ehb_scenario_options(const ScenarioChoice& choice,
                                             const ParamOptions& params, std::uint64_t seed,
                                             sim::Scalar scalar,
                                             const std::string& compensator_file = "");
/// The same for an EHS scenario (the `ehs` parameter set).
sim::EhsScenarioOptions ehs_scenario_options(const ScenarioChoice& choice,
                                             const ParamOptions& params, std::uint64_t seed,
                                             sim::Scalar scalar);
/// The same for a DC-motor servo scenario (the `dcm` parameter set).
sim::DcmScenarioOptions dcm_scenario_options(const ScenarioChoice& choice,
                                             const ParamOptions& params, std::uint64_t seed,
                                             sim::Scalar scalar);

}  // namespace ehctl::cli
