#pragma once
/// @file
/// Staircase (the `ehb-step` test): from `base`, `steps` steps of `step_height` up,
/// one every `hold_time` starting at `t_start`, then `steps` steps back down to base:
///
///   level(k) = k + 1 for 0 <= k < n,  2n − 1 − k for n <= k < 2n,  0 otherwise,
///   k = floor((t − t_start)/hold_time),  r(t) = base + h·level(k).
///
/// So with n = 3: base, +1h, +2h, +3h, +2h, +1h, base — 2n steps, each held
/// hold_time (the last one, back at base, for ever). `step_time(i)`, `level_before(i)`
/// and `level_after(i)` enumerate the steps for metrics (see metrics.hpp).
///
/// @code
///   const ehctl::reference::Staircase<double> r{0.5, 0.0, 1e6, 3, 1.0};  // 1 MPa steps
///   for (int i = 0; i < r.step_count(); ++i) { r.step_time(i); r.level_after(i); }
/// @endcode

#include <cmath>

#include "ehctl/core/status.hpp"

namespace ehctl::reference {

template <typename T>
struct Staircase {
  T t_start = T(0);      ///< time of the first step [s]
  T base = T(0);         ///< value before the first and after the last step
  T step_height = T(1);  ///< height of each step [signal units], != 0
  int steps = 1;         ///< steps up (as many come down), >= 1
  T hold_time = T(1);    ///< time between steps [s], > 0

  Status validate() const {
    EHCTL_RETURN_IF_ERROR(check::finite(t_start, "t_start"));
    EHCTL_RETURN_IF_ERROR(check::finite(base, "base"));
    EHCTL_RETURN_IF_ERROR(check::finite(step_height, "step_height"));
    if (step_height == T(0)) {
      return Status::error(StatusCode::kOutOfRange, "step_height", "must be != 0");
    }
    if (steps < 1) return Status::error(StatusCode::kNotPositive, "steps", "must be >= 1");
    return check::positive(hold_time, "hold_time");
  }

  /// Number of steps (up and down): 2·steps.
  int step_count() const { return 2 * steps; }
  /// Time of step i (0-based) [s].
  T step_time(int i) const { return t_start + T(i) * hold_time; }
  /// Level (in multiples of step_height) held before / after step i.
  int level_before(int i) const { return level(i - 1); }
  int level_after(int i) const { return level(i); }
  /// Value held before / after step i [signal units].
  T value_before(int i) const { return base + step_height * T(level_before(i)); }
  T value_after(int i) const { return base + step_height * T(level_after(i)); }

  T value(T t) const {
    if (!(t >= t_start)) return base;
    const T k = std::floor((t - t_start) / hold_time);
    // Compare in T before converting: a huge t must not overflow the int cast.
    if (k >= T(2 * steps)) return base;
    return base + step_height * T(level(static_cast<int>(k)));
  }
  T operator()(T t) const { return value(t); }

 private:
  int level(int k) const {
    if (k < 0 || k >= 2 * steps) return 0;
    return k < steps ? k + 1 : 2 * steps - 1 - k;
  }
};

}  // namespace ehctl::reference
