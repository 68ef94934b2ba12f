#pragma once
// Offline closed-loop EHB scenarios of `ehctl sim` (DESIGN §8): the full plant in
// double with the DAQ emulation, and the ECU's controller chain on double or float.
// The HIL bridge runs the same pieces split over two processes.
#include <cstdint>
#include <string>
#include <vector>

#include "ehctl/control/ehb_pressure_controller.hpp"
#include "ehctl/friction/tustin.hpp"
#include "ehctl/plant/ehb_params.hpp"
#include "ehctl/plant/ehb_sensors.hpp"

namespace ehctl::sim {

enum class Scalar { kDouble, kFloat };

/// Controller tunables in double; cast to the controller's scalar when built.
struct EhbControllerConfig {
  control::EhbControllerType type = control::EhbControllerType::kSlidingMode;
  bool friction_compensation = true;
  double lambda = 80;            // [1/s]
  double reaching_rate = 100;    // η [1/s]
  double switching_gain = 0.2;   // K [N·m]
  double boundary_layer = 2e7;   // Φ [Pa/s]
  double pid_kp = 6e-7, pid_ki = 1e-5, pid_kd = 4e-9, pid_derivative_filter = 2e-3;  // [N·m/Pa...]
  bool prefill = true;
  double speed_filter_time_constant = 2e-3;  // [s]
  double rest_speed_band = 2e-3;          // [m/s]
  // Compensator: paper A's four-line linearisation of this Tustin model up to v_max.
  friction::Tustin<double>::Params compensator_tustin = plant::default_ehb_friction<double>();
  double compensator_v_max = 0.1;  // [m/s]
};

struct EhbScenarioOptions {
  std::string scenario = "ehb-pedal";  // ehb-rect | ehb-step | ehb-pedal
  std::uint64_t seed = 1;
  Scalar scalar = Scalar::kDouble;
  plant::EhbParams<double> plant{};
  friction::Tustin<double>::Params plant_friction = plant::default_ehb_friction<double>();
  double friction_scale = 1.0;     // multiplies the plant's true friction only
  plant::EhbSensorParams<double> sensors{};
  EhbControllerConfig controller{};
};

/// One sample per 1 ms tick.
struct EhbTrace {
  std::vector<double> t_s, pedal_stroke_m, p_des_pa, p_m_pa, p_m_measured_pa, p_w_pa,
      motor_torque_nm, friction_torque_nm, friction_compensation_nm, motor_speed_rad_s,
      piston_stroke_m;
  std::vector<int> fault;
};

/// DESIGN §8 EHB metrics; NaN where a figure is undefined for the scenario.
struct EhbMetrics {
  double rmse_mpa, rmse_total_mpa, max_abs_error_mpa, time_to_target_s, rise_time_10_90_s,
      overshoot_mpa, steady_state_error_mpa;
};

struct EhbRunResult {
  EhbTrace trace;
  EhbMetrics metrics;
  double duration_s = 0;
};

/// The scenarios, for --help and validation.
const std::vector<std::string>& ehb_scenarios();
bool is_ehb_scenario(const std::string& name);

/// Runs one scenario. Throws ehctl::cli::InputError (exit 2) for invalid parameters.
EhbRunResult run_ehb_scenario(const EhbScenarioOptions& options);

}  // namespace ehctl::sim
