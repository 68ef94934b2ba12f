#pragma once
/// @file
/// The backup hydraulic relation: where the EHB settles when the driver alone
/// brakes through the pedal cylinder and the NO valve (motor off, nut home, every
/// flow stopped, all pressures equal along each fluid path). Built from the parts'
/// static equations, not from the plant's time integration:
///
///   master chamber and calipers: `A_m·dx_p = V_m(x_p)/β·dp_m + Σ dV_w,i(p_m)`
///     from x_p = port stroke at p_m = 0 (ahead of it the chamber vents: p_m = 0);
///   piston: `p_l·A_l = p_m·A_m + F_ret(x_p)`  (its seal friction sits in the rotor's
///     friction model; the nut has left it);
///   low chamber and pedal cylinder (p_c = p_l, no flow through the NO valve):
///     `A_c·dx_r = A_l·dx_p + (V_l(x_p) + V_c(x_r))/β·dp_l` from x_r = port stroke;
///   push rod: `F_rod = p_c·A_c + F_r(x_r)`.
///
/// The curve is integrated along p_m in `kSteps` steps (the calipers' P-V curve in
/// closed form, the chambers' compression at each step's midpoint); the inverse functions bisect on it. No allocation; O(kSteps) per
/// point, O(60·kSteps) per inverse: host or setup-time code, not a per-tick call.
/// Units: Pa, m, N.

#include <algorithm>

#include "ehctl/plant/ehb_params.hpp"

namespace ehctl::plant {

/// One point of the backup relation.
template <typename T>
struct EhbBackupPoint {
  T master_pressure = T(0);       ///< p_m [Pa]
  T piston_stroke = T(0);         ///< x_p [m]
  T low_chamber_pressure = T(0);  ///< p_l = p_c [Pa]
  T push_rod_stroke = T(0);       ///< x_r [m]
  T push_rod_force = T(0);        ///< driver's force on the rod [N]
};

template <typename T>
class EhbBackupRelation {
 public:
  static constexpr int kSteps = 400;

  explicit EhbBackupRelation(const EhbParams<T>& params) : p_(params) {}

  /// The settled state at master pressure `p_m` [Pa] (p_m >= 0).
  EhbBackupPoint<T> at_pressure(T p_m) const {
    const auto& pc = p_.pedal_cylinder;
    const T beta = p_.bulk_modulus;
    // Up to the master port: the piston travels with p_m = 0, the driver only
    // compressing the low chamber and pedal cylinder to hold the return spring.
    T x = p_.idle_stroke;
    T p_l = return_force(x) / p_.low_chamber_area;
    T x_r = pc.port_stroke +
            (p_.low_chamber_area * x + (low_volume(x) + pedal_volume(pc.port_stroke)) / beta * p_l) /
                pc.area;
    const T dp = std::max(p_m, T(0)) / T(kSteps);
    T p = T(0);
    for (int k = 0; k < kSteps && dp > T(0); ++k) {
      // Calipers exactly (their P-V curve is closed-form), the chamber's compression
      // with its volume at the step's midpoint.
      const T caliper = caliper_volume(p + dp) - caliper_volume(p);
      const T x_mid = x + T(0.5) * (caliper + chamber_volume(x) / beta * dp) / p_.piston_area;
      const T x_next = x + (caliper + chamber_volume(x_mid) / beta * dp) / p_.piston_area;
      const T p_l_next = ((p + dp) * p_.piston_area + return_force(x_next)) / p_.low_chamber_area;
      const T compliance = (low_volume(T(0.5) * (x + x_next)) + pedal_volume(x_r)) / beta;
      x_r += (p_.low_chamber_area * (x_next - x) + compliance * (p_l_next - p_l)) / pc.area;
      x = x_next;
      p_l = p_l_next;
      p += dp;
    }
    EhbBackupPoint<T> out;
    out.master_pressure = std::max(p_m, T(0));
    out.piston_stroke = x;
    out.low_chamber_pressure = p_l;
    out.push_rod_stroke = x_r;
    out.push_rod_force = p_l * pc.area + pc.return_force(x_r);
    return out;
  }

  /// Settled master pressure [Pa] at push-rod stroke `x_r` [m]; 0 ahead of the
  /// pressure onset, `p_hi` if the stroke is beyond what `p_hi` reaches.
  T pressure_at_push_rod(T x_r, T p_hi = T(30e6)) const {
    return bisect([&](T p) { return at_pressure(p).push_rod_stroke; }, x_r, p_hi);
  }

  /// Settled master pressure [Pa] for a driver's push-rod force `f` [N].
  T pressure_at_force(T f, T p_hi = T(30e6)) const {
    return bisect([&](T p) { return at_pressure(p).push_rod_force; }, f, p_hi);
  }

 private:
  T return_force(T x) const { return p_.return_preload + p_.return_stiffness * x; }
  T low_volume(T x) const { return p_.low_chamber_volume + p_.low_chamber_area * x; }
  T pedal_volume(T x_r) const {
    const auto& pc = p_.pedal_cylinder;
    return pc.dead_volume + std::max(pc.stroke - x_r, T(0)) * pc.area;
  }
  T chamber_volume(T x) const {
    return std::max(p_.max_stroke - x, T(0)) * p_.piston_area + p_.dead_volume;
  }
  T caliper_volume(T p) const {
    T v = T(0);
    for (int i = 0; i < p_.circuit_count; ++i) v += p_.circuits[static_cast<std::size_t>(i)].volume(p);
    return v;
  }

  template <class F>
  static T bisect(F&& value, T target, T p_hi) {
    if (!(target > value(T(0)))) return T(0);
    if (!(target < value(p_hi))) return p_hi;
    T lo = T(0), hi = p_hi;
    for (int k = 0; k < 60 && hi - lo > T(1e-9) * p_hi; ++k) {
      const T mid = T(0.5) * (lo + hi);
      (value(mid) < target ? lo : hi) = mid;
    }
    return T(0.5) * (lo + hi);
  }

  EhbParams<T> p_;
};

}  // namespace ehctl::plant
