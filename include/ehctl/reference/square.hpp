#pragma once
/// @file
/// Square wave between `low` and `high`: `high` for the first `duty` fraction of
/// every period starting at t0, `low` for the rest and before t0.
///
///   phase = frac((t − t0)/period),  r(t) = high if phase < duty else low.
///
/// Paper B's square force command: `Square<double>{300, 3000, 6}` (with t0 = 0 the
/// first half period is high; set t0 = period/2 to start low).
///
/// @code
///   const ehctl::reference::Square<double> r{300.0, 3000.0, 6.0};
/// @endcode

#include <cmath>

#include "ehctl/core/status.hpp"

namespace ehctl::reference {

template <typename T>
struct Square {
  T low = T(0);     ///< [signal units]
  T high = T(1);    ///< [signal units], >= low
  T period = T(1);  ///< [s], > 0
  T duty = T(0.5);  ///< fraction of the period at `high`, in (0, 1)
  T t0 = T(0);      ///< start of the first high phase [s]

  Status validate() const {
    EHCTL_RETURN_IF_ERROR(check::finite(low, "low"));
    EHCTL_RETURN_IF_ERROR(check::finite(high, "high"));
    if (high < low) return Status::error(StatusCode::kOrdering, "high", "must be >= low");
    EHCTL_RETURN_IF_ERROR(check::positive(period, "period"));
    if (!(duty > T(0) && duty < T(1))) {
      return Status::error(StatusCode::kOutOfRange, "duty", "must be in (0, 1)");
    }
    return check::finite(t0, "t0");
  }

  T value(T t) const {
    if (!(t >= t0)) return low;
    const T cycles = (t - t0) / period;
    return cycles - std::floor(cycles) < duty ? high : low;
  }
  T operator()(T t) const { return value(t); }
};

}  // namespace ehctl::reference
