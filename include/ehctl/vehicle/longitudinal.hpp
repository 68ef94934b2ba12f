#pragma once
/// @file
/// Minimal longitudinal vehicle for brake blending: one mass on wheels of one radius,
/// braked by the friction brakes (torque proportional to wheel-cylinder pressure) and
/// by the electric machine (regenerative torque at the wheels):
///
///   `m·dv/dt = −(T_fric + T_regen)/r_w`,  `T_fric = k_b·p_w`,  v >= 0 (a stopped car stays),
///
/// resistances (rolling, aerodynamic) left out: the deceleration is what the brakes
/// give. Units SI: kg, m, m/s, Pa, N·m, J.
///
/// @code
///   const ehctl::vehicle::LongitudinalVehicle<double> car;   // defaults below
///   auto s = car.initial_state(20.0);                         // 20 m/s
///   car.step(s, /*wheel pressure*/ 2e6, /*regen torque*/ 500.0, 1e-3);
/// @endcode
#include <algorithm>

#include "ehctl/core/fields.hpp"
#include "ehctl/core/status.hpp"

namespace ehctl::vehicle {

template <typename T>
struct LongitudinalVehicleParams {
  /// m [kg]: mid-size passenger car at kerb weight plus driver, 1500 kg (the same car the
  /// EHB's parameters are chosen for, ehb_params.hpp).
  T mass = T(1500);
  /// r_w [m]: dynamic rolling radius of a 205/55 R16 tyre: 0.203 m rim + 0.113 m
  /// sidewall unloaded (ETRTO size designation), ≈ 0.31 m loaded.
  T wheel_radius = T(0.31);
  /// k_b [N·m/Pa]: brake torque of all four wheels per unit wheel pressure,
  /// 2·μ·Σ A_w,i·r_eff,i with pad friction μ = 0.35 (organic pads 0.35–0.45, the low
  /// end), two Ø54 mm front pistons at r_eff = 0.105 m and two Ø38 mm rear at 0.095 m
  /// (the lumped caliper of ehb_params.hpp): 4.9e-4, i.e. ≈ 1 g at 10 MPa.
  T brake_torque_per_pa = T(4.875e-4);

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    EHCTL_FIELD(v, self, mass, "vehicle mass m", "kg", "mid-size car + driver (longitudinal.hpp)");
    EHCTL_FIELD(v, self, wheel_radius, "dynamic rolling radius r_w", "m",
                "205/55 R16 tyre, loaded");
    EHCTL_FIELD(v, self, brake_torque_per_pa, "brake gain k_b, wheel torque per wheel pressure",
                "N*m/Pa", "2*mu*sum(A_w*r_eff), mu 0.35 (longitudinal.hpp)");
  }

  Status validate() const {
    EHCTL_RETURN_IF_ERROR(check::positive(mass, "mass"));
    EHCTL_RETURN_IF_ERROR(check::positive(wheel_radius, "wheel_radius"));
    return check::positive(brake_torque_per_pa, "brake_torque_per_pa");
  }
};

template <typename T>
class LongitudinalVehicle {
 public:
  using Params = LongitudinalVehicleParams<T>;

  struct State {
    T speed = T(0);             ///< v [m/s], >= 0
    T distance = T(0);          ///< [m]
    T deceleration = T(0);      ///< −dv/dt over the last step [m/s²]
    T regen_energy = T(0);      ///< ∫ T_regen·v/r_w dt, at the wheels [J]
    T friction_energy = T(0);   ///< ∫ T_fric·v/r_w dt, heat in the brakes [J]
  };

  explicit LongitudinalVehicle(const Params& params = Params{})
      : params_(params), status_(params.validate()) {}

  const Params& params() const { return params_; }
  Status status() const { return status_; }

  State initial_state(T speed) const {
    State s;
    s.speed = std::max(speed, T(0));
    return s;
  }

  /// Friction brake torque at wheel pressure p [Pa] → [N·m] (no torque below 0 Pa).
  T friction_torque(T wheel_pressure) const {
    return params_.brake_torque_per_pa * std::max(wheel_pressure, T(0));
  }
  /// Deceleration a total wheel torque [N·m] gives [m/s²].
  T deceleration(T wheel_torque) const {
    return wheel_torque / (params_.wheel_radius * params_.mass);
  }
  /// Wheel torque that gives deceleration a [m/s²] → [N·m].
  T torque_for(T deceleration) const { return deceleration * params_.wheel_radius * params_.mass; }

  /// Advance `dt` [s] with the wheel pressure [Pa] and regenerative torque [N·m] held.
  /// The step that reaches v = 0 stops the car there (the brakes hold it), and the
  /// energies count only the speed actually lost.
  void step(State& s, T wheel_pressure, T regen_torque, T dt) const {
    const T fric = friction_torque(wheel_pressure);
    const T regen = std::max(regen_torque, T(0));
    const T total = fric + regen;
    const T a = deceleration(total);
    const T v0 = s.speed;
    const T v1 = std::max(v0 - a * dt, T(0));
    const T moving = a > T(0) ? (v0 - v1) / a : dt;  // time spent moving in this step
    const T mean_speed = (v0 + v1) / T(2);
    s.distance += mean_speed * moving;
    const T wheel_travel = mean_speed * moving / params_.wheel_radius;  // [rad]
    s.regen_energy += regen * wheel_travel;
    s.friction_energy += fric * wheel_travel;
    s.deceleration = dt > T(0) ? (v0 - v1) / dt : T(0);
    s.speed = v1;
  }

 private:
  Params params_;
  Status status_;
};

using LongitudinalVehicled = LongitudinalVehicle<double>;
using LongitudinalVehiclef = LongitudinalVehicle<float>;

}  // namespace ehctl::vehicle
