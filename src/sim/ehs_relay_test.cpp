#include "sim/ehs_relay_test.hpp"

#include <algorithm>
#include <cmath>

#include "errors.hpp"

namespace ehctl::sim {

RelayTestResult analyse_relay_oscillation(const std::vector<double>& t,
                                          const std::vector<double>& e, double relay_amplitude) {
  RelayTestResult r;
  r.relay_amplitude = relay_amplitude;
  const std::size_t n = std::min(t.size(), e.size());
  if (n < 3) return r;
  double mean = 0;
  for (std::size_t i = 0; i < n; ++i) mean += e[i];
  mean /= double(n);
  std::vector<std::size_t> up;  // first sample at or above the mean after one below it
  for (std::size_t i = 1; i < n; ++i)
    if (e[i - 1] - mean < 0 && e[i] - mean >= 0) up.push_back(i);
  if (up.size() < 2) return r;
  double amplitude_sum = 0;
  for (std::size_t c = 0; c + 1 < up.size(); ++c) {
    const auto [lo, hi] = std::minmax_element(e.begin() + long(up[c]), e.begin() + long(up[c + 1]));
    amplitude_sum += (*hi - *lo) / 2;
  }
  r.cycles = int(up.size() - 1);
  r.ultimate_period_s = (t[up.back()] - t[up.front()]) / double(r.cycles);
  r.amplitude_n = amplitude_sum / double(r.cycles);
  constexpr double kPi = 3.14159265358979323846;
  r.ultimate_gain = r.amplitude_n > 0 ? 4 * relay_amplitude / (kPi * r.amplitude_n) : 0;
  return r;
}

RelayTestResult ehs_relay_test(const EhsScenarioOptions& o, double setpoint_n,
                               double relay_amplitude, double duration_s, double settle_s) {
  const auto plant = make_ehs_plant(o.plant, o.plant_friction, o.friction_scale);
  if (const Status s = o.sensors.validate(); !s) bad_input("sensors", s);
  plant::EhsSensors<double> sensors(o.sensors, o.seed);
  auto state = plant.equilibrium_state(setpoint_n);
  const double area = plant.area();
  std::vector<double> t, force;
  const auto n = static_cast<std::size_t>(std::llround(duration_s / kEhsTick));
  for (std::size_t k = 0; k <= n; ++k) {
    const double time = double(k) * kEhsTick;
    const auto m = sensors.sample(state, plant.spring_force(state));
    const double f = (m.p1 - m.p2) * area;
    const double u = setpoint_n - f >= 0 ? relay_amplitude : -relay_amplitude;
    if (time >= settle_s) {
      t.push_back(time);
      force.push_back(f);
    }
    if (k < n) plant.step(state, u, kEhsTick);
  }
  RelayTestResult r = analyse_relay_oscillation(t, force, relay_amplitude);
  if (r.cycles < 3 || !(r.ultimate_gain > 0))
    throw cli::RunError("relay test: no sustained oscillation (" + std::to_string(r.cycles) +
                        " cycles)");
  return r;
}

control::Pid<double>::Params ziegler_nichols_from_relay(const RelayTestResult& relay,
                                                        control::Pid<double>::Params base) {
  const auto zn = control::ziegler_nichols(relay.ultimate_gain, relay.ultimate_period_s,
                                           control::ZieglerNicholsRule::kPID);
  base.kp = zn.kp;
  base.ki = zn.ki;
  base.kd = zn.kd;
  return base;
}

}  // namespace ehctl::sim
