#pragma once
// `ehctl params ehb|ehs --emit-c FILE`: the ECU image's calibration as a generated C++
// header. Everything the float controller chain's setup computes (in double or in
// float) on the host — the pedal filter's steady Kalman gain, the four-line
// compensator fitted to the friction model, the plant-derived model terms of the SMC,
// the pressure map, the EHS fuzzy modules' rule, membership and centroid tables — is
// written as exact hexadecimal float literals, so the firmware builds the same
// controller from constants (the calibration constructors of EhbPressureController and
// EhsForceController) without running the setup.
#include <cstdint>
#include <string>

#include "parameters.hpp"
#include "scenario_choice.hpp"
#include "sim/ehb_scenario.hpp"
#include "sim/ehs_scenario.hpp"

namespace ehctl::cli {

struct CalibrationHeader {
  std::string text;  ///< the header file's contents
  /// `kCalibrationId` in the header: CRC-16/CCITT of the values' text. The firmware
  /// reports it over its link, so a host can tell an image built from other parameters.
  std::uint16_t id = 0;
};

/// The header for the EHB chain the options describe (controller type, compensation,
/// gains, plant model), built as `ehctl sim --scalar float` builds it. Throws
/// InputError for invalid parameters.
CalibrationHeader ehb_calibration_header(const sim::EhbScenarioOptions& options);
/// The same for the EHS force controller.
CalibrationHeader ehs_calibration_header(const sim::EhsScenarioOptions& options);

/// The header of parameter set `set` (ehb: the SMC chain with compensation; ehs: the
/// fuzzy controller with the steady LuGre estimate) with --params/--set applied, and
/// the compensator `ehctl sim` uses (identified on the simulated rig, cached).
/// Throws InputError (another set, invalid parameters).
CalibrationHeader ecu_calibration_header(const std::string& set, const ParamOptions& params);
/// The chain an image runs for `scenario` (ehb-*: smc with compensation on, ehs-*:
/// fuzzy with the steady estimate), for `ehctl hil --controller pil`; a
/// `friction_comp` other than the image's is refused (InputError).
ScenarioChoice pil_scenario_choice(const std::string& scenario, const std::string& friction_comp);
/// The image's file name for a choice: ehb_smc.elf or ehs_fuzzy.elf.
std::string pil_image_file(const ScenarioChoice& choice);

/// `ehctl params SET --emit-c FILE`: writes that header to FILE ("-": stdout).
void write_ecu_calibration(const std::string& set, const ParamOptions& params,
                           const std::string& file);

}  // namespace ehctl::cli
