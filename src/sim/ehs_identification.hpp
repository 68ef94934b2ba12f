#pragma once
// Paper B's identification experiments (and paper A's four-line one) on the simulated
// EHS rig: the spring unhooked, a velocity loop on the encoder, friction from the
// force balance (p1 − p2)·A − m·a without the load cell.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "ehctl/friction/four_line.hpp"
#include "sim/ehs_scenario.hpp"

namespace ehctl::sim {

// ---- identification experiments (paper B §3.2, paper A §5.2) ----------------------

/// Velocity-loop settings of the identification runs (spring disconnected).
struct EhsIdentificationOptions {
  std::uint64_t seed = 1;
  plant::EhsParams<double> plant{};
  friction::LugreParams<double> plant_friction{};
  double friction_scale = 1.0;
  plant::EhsSensorParams<double> sensors{};
  double velocity_kp = 0.3;  // [1/(m/s)]: valve command per velocity error
  double velocity_ki = 30;   // [1/m]: per position error, ≈ 30 rad/s loop bandwidth
  bool feedforward = true;   // orifice-law flow feedforward
  // Damping loop: valve command −= gain · bandpass((p1 − p2)·A), used only on a run
  // that limit-cycles without it (docs/tuning-notes.md, "EHS identification").
  double pressure_feedback_gain = 1e-3;     // [1/N]: valve command per N of band-passed force
  double pressure_feedback_centre = 400.0;  // [Hz]: band-pass centre frequency
  double pressure_feedback_q = 1.0;         // [-]: band-pass quality factor
  int four_line_repetitions = 5;
  // Steady-state runs per speed, from start positions spread along the stroke.
  int steady_repetitions = 5;
  // Host switches, not parameters: the compensator's identification (ehs_rig_
  // identification.hpp) needs neither the σ1 diagnostic fits nor the four lines.
  bool diagnostics = true;  // the dynamic fit repeated on truth / ideal sensors, σ1 bound
  bool four_line = true;    // paper A's four-line experiment on this rig

  /// The loop's own settings (`identification.*`); plant, friction and sensors are the
  /// scenario's.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    constexpr const char* kChosen = "chosen (sim/ehs_identification.hpp)";
    EHCTL_FIELD(v, self, velocity_kp, "PI velocity loop: valve command per velocity error",
                "1/(m/s)", kChosen);
    EHCTL_FIELD(v, self, velocity_ki, "PI velocity loop: valve command per position error, ~30 rad/s",
                "1/m", kChosen);
    EHCTL_FIELD(v, self, feedforward, "orifice-law flow feedforward on", "-", "");
    EHCTL_FIELD_AS(v, self, pressure_feedback_gain, "damping.gain",
                   "valve command per N of band-passed (p1 - p2)*A, 0 = off", "1/N", kChosen);
    EHCTL_FIELD_AS(v, self, pressure_feedback_centre, "damping.centre",
                   "band-pass centre: above the ~115 Hz mode, leads ~73 deg there", "Hz", kChosen);
    EHCTL_FIELD_AS(v, self, pressure_feedback_q, "damping.q", "band-pass quality factor", "-",
                   kChosen);
    EHCTL_FIELD(v, self, four_line_repetitions,
                "runs averaged per four-line speed, starts spread along the stroke", "-",
                "paper A section 5.2, five");
    EHCTL_FIELD(v, self, steady_repetitions,
                "runs per steady-state speed, starts spread along the stroke", "-",
                "paper A section 5.2, five, as four_line_repetitions");
  }

  Status validate() const {
    EHCTL_RETURN_IF_ERROR(check::positive(velocity_kp, "velocity_kp"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(velocity_ki, "velocity_ki"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(pressure_feedback_gain, "damping.gain"));
    EHCTL_RETURN_IF_ERROR(check::positive(pressure_feedback_q, "damping.q"));
    // Tustin pre-warping needs the centre below the 500 Hz Nyquist frequency.
    if (!(pressure_feedback_centre > 0 && pressure_feedback_centre < 500))
      return Status::error(StatusCode::kOutOfRange, "damping.centre", "must be in (0, 500) Hz");
    if (four_line_repetitions < 1 || four_line_repetitions > 1000)
      return Status::error(StatusCode::kOutOfRange, "four_line_repetitions", "must be in 1..1000");
    if (steady_repetitions < 1 || steady_repetitions > 1000)
      return Status::error(StatusCode::kOutOfRange, "steady_repetitions", "must be in 1..1000");
    return Status::ok();
  }
};

/// One LuGre σ0/σ1 fit of the constant-acceleration runs.
struct DynamicFit {
  friction::LugreParams<double> params{};
  bool ok = false;
  std::string error;
  double rms_positive = 0, rms_negative = 0;  // residual [N]
};

/// What one direction's fitted rows can tell about σ1.
struct DynamicInformation {
  std::size_t rows = 0;
  // RMS and peak change of the modelled friction along the rows when σ1 goes
  // 1000 → 8000 N·s/m, the rest as fitted [N]: the signal σ1 leaves in the data.
  double change_rms = 0, change_peak = 0;
  // Cramér–Rao standard error of σ1 (jointly with σ0) for white pressure-force noise
  // of the rms measured at rest, velocity taken as exact [N·s/m]: a lower bound.
  double sigma1_bound = 0;
};

struct EhsIdentificationResult {
  // steady-state LuGre (constant velocities −0.1…0.1 m/s)
  std::vector<double> steady_v, steady_f, steady_ripple;  // ripple: rms of (p1 − p2)·A [N]
  double ripple_floor = 0;        // rms of (p1 − p2)·A at rest: the sensor noise [N]
  std::vector<int> steady_used;    // 1: steady run, fitted; 0: limit cycle, left out
  std::vector<int> steady_damped;  // 1: limit-cycled with the plain loop, re-run damped
  friction::LugreParams<double> lugre_steady{};
  bool lugre_steady_ok = false;
  std::string lugre_steady_error;
  // dynamic (constant accelerations 0.001…0.1 m/s², each run fitted up to 3 mm/s)
  friction::LugreParams<double> lugre_dynamic{};
  bool lugre_dynamic_ok = false;
  std::string lugre_dynamic_error;
  double dynamic_rms_positive = 0, dynamic_rms_negative = 0;  // fit residual [N]
  // The same fit on the plant's own velocity and friction at the same samples (of the
  // same runs on the plant with paper B's LuGre as its true friction), given
  // the plant's true steady part (a perfect measurement: the fit's own error) and the
  // rig's steady fit (what the steady part's errors add); and on the same runs measured
  // by noise-free sensors (1 nm encoder, no pressure noise: the ±10 ms
  // differentiation's error); and with the rig's pressure sensors but a 1 nm encoder
  // (adds the pressure noise's share; the rig's fit minus this one is the 10 µm
  // encoder counts' share).
  DynamicFit dynamic_on_plant_truth, dynamic_on_plant_truth_fitted_steady;
  DynamicFit dynamic_noise_free_sensors, dynamic_fine_encoder;
  DynamicInformation sigma1_info_positive, sigma1_info_negative;
  // four-line (−100…100 mm/s, 5 mm/s steps, repetitions averaged)
  std::vector<double> four_line_v, four_line_f;  // per speed, the used repetitions' mean
  int four_line_runs = 0, four_line_damped_runs = 0, four_line_excluded_runs = 0;
  friction::FourLine<double>::Params four_line{};
  friction::FourLine<double>::Params four_line_true{};  // same fit on the true curve
  bool four_line_ok = false;
  std::string four_line_error;
};

/// Runs all three experiments on the plant with the spring disconnected; friction is
/// (p1 − p2)·A − m·a from the sensors alone (no load cell).
EhsIdentificationResult run_ehs_identification(const EhsIdentificationOptions& options);

}  // namespace ehctl::sim
