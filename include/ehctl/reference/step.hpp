#pragma once
/// @file
/// Reference profiles are cheap const functors of time: `T value(T t) const` (and
/// `operator()`), no state, no allocation. Each is an aggregate of its parameters
/// with `validate()`: a profile *is* its parameters, so a separate Params/State pair
/// would add nothing.
///
/// Step: `r(t) = initial` for t < t_step, `final_value` for t >= t_step.
///
/// @code
///   const ehctl::reference::Step<double> r{0.1, 0.0, 1e6};  // 1 MPa at 0.1 s
///   const double p_des = r.value(t);
/// @endcode

#include "ehctl/core/status.hpp"

namespace ehctl::reference {

template <typename T>
struct Step {
  T t_step = T(0);       ///< step time [s]
  T initial = T(0);      ///< value before [signal units]
  T final_value = T(1);  ///< value from t_step on [signal units]

  Status validate() const {
    EHCTL_RETURN_IF_ERROR(check::finite(t_step, "t_step"));
    EHCTL_RETURN_IF_ERROR(check::finite(initial, "initial"));
    return check::finite(final_value, "final_value");
  }

  T value(T t) const { return t < t_step ? initial : final_value; }
  T operator()(T t) const { return value(t); }
};

}  // namespace ehctl::reference
