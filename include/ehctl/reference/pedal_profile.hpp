#pragma once
/// @file
/// Driver-like pedal profile: a piecewise-linear curve through N fixed breakpoints
/// `(t_i, value_i)`, held at value_0 before t_0 and at value_{N−1} after t_{N−1}:
///
///   r(t) = value_i + (value_{i+1} − value_i)·(t − t_i)/(t_{i+1} − t_i),  t_i <= t < t_{i+1}.
///
/// The breakpoints live in a `std::array` inside the object (no allocation, copyable,
/// usable as constexpr data); lookup is a binary search, O(log N).
/// `paper_a_pedal_profile()` is the documented default of the `ehb-pedal` scenario.
///
/// @code
///   using ehctl::reference::PedalProfile;
///   constexpr PedalProfile<double, 3> r{{{{0.0, 0.0}, {0.5, 0.08}, {1.0, 0.0}}}};
///   r.value(0.25);  // 0.04 m
/// @endcode

#include <array>
#include <cmath>
#include <cstddef>

#include "ehctl/core/status.hpp"

namespace ehctl::reference {

template <typename T>
struct Breakpoint {
  T t;      ///< [s]
  T value;  ///< [signal units]
};

template <typename T, std::size_t N>
struct PedalProfile {
  static_assert(N >= 1, "a profile needs at least one breakpoint");
  std::array<Breakpoint<T>, N> points;  ///< strictly increasing in t

  Status validate() const {
    for (std::size_t i = 0; i < N; ++i) {
      EHCTL_RETURN_IF_ERROR(check::finite(points[i].t, "points.t"));
      EHCTL_RETURN_IF_ERROR(check::finite(points[i].value, "points.value"));
      if (i > 0 && !(points[i].t > points[i - 1].t)) {
        return Status::error(StatusCode::kOrdering, "points.t", "must be strictly increasing");
      }
    }
    return Status::ok();
  }

  T start_time() const { return points[0].t; }
  T end_time() const { return points[N - 1].t; }

  T value(T t) const {
    if (!(t > points[0].t)) return points[0].value;
    if (t >= points[N - 1].t) return points[N - 1].value;
    // Largest i with t_i <= t (exists and is < N−1 by the two tests above).
    std::size_t lo = 0, hi = N - 1;
    while (hi - lo > 1) {
      const std::size_t mid = lo + (hi - lo) / 2;
      (points[mid].t <= t ? lo : hi) = mid;
    }
    const Breakpoint<T>& a = points[lo];
    const Breakpoint<T>& b = points[lo + 1];
    return a.value + (b.value - a.value) * ((t - a.t) / (b.t - a.t));
  }
  T operator()(T t) const { return value(t); }
};

/// Pedal stroke [m] for the `ehb-pedal` scenario, shaped after paper A §5.5 /
/// Fig. 18: a skilled driver's "distorted sinusoid" with ramp reversals at 1.7 s and
/// 2.0 s among others (where the paper sees its peak errors, the motor reversing).
/// Rest 0.3 s; apply to `peak` at 0.14·peak/0.1 m/s; hold; partial releases and
/// re-applies (to 0.60, 0.95, 0.45, 0.90 of the peak) reversing at 1.7, 2.0, 2.5,
/// 2.9 s; hold; full release by 4.0 s; rest to 4.5 s.
///
/// The default peak, 38 mm of pedal (11.2 mm of push rod at the 3.4 pedal ratio), is
/// where the default brake's measured P–S curve (`ehctl identify ps-curve`: 2.78 mm
/// idle stroke, then p = a·d + b·d² with a = 9.90e8 Pa/m, b = 4.12e8 Pa/m²) asks
/// 8.3 MPa (≈ 0.8 g): a firm stop, inside the 15 MPa clamp.
template <typename T>
constexpr PedalProfile<T, 11> paper_a_pedal_profile(T peak = T(0.038)) {
  return PedalProfile<T, 11>{{{{T(0.0), T(0.00) * peak},
                               {T(0.3), T(0.00) * peak},
                               {T(1.0), T(1.00) * peak},
                               {T(1.3), T(1.00) * peak},
                               {T(1.7), T(0.60) * peak},
                               {T(2.0), T(0.95) * peak},
                               {T(2.5), T(0.45) * peak},
                               {T(2.9), T(0.90) * peak},
                               {T(3.3), T(0.90) * peak},
                               {T(4.0), T(0.00) * peak},
                               {T(4.5), T(0.00) * peak}}}};
}

}  // namespace ehctl::reference
