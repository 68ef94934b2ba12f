#pragma once
// Offline closed-loop EHB scenarios of `ehctl sim` (docs/interfaces.md): the full plant in
// double with the DAQ emulation, and the ECU's controller chain on double or float.
// The HIL bridge runs the same pieces split over two processes.
#include <cstdint>
#include <string>
#include <vector>

#include "ehctl/control/ehb_pressure_controller.hpp"
#include "ehctl/friction/tustin.hpp"
#include "ehctl/metrics.hpp"
#include "ehctl/plant/ehb_plant.hpp"
#include "ehctl/plant/ehb_params.hpp"
#include "ehctl/plant/ehb_sensors.hpp"
#include "sim/ehb_mode_params.hpp"

namespace ehctl::sim {

enum class Scalar { kDouble, kFloat };

/// The ECU's friction compensator: paper A's four lines, least-squares fitted to this
/// nominal Tustin model on a 5 mm/s grid over ±v_max (paper A §5.2).
struct EhbCompensatorDesign {
  friction::Tustin<double>::Params nominal = plant::default_ehb_friction<double>();
  double v_max = 0.1;  ///< identification range [m/s]

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    EHCTL_FIELD(v, self, v_max, "identification range +-v_max", "m/s", "paper A 5.2, 100 mm/s");
    v.section("", "", self.nominal);
  }
  /// The fit's grid has 2·v_max/5 mm points: bounded so a typo cannot ask for gigabytes.
  Status validate() const {
    if (!(v_max >= 0.01 && v_max <= 10))
      return Status::error(StatusCode::kOutOfRange, "v_max", "must be in [0.01, 10] m/s");
    return Status::ok();
  }
};

using EhbChainParams = control::EhbPressureController<double>::Params;

struct EhbScenarioOptions {
  std::string scenario = "ehb-pedal";  // ehb-rect | ehb-step | ehb-pedal
  std::uint64_t seed = 1;
  Scalar scalar = Scalar::kDouble;
  plant::EhbParams<double> plant{};
  friction::Tustin<double>::Params plant_friction = plant::default_ehb_friction<double>();
  double friction_scale = 1.0;     // multiplies the plant's true friction only
  plant::EhbSensorParams<double> sensors{};
  /// The chain's parameters; the fields it derives from the plant and sensors are set
  /// from `plant` and `sensors` when the chain is built (Params::set_plant_model).
  EhbChainParams controller = EhbChainParams::from_plant({}, {});
  EhbCompensatorDesign compensator{};
  EhbModeScenarioParams modes{};  // ehb-boost, ehb-regen, ehb-failsafe (ehb_mode_scenarios.hpp)
  /// The controller's desired-pressure map is measured on the plant (ehb_ps_curve.hpp,
  /// `ehctl identify ps-curve`); false: controller.map as given (a stored fit).
  bool identify_map = true;
};

/// One sample per 1 ms tick.
struct EhbTrace {
  std::vector<double> t_s, pedal_stroke_m, p_des_pa, p_m_pa, p_m_measured_pa, p_w_pa,
      motor_torque_nm, friction_torque_nm, friction_compensation_nm, motor_speed_rad_s,
      piston_stroke_m;
  std::vector<int> fault;
};

/// The EHB metrics of docs/interfaces.md; NaN where a figure is undefined, and the flags say why: the
/// step figures do not apply to ehb-pedal nor to a run cut short before one of its
/// steps began (HIL --duration), and a step whose band (or 90 %) was never entered has
/// no time to target (rise time). Any other NaN is a failed run.
/// A figure of the mode scenarios by its JSON key (docs/interfaces.md); NaN: undefined (null).
struct EhbNamedMetric {
  std::string key;
  double value;
};

struct EhbMetrics {
  double rmse_mpa, rmse_total_mpa, max_abs_error_mpa, time_to_target_s, rise_time_10_90_s,
      overshoot_mpa, steady_state_error_mpa;
  bool step_figures = true;    ///< false: time_to_target .. steady_state_error do not apply
  bool target_reached = true;  ///< every step entered its band (else no time to target)
  bool risen = true;           ///< every step reached 90 % (else no rise time)
  std::vector<EhbNamedMetric> mode{};  ///< ehb-boost / ehb-regen / ehb-failsafe figures
};

struct EhbRunResult {
  EhbTrace trace;
  EhbMetrics metrics;
  double duration_s = 0;
};

/// The DSP and DAQ tick of every EHB scenario [s] (1 kHz, paper A §5).
inline constexpr double kEhbTick = 1e-3;

/// What the scenario asks of the loop at one sampling instant: the driver's true
/// pedal stroke (ehb-pedal) or an external pressure request (ehb-rect, ehb-step).
struct EhbReference {
  bool pedal = false;               ///< source: pedal (true) or pressure request
  double pedal_stroke_m = 0;        ///< true pedal stroke [m]
  double pressure_request_pa = 0;   ///< [Pa]
};

/// Length of a scenario [s] (ehb-rect 1.5, ehb-step 5, ehb-pedal 4.5; the mode scenarios:
/// ehb_mode_scenarios.hpp).
double ehb_scenario_duration(const std::string& scenario);
/// The reference at time t [s] of `scenario` (shared by `ehctl sim` and the HIL plant).
EhbReference ehb_reference(const std::string& scenario, double t);

/// The metrics (docs/interfaces.md) of a scenario, accumulated one sample at a time: the
/// desired pressure the controller computed from the sample at t_k against the true
/// master pressure at t_k. `ehctl sim` and the HIL plant node both use it.
class EhbMetricsAccumulator {
 public:
  explicit EhbMetricsAccumulator(const std::string& scenario);
  void add(double t, double pressure_desired_pa, double master_pressure_pa);
  EhbMetrics metrics() const;

 private:
  std::string scenario_;
  metrics::StepSequenceMetrics<double, 8> steps_;
  metrics::ErrorStatistics<double> whole_run_;  // ehb-pedal
  metrics::ErrorStatistics<double> scored_;     // ehb-step: from the first scored step on
};

/// The plant with its true friction (options.friction_scale applied); validates the
/// plant, sensor and friction parameters first (InputError naming the field).
plant::EhbPlant<double> make_ehb_plant(const EhbScenarioOptions& options);
/// The ECU's controller chain on T (double or float), compensator identified as in
/// paper A §5.2, pressure map measured on the plant (identify_map). Throws InputError
/// for invalid controller parameters.
template <typename T>
control::EhbPressureController<T> make_ehb_controller(const EhbScenarioOptions& options);
/// The controller's input for one DAQ sample, cast to the controller's scalar.
template <typename T>
typename control::EhbPressureController<T>::Input ehb_controller_input(
    const EhbReference& reference, const plant::EhbMeasurement<double>& measurement) {
  typename control::EhbPressureController<T>::Input in;
  in.source = reference.pedal ? control::EhbRequestSource::kPedal
                              : control::EhbRequestSource::kPressure;
  in.pressure_request = T(reference.pressure_request_pa);
  in.pedal_angle = T(measurement.pedal_angle);
  in.encoder_counts = measurement.encoder_counts;
  in.master_pressure = T(measurement.master_pressure);
  return in;
}

/// The scenarios, for --help and validation.
const std::vector<std::string>& ehb_scenarios();
bool is_ehb_scenario(const std::string& name);
/// The EHB chain's controller by its CLI name: smc | pid | fuzzy; InputError otherwise.
control::EhbControllerType ehb_controller_type(const std::string& name);

/// Runs one scenario. Throws ehctl::cli::InputError (exit 2) for invalid parameters.
EhbRunResult run_ehb_scenario(const EhbScenarioOptions& options);

}  // namespace ehctl::sim
