#pragma once
// Paper B's identification experiments (and paper A's four-line one) on the simulated
// EHS rig: the spring unhooked, a velocity loop on the encoder, friction from the
// force balance (p1 − p2)·A − m·a without the load cell.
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
  double feedforward = 1.0;  // flow feedforward on (1) / off (0)
  int four_line_repetitions = 5;
};

struct EhsIdentificationResult {
  // steady-state LuGre (constant velocities −0.1…0.1 m/s)
  std::vector<double> steady_v, steady_f, steady_ripple;  // ripple: rms of (p1 − p2)·A [N]
  std::vector<int> steady_used;  // 1: steady run, fitted; 0: limit cycle, left out
  friction::LugreParams<double> lugre_steady{};
  bool lugre_steady_ok = false;
  std::string lugre_steady_error;
  // dynamic (constant accelerations 0.001…0.1 m/s²)
  friction::LugreParams<double> lugre_dynamic{};
  bool lugre_dynamic_ok = false;
  std::string lugre_dynamic_error;
  // four-line (−100…100 mm/s, 5 mm/s steps, repetitions averaged)
  std::vector<double> four_line_v, four_line_f;
  friction::FourLine<double>::Params four_line{};
  friction::FourLine<double>::Params four_line_true{};  // same fit on the true curve
  bool four_line_ok = false;
  std::string four_line_error;
};

/// Runs all three experiments on the plant with the spring disconnected; friction is
/// (p1 − p2)·A − m·a from the sensors alone (no load cell).
EhsIdentificationResult run_ehs_identification(const EhsIdentificationOptions& options);

}  // namespace ehctl::sim
