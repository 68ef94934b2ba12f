#include "sim/ehb_scenario.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <string>
#include <utility>

#include "errors.hpp"
#include "sim/ehb_mode_scenarios.hpp"
#include "ehctl/metrics.hpp"
#include "ehctl/plant/ehb_plant.hpp"
#include "sim/ehb_rig_identification.hpp"
#include "ehctl/reference/pedal_profile.hpp"
#include "ehctl/reference/rectangular_pulse.hpp"
#include "ehctl/reference/staircase.hpp"
#include "sim/ehb_ps_curve.hpp"
#include "sim/ehs_scenario.hpp"  // bad_input

namespace ehctl::sim {
namespace {

constexpr double kTick = kEhbTick;  // DSP and DAQ rate, 1 kHz (paper A §5)
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Scenario definitions (documented in `ehctl sim --help` and the README):
// ehb-rect  0 → 10 MPa request at 0.1 s, held 1.0 s, released; 1.5 s in all.
// ehb-step  1 MPa pre-fill at 0.1 s (not scored), then 1 MPa steps from 1 MPa at
//           0.5 s every 0.5 s: 2, 3, 4, 5, 4, 3, 2, 1 MPa; 5 s in all.
// ehb-pedal paper A Fig. 18's driver test: pedal profile with ramp reversals
//           (reference/pedal_profile.hpp), pedal sensor noise, 4.5 s.
const reference::RectangularPulse<double> kRect{0.1, 1.0, 10e6, 0.0};
const reference::Staircase<double> kStairs{0.5, 1e6, 1e6, 4, 0.5};
constexpr double kPrefillTime = 0.1;
// ehb-can-aeb an emergency-braking cascade as an AEB function requests it (over CAN in
//           the HIL with --can): 3 MPa warning brake at 0.2 s, 9 MPa full braking at
//           0.5 s, released at 1.3 s; 1.8 s in all.
struct AebStep {
  double t, pressure_pa;
};
constexpr AebStep kAeb[] = {{0.2, 3e6}, {0.5, 9e6}, {1.3, 0.0}};
constexpr double kAebDuration = 1.8;
double aeb_request(double t) {
  double p = 0.0;
  for (const AebStep& s : kAeb) p = t >= s.t ? s.pressure_pa : p;
  return p;
}

double duration_of(const std::string& scenario) { return ehb_scenario_duration(scenario); }

template <typename T>
EhbRunResult run(const EhbScenarioOptions& o) {
  const EhbSimPlant ehb = make_ehb_plant(o);
  plant::EhbSensors<double> sensors(o.sensors, o.seed);
  const auto chain = make_ehb_controller<T>(o);
  auto plant_state = ehb.initial_state();
  auto chain_state = chain.initial_state();
  // Under the driver's pedal the EHB runs brake-by-wire: the simulator takes the pedal.
  if (o.scenario == "ehb-pedal") {
    ehb.set_mode(plant_state, plant::EhbMode::kBrakeByWire);
    ehb.settle_valves(plant_state);
  }

  const double duration = duration_of(o.scenario);
  const auto ticks = static_cast<std::size_t>(std::llround(duration / kTick));
  EhbMetricsAccumulator scoring(o.scenario);

  EhbRunResult result;
  auto& tr = result.trace;
  for (std::size_t k = 0; k < ticks; ++k) {
    const double t = double(k) * kTick;
    const EhbReference ref = ehb_reference(o.scenario, t);

    const auto m = sensors.sample(plant_state, ref.pedal_stroke_m, o.plant.circuit_count);
    const auto out = chain.step(chain_state, ehb_controller_input<T>(ref, m));
    const double torque = double(out.command);

    // The error is judged at the sampling instant t_k, where the DSP sees it: the
    // true pressure then against the desired pressure computed from that sample.
    const double p_des = double(out.reference);
    scoring.add(t, p_des, plant_state.master_pressure, m.master_pressure);
    tr.t_s.push_back(t);
    tr.pedal_stroke_m.push_back(ref.pedal_stroke_m);
    tr.p_des_pa.push_back(p_des);
    tr.p_m_pa.push_back(plant_state.master_pressure);
    tr.p_m_measured_pa.push_back(m.master_pressure);
    tr.p_w_pa.push_back(plant_state.wheel_pressure[0]);
    tr.friction_torque_nm.push_back(plant_state.friction_torque);
    tr.motor_speed_rad_s.push_back(plant_state.omega);
    tr.piston_stroke_m.push_back(plant_state.piston_stroke);
    tr.friction_compensation_nm.push_back(double(out.estimate));
    tr.fault.push_back(out.fault ? 1 : 0);

    plant::EhbInput<double> u;
    u.motor_torque = torque;
    u.push_rod_stroke = ehb.params().push_rod_stroke(ref.pedal_stroke_m);
    ehb.step(plant_state, u, kTick);
    tr.motor_torque_nm.push_back(plant_state.motor_torque);  // applied over [t_k, t_k+1)
  }

  result.metrics = scoring.metrics();
  result.duration_s = duration;
  return result;
}

}  // namespace

double ehb_scenario_duration(const std::string& scenario) {
  if (scenario == "ehb-rect") return 1.5;
  if (scenario == "ehb-step") return 5.0;
  if (scenario == "ehb-can-aeb") return kAebDuration;
  if (is_ehb_mode_scenario(scenario)) return ehb_mode_scenario_duration(scenario);
  return 4.5;
}

EhbReference ehb_reference(const std::string& scenario, double t) {
  static const auto profile = reference::paper_a_pedal_profile<double>();
  EhbReference ref;
  ref.pedal = scenario == "ehb-pedal";
  ref.pedal_stroke_m = ref.pedal ? profile.value(t) : 0.0;
  if (scenario == "ehb-rect") ref.pressure_request_pa = kRect.value(t);
  if (scenario == "ehb-step") ref.pressure_request_pa = t < kPrefillTime ? 0.0 : kStairs.value(t);
  if (scenario == "ehb-can-aeb") ref.pressure_request_pa = aeb_request(t);
  if (scenario == "ehb-failsafe") {  // the driver's pedal, brake-by-wire
    ref.pedal = true;
    ref.pedal_stroke_m = ehb_failsafe_pedal_stroke(t);
  }
  return ref;
}

EhbMetricsAccumulator::EhbMetricsAccumulator(const std::string& scenario) : scenario_(scenario) {
  const double duration = ehb_scenario_duration(scenario);
  for (auto* steps : {&truth_.steps, &measured_.steps}) {
    if (scenario == "ehb-rect") {
      steps->add_step({kRect.t_start, 0.0, kRect.amplitude, kRect.t_start + kRect.duration});
      steps->add_step({kRect.t_start + kRect.duration, kRect.amplitude, 0.0, duration});
    } else if (scenario == "ehb-step") {
      metrics::add_staircase_steps(*steps, kStairs, duration);
    } else if (scenario == "ehb-can-aeb") {
      double from = 0.0;
      for (std::size_t i = 0; i < std::size(kAeb); ++i) {
        const double end = i + 1 < std::size(kAeb) ? kAeb[i + 1].t : duration;
        steps->add_step({kAeb[i].t, from, kAeb[i].pressure_pa, end});
        from = kAeb[i].pressure_pa;
      }
    }
  }
}

void EhbMetricsAccumulator::add(double t, double p_des, double p_true, double p_measured) {
  for (auto [scoring, p] : {std::pair{&truth_, p_true}, std::pair{&measured_, p_measured}}) {
    scoring->steps.add(t, p_des, p);
    scoring->whole_run.add(t, p_des, p);
    if (t >= kStairs.t_start) scoring->scored.add(t, p_des, p);
  }
}

EhbMetrics EhbMetricsAccumulator::metrics() const {
  EhbMetrics mx;
  const bool pedal = scenario_ == "ehb-pedal" || is_ehb_mode_scenario(scenario_);
  const bool stairs = scenario_ == "ehb-step";
  // rmse_mpa's and rmse_total_mpa's windows of one scoring.
  auto rmse_pair = [&](const Scoring& sc, double& rmse, double& total) {
    if (pedal) {
      rmse = total = sc.whole_run.rmse() * 1e-6;
      return;
    }
    const auto s = sc.steps.summary();
    rmse = s.rmse_settled * 1e-6;
    total = (stairs ? sc.scored.rmse() : s.rmse_total) * 1e-6;
  };
  if (pedal) {
    mx = {truth_.whole_run.rmse() * 1e-6, truth_.whole_run.rmse() * 1e-6,
          truth_.whole_run.max_abs_error() * 1e-6, kNaN, kNaN, kNaN, kNaN};
    mx.step_figures = false;
  } else {
    const auto s = truth_.steps.summary();
    mx.rmse_mpa = s.rmse_settled * 1e-6;
    mx.rmse_total_mpa = (stairs ? truth_.scored.rmse() : s.rmse_total) * 1e-6;
    mx.max_abs_error_mpa = (stairs ? truth_.scored.max_abs_error() : s.max_abs_error) * 1e-6;
    mx.time_to_target_s = s.time_to_target;
    mx.rise_time_10_90_s = s.rise_time_10_90;
    mx.overshoot_mpa = s.overshoot * 1e-6;
    mx.steady_state_error_mpa = s.steady_state_error * 1e-6;
    mx.target_reached = s.all_reached;
    mx.risen = !std::isnan(s.rise_time_10_90);
    mx.steady_scored = s.all_steady_scored;
  }
  rmse_pair(measured_, mx.rmse_measured_mpa, mx.rmse_total_measured_mpa);
  mx.rmse_settled_mpa = pedal ? kNaN : mx.rmse_mpa;
  mx.rmse_settled_measured_mpa = pedal ? kNaN : mx.rmse_measured_mpa;
  if (!pedal) {
    // A run cut short (HIL --duration) before a step began has no step figures.
    for (std::size_t i = 0; i < truth_.steps.step_count(); ++i) {
      if (truth_.steps.step(i).samples() == 0) {
        mx.step_figures = mx.target_reached = mx.risen = mx.steady_scored = false;
        mx.rmse_mpa = mx.rmse_measured_mpa = mx.rmse_settled_mpa = kNaN;
        mx.rmse_settled_measured_mpa = kNaN;
      }
    }
  }
  return mx;
}

EhbSimPlant make_ehb_plant(const EhbScenarioOptions& o) {
  if (const Status s = o.plant.validate(); !s) bad_input("plant", s);
  if (const Status s = o.sensors.validate(); !s) bad_input("sensors", s);
  if (!(std::isfinite(o.friction_scale) && o.friction_scale >= 0))
    throw cli::InputError("plant.friction.scale: must be a finite number >= 0");
  const double k = o.friction_scale;
  plant::EhbTrueFriction<double>::Params truth;
  // Scale 0 is "no friction": LuGre needs positive levels, the Tustin curve does not.
  truth.use_second = o.friction_model == EhbFrictionModel::kTustin || k == 0;
  truth.second = o.plant_friction;
  for (auto* b : {&truth.second.positive, &truth.second.negative}) {
    b->f_c *= k;
    b->f_s *= k;
    b->f_v *= k;
  }
  // The structured model scales as a whole; σ0 with it keeps the pre-sliding distance.
  truth.first = o.actuator_friction;
  for (auto* b : {&truth.first.lugre.positive, &truth.first.lugre.negative}) {
    b->f_c *= k;
    b->f_s *= k;
    b->sigma0 *= k;
    b->sigma1 *= k;
    b->sigma2 *= k;
  }
  truth.first.load_coefficient_positive *= k;
  truth.first.load_coefficient_negative *= k;
  truth.first.ripple_amplitude *= k;
  if (truth.use_second) {
    if (const Status s = truth.second.validate(); !s) bad_input("plant.friction", s);
  } else if (const Status s = truth.first.validate(); !s) {
    bad_input("plant.friction.loaded_lugre", s);
  }
  return EhbSimPlant(o.plant, plant::EhbTrueFriction<double>(truth));
}

template <typename T>
control::EhbPressureController<T> make_ehb_controller(const EhbScenarioOptions& o) {
  using Chain = control::EhbPressureController<T>;
  auto p = field_cast<typename Chain::Params>(o.controller);
  p.set_plant_model(cast<T>(o.plant), cast<T>(o.sensors));
  if (o.identify_map) {
    auto base = o.controller.map;
    base.pedal_ratio = o.plant.pedal_ratio;
    const auto measured = measure_ps_curve(make_ehb_plant(o), base);
    if (!measured.fit.status)
      throw cli::RunError(std::string("controller.map: the P-S identification failed: ") +
                          measured.fit.status.field() + ": " + measured.fit.status.rule());
    p.map = cast<T>(measured.fit.params);
  }
  p.sample_time = T(kTick);
  const friction::FourLine<T> compensator(cast<T>(ehb_compensator(o)));
  Chain chain(p, compensator);
  if (const Status s = chain.status(); !s) bad_input("controller", s);
  return chain;
}

template control::EhbPressureController<double> make_ehb_controller<double>(
    const EhbScenarioOptions&);
template control::EhbPressureController<float> make_ehb_controller<float>(
    const EhbScenarioOptions&);


const std::vector<std::string>& ehb_scenarios() {
  static const std::vector<std::string> names{"ehb-rect",  "ehb-step",  "ehb-pedal",
                                              "ehb-can-aeb", "ehb-boost", "ehb-regen",
                                              "ehb-failsafe"};
  return names;
}

bool is_ehb_scenario(const std::string& name) {
  const auto& n = ehb_scenarios();
  return std::find(n.begin(), n.end(), name) != n.end();
}

control::EhbControllerType ehb_controller_type(const std::string& name) {
  if (name == "smc") return control::EhbControllerType::kSlidingMode;
  if (name == "pid") return control::EhbControllerType::kPid;
  if (name == "fuzzy") return control::EhbControllerType::kFuzzy;
  throw cli::InputError("--controller " + name + ": the EHB scenarios take smc|pid|fuzzy");
}

EhbRunResult run_ehb_scenario(const EhbScenarioOptions& options) {
  if (!is_ehb_scenario(options.scenario))
    throw cli::InputError("unknown EHB scenario '" + options.scenario + "'");
  if (is_ehb_mode_scenario(options.scenario)) return run_ehb_mode_scenario(options);
  return options.scalar == Scalar::kFloat ? run<float>(options) : run<double>(options);
}

}  // namespace ehctl::sim
