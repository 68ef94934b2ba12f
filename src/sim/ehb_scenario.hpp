#pragma once
// Offline closed-loop EHB scenarios of `ehctl sim` (docs/interfaces.md): the full plant in
// double with the DAQ emulation, and the ECU's controller chain on double or float.
// The HIL bridge runs the same pieces split over two processes.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ehctl/control/ehb_pressure_controller.hpp"
#include "ehctl/friction/loaded_lugre.hpp"
#include "ehctl/friction/tustin.hpp"
#include "ehctl/plant/ehb_actuator_friction.hpp"
#include "ehctl/metrics.hpp"
#include "ehctl/plant/ehb_plant.hpp"
#include "ehctl/plant/ehb_params.hpp"
#include "ehctl/plant/ehb_sensors.hpp"
#include "sim/ehb_mode_params.hpp"

namespace ehctl::sim {

enum class Scalar { kDouble, kFloat };

/// The plant's true friction family (`plant.friction.model`).
enum class EhbFrictionModel { kLugreLoadRipple = 0, kTustin = 1 };
inline constexpr const char* kEhbFrictionModelNames[] = {"lugre-load-ripple", "tustin"};
constexpr EnumNames enum_names(EhbFrictionModel) { return {kEhbFrictionModelNames, 2}; }

/// Paper A §5.2's friction experiment on the simulated rig (sim/ehb_rig_identification.hpp):
/// a PI loop holds the piston speed on the encoder, friction is what the commanded
/// torque spends beyond the nominal model's inertia, damping and load.
struct EhbRigIdentificationOptions {
  std::uint64_t seed = 1;       ///< sensor noise of the rig runs (one rig, identified once)
  double v_max = 0.1;           ///< speeds 5 mm/s .. v_max, both directions [m/s]
  int repetitions = 5;          ///< runs averaged per speed (paper A: five)
  double loop_bandwidth = 100;  ///< PI velocity loop, double pole [rad/s]
  double window_travel = 0.02;  ///< piston travel averaged per run [m]

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    EHCTL_FIELD(v, self, v_max, "identification range +-v_max in 5 mm/s steps", "m/s",
                "paper A 5.2, 100 mm/s");
    EHCTL_FIELD(v, self, repetitions, "runs averaged per speed", "-", "paper A 5.2, five");
    EHCTL_FIELD(v, self, loop_bandwidth, "PI velocity loop bandwidth (double pole)", "rad/s",
                "chosen: 10x below the 1 kHz loop rate");
    EHCTL_FIELD(v, self, window_travel,
                "piston travel averaged per run (10 screw revolutions at 2 mm lead)", "m",
                "chosen: whole ripple periods, inside the 36 mm stroke");
  }
  /// Bounded so that a typo cannot ask for hours of simulation.
  Status validate() const {
    if (!(v_max >= 0.01 && v_max <= 0.2))
      return Status::error(StatusCode::kOutOfRange, "v_max", "must be in [0.01, 0.2] m/s");
    if (repetitions < 1 || repetitions > 50)
      return Status::error(StatusCode::kOutOfRange, "repetitions", "must be in 1..50");
    if (!(loop_bandwidth >= 1 && loop_bandwidth <= 300))
      return Status::error(StatusCode::kOutOfRange, "loop_bandwidth", "must be in [1, 300] rad/s");
    if (!(window_travel >= 1e-3 && window_travel <= 0.025))
      return Status::error(StatusCode::kOutOfRange, "window_travel", "must be in [1, 25] mm");
    return Status::ok();
  }
};

using EhbChainParams = control::EhbPressureController<double>::Params;

struct EhbScenarioOptions {
  std::string scenario = "ehb-pedal";  // ehb-rect | ehb-step | ehb-pedal
  std::uint64_t seed = 1;
  Scalar scalar = Scalar::kDouble;
  plant::EhbParams<double> plant{};
  /// The true friction: the structured model (default) or the Tustin ablation.
  EhbFrictionModel friction_model = EhbFrictionModel::kLugreLoadRipple;
  friction::LoadedLugreParams<double> actuator_friction =
      plant::default_ehb_actuator_friction<double>();
  friction::Tustin<double>::Params plant_friction = plant::default_ehb_friction<double>();
  double friction_scale = 1.0;     // multiplies the plant's true friction only
  plant::EhbSensorParams<double> sensors{};
  /// The chain's parameters; the fields it derives from the plant and sensors are set
  /// from `plant` and `sensors` when the chain is built (Params::set_plant_model).
  EhbChainParams controller = EhbChainParams::from_plant({}, {});
  EhbModeScenarioParams modes{};  // ehb-boost, ehb-regen, ehb-failsafe (ehb_mode_scenarios.hpp)
  /// The controller's desired-pressure map is measured on the plant (ehb_ps_curve.hpp,
  /// `ehctl identify ps-curve`); false: controller.map as given (a stored fit).
  bool identify_map = true;
  /// The compensator's four lines: from `--compensator FILE`, else (empty) identified
  /// on the simulated rig first (ehb_compensator(), cached); never the plant's truth.
  std::optional<friction::FourLine<double>::Params> compensator;
  std::string compensator_source;  ///< where `compensator` came from (for the summary)
  EhbRigIdentificationOptions identification{};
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
  /// Paper A eq. 53 scores the MEASURED pressure: the same windows as rmse_mpa and
  /// rmse_total_mpa against the DAQ's reading (the holds' settled parts from the
  /// measured signal's own band entries).
  double rmse_measured_mpa = 0, rmse_total_measured_mpa = 0;
  /// Step scenarios: the settled holds by name (= rmse_mpa there; NaN for ehb-pedal).
  double rmse_settled_mpa = 0, rmse_settled_measured_mpa = 0;
  bool step_figures = true;    ///< false: time_to_target .. steady_state_error do not apply
  bool target_reached = true;  ///< every step entered its band (else no time to target)
  bool risen = true;           ///< every step reached 90 % (else no rise time)
  bool steady_scored = true;   ///< every hold's last 20 % had a scored tick (else no steady-state error)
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
/// master pressure at t_k, and against the measured one (paper A eq. 53). `ehctl sim` and the HIL plant node both use it.
class EhbMetricsAccumulator {
 public:
  explicit EhbMetricsAccumulator(const std::string& scenario);
  void add(double t, double pressure_desired_pa, double master_pressure_pa,
           double measured_pressure_pa);
  EhbMetrics metrics() const;

 private:
  std::string scenario_;
  struct Scoring {
    metrics::StepSequenceMetrics<double, 8> steps;
    metrics::ErrorStatistics<double> whole_run;  // ehb-pedal
    metrics::ErrorStatistics<double> scored;     // ehb-step: from the first scored step on
  };
  Scoring truth_, measured_;  // against the true and the measured pressure
};

/// The simulated plant: its true friction is either family of plant.friction.model.
using EhbSimPlant = plant::EhbPlant<double, plant::EhbTrueFriction<double>>;
/// The plant with its true friction (options.friction_scale applied); validates the
/// plant, sensor and friction parameters first (InputError naming the field).
EhbSimPlant make_ehb_plant(const EhbScenarioOptions& options);
/// The ECU's controller chain on T (double or float) with the compensator of
/// ehb_compensator(options) and the pressure map measured on the plant (identify_map).
/// Throws InputError for invalid controller parameters.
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
