#include "sim/dcm_scenario.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "ehctl/core/math.hpp"
#include "ehctl/friction/scaled_friction.hpp"
#include "errors.hpp"
#include "sim/ehs_scenario.hpp"  // bad_input

namespace ehctl::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <typename T>
DcmRunResult run_typed(const DcmScenarioOptions& o) {
  const auto plant = make_dcm_plant(o.plant, o.plant_friction, o.friction_scale);
  const control::DcmPositionController<T> controller = make_dcm_controller<T>(o);
  plant::DcmSensors<double> sensors(o.sensors, o.seed);

  auto state = plant.initial_state(dcm_position_reference(o, 0.0));
  auto ctl = controller.initial_state();
  DcmRunResult r;
  const auto n = static_cast<std::size_t>(dcm_scenario_ticks(o));
  auto& tr = r.trace;
  for (auto* v : {&tr.t_s, &tr.position_reference_rad, &tr.position_rad, &tr.position_measured_rad,
                  &tr.velocity_rad_s, &tr.velocity_estimate_rad_s, &tr.velocity_reference_rad_s,
                  &tr.current_a, &tr.current_measured_a, &tr.voltage_v, &tr.friction_torque_nm,
                  &tr.friction_compensation_nm})
    v->reserve(n + 1);
  DcmMetricsAccumulator scoring(o);
  for (std::size_t k = 0; k <= n; ++k) {
    const double t = double(k) * kDcmTick;
    const double reference = dcm_position_reference(o, t);
    const auto m = sensors.sample(state);
    auto input = dcm_controller_input<T>(reference, m);
    input.dt = T(kDcmTick);
    const auto out = controller.step(ctl, input);
    const double u = double(out.command);

    scoring.add(t, reference, state.position);
    tr.t_s.push_back(t);
    tr.position_reference_rad.push_back(reference);
    tr.position_rad.push_back(state.position);
    tr.position_measured_rad.push_back(m.position);
    tr.velocity_rad_s.push_back(state.velocity);
    tr.velocity_estimate_rad_s.push_back(double(out.velocity));
    tr.velocity_reference_rad_s.push_back(double(out.velocity_reference));
    tr.current_a.push_back(state.current);
    tr.current_measured_a.push_back(m.current);
    tr.voltage_v.push_back(u);
    tr.friction_torque_nm.push_back(state.friction_torque);
    tr.friction_compensation_nm.push_back(double(out.estimate));
    tr.fault.push_back(out.fault ? 1 : 0);
    if (k < n) plant.step(state, u, kDcmTick);
  }
  r.metrics = scoring.metrics();
  return r;
}

}  // namespace

const reference::Staircase<double>& dcm_staircase() {
  static const reference::Staircase<double> stairs{0.1, 0.0, kPi<double> / 2, 2, 0.5};
  return stairs;
}

double dcm_position_reference(const DcmScenarioOptions&, double t) {
  return dcm_staircase().value(t);
}

std::int64_t dcm_scenario_ticks(const DcmScenarioOptions& o) {
  return static_cast<std::int64_t>(std::llround(o.duration_s / kDcmTick));
}

// Each step judged until the next, the last until the scenario's end.
DcmMetricsAccumulator::DcmMetricsAccumulator(const DcmScenarioOptions& o) {
  metrics::add_staircase_steps(steps_, dcm_staircase(), o.duration_s);
}

void DcmMetricsAccumulator::add(double t, double reference, double position) {
  steps_.add(t, reference, position);
}

DcmMetrics DcmMetricsAccumulator::metrics() const {
  const auto s = steps_.summary();
  DcmMetrics m{s.rmse_settled,  s.rmse_total, s.max_abs_error, s.time_to_target,
               s.rise_time_10_90, s.overshoot, s.steady_state_error};
  m.target_reached = s.all_reached;
  m.risen = !std::isnan(s.rise_time_10_90);
  m.steady_scored = s.all_steady_scored;
  // A run cut short (HIL --duration) before a step began has no step figures.
  for (std::size_t i = 0; i < steps_.step_count(); ++i) {
    if (steps_.step(i).samples() == 0) {
      m.step_figures = m.target_reached = m.risen = m.steady_scored = false;
      m.rmse_rad = m.time_to_target_s = m.rise_time_10_90_s = kNaN;
      m.overshoot_rad = m.steady_state_error_rad = kNaN;
    }
  }
  return m;
}

template <typename T>
control::DcmPositionController<T> make_dcm_controller(const DcmScenarioOptions& o) {
  return make_checked_controller<control::DcmPositionController<T>>(o);
}

template control::DcmPositionController<double> make_dcm_controller<double>(
    const DcmScenarioOptions&);
template control::DcmPositionController<float> make_dcm_controller<float>(
    const DcmScenarioOptions&);

plant::DcmPlant<double> make_dcm_plant(const plant::DcmParams<double>& params,
                                       const friction::TustinParams<double>& truth,
                                       double scale) {
  if (const Status s = params.validate(); !s) bad_input("plant", s);
  if (const Status s = truth.validate(); !s) bad_input("plant.friction", s);
  if (!(scale >= 0) || !std::isfinite(scale))
    throw cli::InputError("plant.friction.scale: must be >= 0");
  return plant::DcmPlant<double>(params,
                                 friction::Tustin<double>(friction::scaled_friction(truth, scale)));
}

const std::vector<std::string>& dcm_scenarios() {
  static const std::vector<std::string> names = {"dcm-step"};
  return names;
}

bool is_dcm_scenario(const std::string& name) {
  const auto& names = dcm_scenarios();
  return std::find(names.begin(), names.end(), name) != names.end();
}

DcmRunResult run_dcm_scenario(const DcmScenarioOptions& options) {
  if (!is_dcm_scenario(options.scenario))
    throw cli::InputError("unknown DC-motor scenario '" + options.scenario + "'");
  if (!(options.duration_s > 0)) throw cli::InputError("scenario: duration > 0 required");
  return options.scalar == Scalar::kFloat ? run_typed<float>(options) : run_typed<double>(options);
}

}  // namespace ehctl::sim
