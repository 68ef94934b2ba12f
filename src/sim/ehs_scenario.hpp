#pragma once
// Offline closed-loop EHS scenarios of `ehctl sim` (DESIGN §8) and paper B's
// identification experiments: the plant in double with the DAQ emulation, the force
// controller on double or float.
#include <cstdint>
#include <string>
#include <vector>

#include "ehctl/control/ehs_force_controller.hpp"
#include "ehctl/friction/four_line.hpp"
#include "ehctl/friction/lugre.hpp"
#include "ehctl/plant/ehs_params.hpp"
#include "ehctl/plant/ehs_plant.hpp"
#include "ehctl/plant/ehs_sensors.hpp"
#include "sim/ehb_scenario.hpp"  // sim::Scalar

namespace ehctl::sim {

struct EhsScenarioOptions {
  std::string scenario = "ehs-sine";  // ehs-sine | ehs-square
  std::uint64_t seed = 1;
  Scalar scalar = Scalar::kDouble;
  plant::EhsParams<double> plant{};
  friction::LugreParams<double> plant_friction{};  // the plant's TRUE friction (Table 2)
  double friction_scale = 1.0;                     // multiplies the true friction only
  plant::EhsSensorParams<double> sensors{};
  control::EhsForceController<double>::Params controller =
      control::EhsForceController<double>::Params::from_plant(plant::EhsParams<double>{});
  double low_n = 300, high_n = 3000, period_s = 6;  // paper B §5
  double duration_s = 12;                           // two periods (paper B gives none)
};

struct EhsTrace {
  std::vector<double> t_s, force_command_n, load_cell_n, spring_force_n, pressure_force_n,
      friction_n, friction_estimate_n, valve_command, spool, position_m, velocity_m_s,
      velocity_estimate_m_s, p1_pa, p2_pa, supply_pa;
  std::vector<int> fault;
};

struct EhsMetrics {
  double rmse_n, error_at_max_force_n, max_abs_error_n;
};

struct EhsRunResult {
  EhsTrace trace;
  EhsMetrics metrics;
};

inline constexpr double kEhsTick = 1e-3;  // the control computer's period [s]

const std::vector<std::string>& ehs_scenarios();
bool is_ehs_scenario(const std::string& name);
/// Force command of a scenario at t [s] and its rate [N/s].
double ehs_force_command(const EhsScenarioOptions& o, double t, double* rate = nullptr);

/// Runs one scenario. Throws InputError (exit 2) for invalid parameters.
EhsRunResult run_ehs_scenario(const EhsScenarioOptions& options);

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
