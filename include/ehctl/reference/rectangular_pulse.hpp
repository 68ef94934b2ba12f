#pragma once
/// @file
/// Rectangular pulse (the `ehb-rect` request, 0 → 10 MPa → 0): `base` before
/// `t_start`, `amplitude` from t_start for `duration`, then `base` again. With a
/// finite `ramp_rate` r [units/s] the edges become ramps of slope ±r, the rise
/// starting at t_start and the fall at t_start + duration (from wherever the rise
/// got to, if it had not finished):
///
///   h = |amplitude − base|,  up(t) = clamp(r·(t − t_start), 0, h),
///   r(t) = base + sgn(amplitude − base)·max(0, up(min(t, t_end)) − r·max(0, t − t_end)).
///
/// An infinite ramp_rate (the default) is an ideal pulse.
///
/// @code
///   const ehctl::reference::RectangularPulse<double> r{0.1, 1.0, 10e6};  // 10 MPa for 1 s
/// @endcode

#include <cmath>
#include <limits>

#include "ehctl/core/status.hpp"

namespace ehctl::reference {

template <typename T>
struct RectangularPulse {
  T t_start = T(0);                                  ///< start of the rise [s]
  T duration = T(1);                                 ///< start of rise to start of fall [s], > 0
  T amplitude = T(1);                                ///< value on the pulse [signal units]
  T base = T(0);                                     ///< value off the pulse [signal units]
  T ramp_rate = std::numeric_limits<T>::infinity();  ///< edge slope [units/s], > 0 (inf: ideal)

  Status validate() const {
    EHCTL_RETURN_IF_ERROR(check::finite(t_start, "t_start"));
    EHCTL_RETURN_IF_ERROR(check::positive(duration, "duration"));
    EHCTL_RETURN_IF_ERROR(check::finite(amplitude, "amplitude"));
    EHCTL_RETURN_IF_ERROR(check::finite(base, "base"));
    if (std::isnan(ramp_rate) || !(ramp_rate > T(0))) {
      return Status::error(StatusCode::kNotPositive, "ramp_rate", "must be > 0 (inf: ideal edges)");
    }
    return Status::ok();
  }

  T value(T t) const {
    const T t_end = t_start + duration;
    if (std::isinf(ramp_rate)) return (t >= t_start && t < t_end) ? amplitude : base;
    if (!(t > t_start)) return base;
    const T delta = amplitude - base;
    const T h = std::abs(delta);
    const T up = std::fmin(ramp_rate * (std::fmin(t, t_end) - t_start), h);
    const T down = t > t_end ? ramp_rate * (t - t_end) : T(0);
    const T magnitude = std::fmax(T(0), up - down);
    return base + (delta < T(0) ? -magnitude : magnitude);
  }
  T operator()(T t) const { return value(t); }
};

}  // namespace ehctl::reference
