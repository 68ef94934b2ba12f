#include "sim/ehs_hold_ripple.hpp"

#include <cmath>
#include <cstddef>

namespace ehctl::sim {

double ehs_hold_ripple_n(const EhsTrace& tr, double area, double half_period_s, double settle_s,
                         int half_window) {
  const std::size_t n = tr.t_s.size();
  if (n < 2 || half_window < 0 || !(half_period_s > 0)) return std::nan("");
  // Hold and position in it by sample index, not by fmod of t (k·dt falls either side of
  // a multiple of the half period).
  const double dt = tr.t_s[1] - tr.t_s[0];
  if (!(dt > 0) || tr.p1_pa.size() < n || tr.p2_pa.size() < n) return std::nan("");
  const auto per_hold = static_cast<std::size_t>(std::llround(half_period_s / dt));
  const auto settle = static_cast<std::size_t>(std::llround(settle_s / dt));
  const auto w = static_cast<std::size_t>(half_window);
  if (per_hold == 0) return std::nan("");
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t i = w; i + w < n; ++i) {
    const std::size_t phase = i % per_hold;
    if (phase < settle || phase < w || phase + w >= per_hold) continue;
    double mean = 0;
    for (std::size_t j = i - w; j <= i + w; ++j) mean += tr.p1_pa[j] - tr.p2_pa[j];
    mean /= double(2 * w + 1);
    const double d = (tr.p1_pa[i] - tr.p2_pa[i] - mean) * area;
    sum += d * d;
    ++count;
  }
  return count ? std::sqrt(sum / double(count)) : std::nan("");
}

double ehs_force_ripple_n(const EhsTrace& tr, double area, double settle_s, int half_window) {
  if (tr.t_s.size() < 2) return std::nan("");
  const double dt = tr.t_s[1] - tr.t_s[0];
  return ehs_hold_ripple_n(tr, area, dt * double(tr.t_s.size()), settle_s, half_window);
}

double ehs_valve_at_limit_share(const EhsTrace& tr, double settle_s, double limit) {
  std::size_t at_limit = 0, count = 0;
  for (std::size_t i = 0; i < tr.t_s.size() && i < tr.valve_command.size(); ++i) {
    if (tr.t_s[i] < settle_s) continue;
    ++count;
    if (std::abs(tr.valve_command[i]) >= limit * (1 - 1e-9)) ++at_limit;
  }
  return count ? double(at_limit) / double(count) : std::nan("");
}

int ehs_velocity_reversals(const EhsTrace& tr, double threshold) {
  int count = 0, sign = 0;
  for (double v : tr.velocity_m_s) {
    const int s = v > threshold ? 1 : (v < -threshold ? -1 : 0);
    if (s != 0 && sign != 0 && s != sign) ++count;
    if (s != 0) sign = s;
  }
  return count;
}

}  // namespace ehctl::sim
