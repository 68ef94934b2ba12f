#pragma once
// Offline closed-loop scenarios of the DC-motor servo for `ehctl sim` (docs/interfaces.md):
// the plant in double with its sensors, the position controller on double or float.
#include <cstdint>
#include <string>
#include <vector>

#include "ehctl/control/dcm_controller.hpp"
#include "ehctl/friction/tustin.hpp"
#include "ehctl/metrics.hpp"
#include "ehctl/plant/dcm_params.hpp"
#include "ehctl/plant/dcm_plant.hpp"
#include "ehctl/plant/dcm_sensors.hpp"
#include "ehctl/reference/staircase.hpp"
#include "sim/ehb_scenario.hpp"  // sim::Scalar

namespace ehctl::sim {

struct DcmScenarioOptions {
  std::string scenario = "dcm-step";
  std::uint64_t seed = 1;
  Scalar scalar = Scalar::kDouble;
  plant::DcmParams<double> plant{};
  /// The plant's TRUE friction; the controller's estimate is controller.compensator.
  friction::TustinParams<double> plant_friction = plant::default_dcm_friction<double>();
  double friction_scale = 1.0;  // multiplies the true friction only
  plant::DcmSensorParams<double> sensors{};
  // Gains by pole placement on the DEFAULT plant; cli::DcmParameters::scenario_options()
  // re-derives the model (R, k, U_max) from `plant` as set (Params::set_plant_model).
  control::DcmPositionController<double>::Params controller =
      control::DcmPositionController<double>::Params::from_plant(plant::DcmParams<double>{});
  double duration_s = 2.5;
};

struct DcmTrace {
  std::vector<double> t_s, position_reference_rad, position_rad, position_measured_rad,
      velocity_rad_s, velocity_estimate_rad_s, velocity_reference_rad_s, current_a,
      current_measured_a, voltage_v, friction_torque_nm, friction_compensation_nm;
  std::vector<int> fault;
};

/// The step-test figures of the true angle against the reference; NaN only where
/// undefined (a target never reached: `target_reached` false; a HIL run shorter than
/// the first step: no step figure).
struct DcmMetrics {
  double rmse_rad, rmse_total_rad, max_abs_error_rad, time_to_target_s, rise_time_10_90_s,
      overshoot_rad, steady_state_error_rad;
  bool target_reached = true, risen = true, step_figures = true;
  bool steady_scored = true;  ///< every hold's last 20 % had a scored tick
};

struct DcmRunResult {
  DcmTrace trace;
  DcmMetrics metrics;
};

inline constexpr double kDcmTick = 1e-3;  // the servo's period [s]

const std::vector<std::string>& dcm_scenarios();
bool is_dcm_scenario(const std::string& name);
/// dcm-step's reference: a quarter turn up at 0.1 s, another at 0.6 s, then back down
/// a quarter turn each 0.5 s, 0.4 s held at 0 (2.5 s).
const reference::Staircase<double>& dcm_staircase();
/// Angle reference of a scenario at t [s] [rad].
double dcm_position_reference(const DcmScenarioOptions& o, double t);

/// Ticks of a scenario after t = 0 (samples at k·kDcmTick for k = 0..n).
std::int64_t dcm_scenario_ticks(const DcmScenarioOptions& options);

/// Runs one scenario. Throws InputError (exit 2) for invalid parameters.
DcmRunResult run_dcm_scenario(const DcmScenarioOptions& options);

/// The metrics of a scenario, one sample at a time: the reference at t_k against the
/// true angle at t_k. `ehctl sim` and the HIL plant node both use it.
class DcmMetricsAccumulator {
 public:
  explicit DcmMetricsAccumulator(const DcmScenarioOptions& options);
  void add(double t, double reference_rad, double position_rad);
  DcmMetrics metrics() const;

 private:
  metrics::StepSequenceMetrics<double, 8> steps_;
};

/// The position controller on T (double or float), built from the double parameters;
/// throws InputError for invalid sensor or controller parameters.
template <typename T>
control::DcmPositionController<T> make_dcm_controller(const DcmScenarioOptions& options);

/// The controller's input for one sample, cast to the controller's scalar.
template <typename T>
typename control::DcmPositionController<T>::Input dcm_controller_input(
    double position_reference_rad, const plant::DcmMeasurement<double>& m) {
  typename control::DcmPositionController<T>::Input in;
  in.position_reference = T(position_reference_rad);
  in.position = T(m.position);
  in.current = T(m.current);
  return in;
}

/// The servo plant with its true friction; throws InputError for invalid parameters.
plant::DcmPlant<double> make_dcm_plant(const plant::DcmParams<double>& params,
                                       const friction::TustinParams<double>& truth,
                                       double scale);

}  // namespace ehctl::sim
