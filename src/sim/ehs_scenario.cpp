#include "sim/ehs_scenario.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "ehctl/friction/scaled_friction.hpp"
#include "ehctl/metrics.hpp"
#include "ehctl/reference/sine.hpp"
#include "ehctl/reference/square.hpp"
#include "errors.hpp"

namespace ehctl::sim {
namespace {


template <typename T>
EhsRunResult run_typed(const EhsScenarioOptions& o) {
  const auto plant = make_ehs_plant(o.plant, o.plant_friction, o.friction_scale);
  const control::EhsForceController<T> controller = make_ehs_controller<T>(o);
  plant::EhsSensors<double> sensors(o.sensors, o.seed);

  auto state = plant.equilibrium_state(ehs_force_command(o, 0.0));
  auto ctl = controller.initial_state();
  EhsRunResult r;
  const auto n = static_cast<std::size_t>(ehs_scenario_ticks(o));
  auto& tr = r.trace;
  for (auto* v :
       {&tr.t_s, &tr.force_command_n, &tr.load_cell_n, &tr.spring_force_n, &tr.pressure_force_n,
        &tr.friction_n, &tr.friction_estimate_n, &tr.valve_command, &tr.spool, &tr.position_m,
        &tr.velocity_m_s, &tr.velocity_estimate_m_s, &tr.p1_pa, &tr.p2_pa, &tr.supply_pa})
    v->reserve(n + 1);
  EhsMetricsAccumulator scoring(o);
  for (std::size_t k = 0; k <= n; ++k) {
    const double t = double(k) * kEhsTick;
    double rate = 0;
    const double command = ehs_force_command(o, t, &rate);
    const double spring = plant.spring_force(state);
    const auto m = sensors.sample(state, spring);
    auto input = ehs_controller_input<T>(command, rate, m);
    input.dt = T(kEhsTick);
    const auto out = controller.step(ctl, input);
    const double u = double(out.command);

    scoring.add(t, command, m.load_cell);
    tr.t_s.push_back(t);
    tr.force_command_n.push_back(command);
    tr.load_cell_n.push_back(m.load_cell);
    tr.spring_force_n.push_back(spring);
    tr.pressure_force_n.push_back(double(out.pressure_force));
    tr.friction_n.push_back(plant.true_friction(state.friction, state.velocity, state.p1, state.p2,
                                                 state.position));
    tr.friction_estimate_n.push_back(double(out.estimate));
    tr.valve_command.push_back(u);
    tr.spool.push_back(state.spool);
    tr.position_m.push_back(state.position);
    tr.velocity_m_s.push_back(state.velocity);
    tr.velocity_estimate_m_s.push_back(double(out.velocity));
    tr.p1_pa.push_back(state.p1);
    tr.p2_pa.push_back(state.p2);
    tr.supply_pa.push_back(state.supply_pressure);
    tr.fault.push_back(out.fault ? 1 : 0);
    if (k < n) plant.step(state, u, kEhsTick);
  }
  r.metrics = scoring.metrics();
  return r;
}

}  // namespace

std::int64_t ehs_scenario_ticks(const EhsScenarioOptions& o) {
  return static_cast<std::int64_t>(std::llround(o.duration_s / kEhsTick));
}

// Error at the maximum force command (paper B's "Fmax error"): for the sine the mean
// |F_cmd − F_loadcell| over ±50 ms around each instant of maximum command; for the
// square the mean over the last 10 % of each high plateau ("at maximum compression").
EhsMetricsAccumulator::EhsMetricsAccumulator(const EhsScenarioOptions& o)
    : scenario_(o.scenario), period_s_(o.period_s) {}

void EhsMetricsAccumulator::add(double t, double command, double load_cell) {
  all_.add(t, command, load_cell);
  const double P = period_s_;
  const double phase = std::fmod(t, P);
  // sine: maxima at P/2 + kP; square: high on [P/2, P) of each period (starts low)
  const bool at_max = scenario_ == "ehs-sine" ? std::abs(phase - P / 2) <= 0.05
                                              : phase >= P - 0.1 * P / 2 && phase < P;
  if (at_max) at_max_.add(t, command, load_cell);
}

EhsMetrics EhsMetricsAccumulator::metrics() const {
  EhsMetrics m;
  m.rmse_n = all_.rmse();
  m.max_abs_error_n = all_.max_abs_error();
  m.error_at_max_force_n = at_max_.mean_abs_error();
  m.max_force_reached = at_max_.count() > 0;
  return m;
}

template <typename T>
control::EhsForceController<T> make_ehs_controller(const EhsScenarioOptions& o) {
  return make_checked_controller<control::EhsForceController<T>>(o);
}

template control::EhsForceController<double> make_ehs_controller<double>(
    const EhsScenarioOptions&);
template control::EhsForceController<float> make_ehs_controller<float>(const EhsScenarioOptions&);

friction::LugreParams<double> scaled_lugre(friction::LugreParams<double> p, double scale) {
  return friction::scaled_friction(p, scale);
}

plant::EhsPlant<double> make_ehs_plant(const plant::EhsParams<double>& params,
                                       const friction::LugreParams<double>& truth, double scale) {
  if (const Status s = params.validate(); !s) bad_input("plant", s);
  if (const Status s = truth.validate(); !s) bad_input("plant.friction", s);
  if (!(scale > 0) || !std::isfinite(scale))
    throw cli::InputError("plant.friction.scale: must be > 0");
  return plant::EhsPlant<double>(params, friction::Lugre<double>(scaled_lugre(truth, scale)));
}

void bad_input(const std::string& what, const Status& s) {
  throw cli::InputError(what + "." + s.field() + ": " + s.rule());
}

const std::vector<std::string>& ehs_scenarios() {
  static const std::vector<std::string> names = {"ehs-sine", "ehs-square"};
  return names;
}

bool is_ehs_scenario(const std::string& name) {
  const auto& names = ehs_scenarios();
  return std::find(names.begin(), names.end(), name) != names.end();
}

double ehs_force_command(const EhsScenarioOptions& o, double t, double* rate) {
  if (o.scenario == "ehs-square") {
    // Starts low, high for the second half of every period (so the plant starts at rest).
    const reference::Square<double> sq{o.low_n, o.high_n, o.period_s, 0.5, o.period_s / 2};
    if (rate) *rate = 0;
    return sq.value(t);
  }
  const auto sine = reference::Sine<double>::between(o.low_n, o.high_n, o.period_s);
  if (rate) {
    constexpr double kTwoPi = 6.283185307179586;
    *rate = sine.amplitude * kTwoPi / o.period_s * std::cos(kTwoPi * t / o.period_s + sine.phase);
  }
  return sine.value(t);
}

EhsRunResult run_ehs_scenario(const EhsScenarioOptions& options) {
  if (!is_ehs_scenario(options.scenario))
    throw cli::InputError("unknown EHS scenario '" + options.scenario + "'");
  if (!(options.duration_s > 0) || !(options.period_s > 0) || !(options.high_n >= options.low_n))
    throw cli::InputError("scenario: duration, period > 0 and high >= low required");
  return options.scalar == Scalar::kFloat ? run_typed<float>(options) : run_typed<double>(options);
}

}  // namespace ehctl::sim
