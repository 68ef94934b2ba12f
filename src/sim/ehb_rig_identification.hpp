#pragma once
// Paper A §5.2's friction identification on the simulated EHB rig, and where the
// controller's compensator comes from.
//
// The rig: the actuator with the master cylinder vented (lines off, the outlet open
// to the reservoir, so the piston travels its whole stroke without building pressure,
// as a catalogue no-load drag-torque test does). A PI loop on the encoder holds the
// piston speed at each of ±5, ±10 … ±v_max mm/s; over a window of whole screw
// revolutions the friction torque is what the COMMANDED torque spends beyond the
// nominal model's inertia, damping and load (J·Δω/Δt, B·ω, c_p·p from the pressure
// sensor). Only the rig's sensors are read (encoder counts, pressure ADC); the
// plant's true friction never enters. The four lines are least-squares fitted to the
// repetition means (identification/four_line_fit.hpp).
#include <cstdint>
#include <string>
#include <vector>

#include "ehctl/friction/four_line.hpp"
#include "sim/ehb_scenario.hpp"

namespace ehctl::sim {

struct EhbRigIdentificationResult {
  std::vector<double> v, f;  ///< per speed: mean piston speed [m/s], friction [N·m]
  friction::FourLine<double>::Params four_line{};
  double rms_positive = 0, rms_negative = 0;  ///< fit residual [N·m]
  int runs = 0;
  double simulated_s = 0;  ///< rig time simulated [s]
};

/// Runs the experiment on the plant of `options` (its true friction family, sensors,
/// identification settings; plant.friction.scale is left at 1: the scale is the
/// plant's drift after identification, the mismatch studies' knob). Throws InputError for invalid
/// parameters, RunError when the fit fails.
EhbRigIdentificationResult run_ehb_rig_identification(const EhbScenarioOptions& options);

/// The compensator the controller uses: options.compensator if given (a file),
/// otherwise the rig identification's four lines, cached in memory and on disk under
/// ehb_cache_dir() by a hash of everything the rig runs depend on (a plain file of its
/// own; the compensator files users read and write are ehb_compensator_file.hpp's).
friction::FourLine<double>::Params ehb_compensator(const EhbScenarioOptions& options);
/// Where that came from: "file PATH", "identified on the rig (cache FILE)", ...
std::string ehb_compensator_source(const EhbScenarioOptions& options);

/// The 16-hex-digit hash of the rig runs' inputs (plant, true friction without its
/// scale, sensors, identification settings).
std::string ehb_identification_key(const EhbScenarioOptions& options);
/// $EHCTL_CACHE_DIR, else $XDG_CACHE_HOME/ehctl, else $HOME/.cache/ehctl; empty when
/// none is set (then the cache is in memory only).
std::string ehb_cache_dir();

}  // namespace ehctl::sim
