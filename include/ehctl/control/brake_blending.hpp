#pragma once
/// @file
/// Regenerative / friction brake blending (paper A §2, mode 4): the driver's demand,
/// as a wheel torque, goes to the electric machine up to its regenerative limit; the
/// friction brakes take the rest, as a wheel-pressure request for the EHB:
///
///   `T_regen = min(T_demand, T_regen,max)`,  `p_fric = (T_demand − T_regen)/k_b`.
///
/// Units: N·m at the wheels, Pa, k_b in N·m/Pa (vehicle/longitudinal.hpp).
///
/// @code
///   const auto split = ehctl::control::blend_brakes(1500.0, 800.0, 4.875e-4);
///   // split.regen_torque = 800 N·m, split.friction_pressure = 1.44 MPa
/// @endcode
#include <algorithm>
#include <cmath>
#include <limits>

namespace ehctl::control {

template <typename T>
struct BrakeSplit {
  T regen_torque = T(0);       ///< asked of the electric machine [N·m]
  T friction_pressure = T(0);  ///< asked of the friction brakes [Pa]
};

/// Split a demand [N·m] (<= 0: no braking) between regeneration, limited to
/// `regen_limit` [N·m], and the friction brakes of gain `brake_torque_per_pa` [N·m/Pa].
/// Non-finite inputs give no regeneration and a NaN pressure (the controller's guard
/// then holds and flags it).
template <typename T>
BrakeSplit<T> blend_brakes(T demand_torque, T regen_limit, T brake_torque_per_pa) {
  BrakeSplit<T> s;
  if (!std::isfinite(demand_torque) || !std::isfinite(regen_limit) ||
      !(brake_torque_per_pa > T(0))) {
    s.friction_pressure = std::numeric_limits<T>::quiet_NaN();
    return s;
  }
  const T demand = std::max(demand_torque, T(0));
  s.regen_torque = std::min(demand, std::max(regen_limit, T(0)));
  s.friction_pressure = (demand - s.regen_torque) / brake_torque_per_pa;
  return s;
}

}  // namespace ehctl::control
