#include "sim/ehb_ps_curve.hpp"

#include <algorithm>
#include <cmath>

#include "sim/ehb_scenario.hpp"

namespace ehctl::sim {

PsCurveResult measure_ps_curve(const plant::EhbPlant<double, plant::EhbTrueFriction<double>>& plant,
                               const control::PressureMapParams<double>& base,
                               const PsCurveExperiment& e) {
  auto s = plant.initial_state();
  plant.set_mode(s, plant::EhbMode::kBackup);
  plant.settle_valves(s);
  const auto ticks = static_cast<std::size_t>(std::ceil(e.final_stroke / e.ramp_rate / kEhbTick));
  PsCurveResult r;
  r.t_s.reserve(ticks);
  r.push_rod_stroke_m.reserve(ticks);
  r.master_pressure_pa.reserve(ticks);
  plant::EhbInput<double> u;  // motor unpowered
  double p_top = 0.0;
  for (std::size_t k = 1; k <= ticks; ++k) {
    u.push_rod_stroke = std::min(e.final_stroke, e.ramp_rate * double(k) * kEhbTick);
    plant.step(s, u, kEhbTick);
    r.t_s.push_back(s.time);
    r.push_rod_stroke_m.push_back(s.push_rod_stroke);
    r.master_pressure_pa.push_back(s.master_pressure);
    p_top = std::max(p_top, s.master_pressure);
  }
  r.fit = control::fit_pressure_map_with_idle(r.push_rod_stroke_m.data(),
                                              r.master_pressure_pa.data(), r.t_s.size(),
                                              e.fit_min_pressure, e.fit_max_fraction * p_top, base);
  return r;
}

}  // namespace ehctl::sim
