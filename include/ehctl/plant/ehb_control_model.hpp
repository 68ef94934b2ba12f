#pragma once
/// @file
/// Control-oriented EHB model (paper A §3.2), derived from the full model of
/// ehb_plant.hpp by treating the hydraulics as quasi-static: states
/// `x1 = θ` [rad], `x2 = ω` [rad/s], `x3 = p_m` [Pa],
///
///   `dx1/dt = x2`,
///   `dx2/dt = (T_m − T_f − c_p·x3 − B_m·x2)/J_e`,   c_p = P_h·A_m/(2π·η_f) while the
///   motor drives (x2 >= 0), c_b = P_h·A_m·η_b/2π while the pressure back-drives it,
///   `dx3/dt = K_h·x2` past the idle stroke (0 inside it),
///   `K_h = (A_m·P_h/2π)/(V_m/β + Σ A_w²/k_w)`,
///
/// i.e. the master and wheel pressures move together (the lines' ~1 ms lag and the
/// chamber's ~34 µs are neglected) along the lumped pressure–volume curve. Pressure
/// has relative degree 2 in T_m. The sliding-mode controller's equivalent control is
/// built on it; `paper A §5.1` validates it against the rig, our test against the full
/// plant.
///
/// @code
///   const auto model = ehctl::plant::EhbControlModel<float>::from_plant(ehctl::plant::EhbParams<float>{});
///   auto x = model.initial_state();
///   model.step(x, /*motor torque*/ 1.0f, /*friction*/ 0.15f, 1e-3f);
/// @endcode

#include <Eigen/Core>

#include "ehctl/core/integrators.hpp"
#include "ehctl/core/status.hpp"
#include "ehctl/plant/ehb_params.hpp"

namespace ehctl::plant {

template <typename T>
class EhbControlModel {
 public:
  using Vector = Eigen::Matrix<T, 3, 1>;  ///< [θ, ω, p_m]

  struct Params {
    T inertia = T(1.8e-4);               ///< J_e [kg·m²]
    T damping = T(1e-4);                 ///< B_m [N·m·s/rad]
    T load_torque_per_pa = T(1.3715e-7);  ///< c_p [N·m/Pa], driving
    T back_drive_torque_per_pa = T(1.0971e-7);  ///< c_b [N·m/Pa], back-driven
    T hydraulic_gain = T(3.3145e5);      ///< K_h [Pa/rad]
    T idle_angle = T(8.796);             ///< θ at the end of the idle stroke [rad]

    Status validate() const {
      EHCTL_RETURN_IF_ERROR(check::positive(inertia, "inertia"));
      EHCTL_RETURN_IF_ERROR(check::non_negative(damping, "damping"));
      EHCTL_RETURN_IF_ERROR(check::non_negative(load_torque_per_pa, "load_torque_per_pa"));
      EHCTL_RETURN_IF_ERROR(check::non_negative(back_drive_torque_per_pa, "back_drive_torque_per_pa"));
      EHCTL_RETURN_IF_ERROR(check::positive(hydraulic_gain, "hydraulic_gain"));
      return check::non_negative(idle_angle, "idle_angle");
    }
  };

  explicit EhbControlModel(const Params& params = Params{})
      : params_(params), status_(params.validate()) {}

  /// The derivation from the full model's parameters.
  static EhbControlModel from_plant(const EhbParams<T>& p) {
    Params m;
    m.inertia = p.inertia;
    m.damping = p.motor_damping;
    m.load_torque_per_pa = p.load_torque(T(1));
    m.back_drive_torque_per_pa = p.stroke_per_rad() * p.piston_area * p.back_drive_efficiency;
    m.hydraulic_gain = p.hydraulic_gain();
    m.idle_angle = p.pressure_onset_stroke() / p.stroke_per_rad();
    return EhbControlModel(m);
  }

  const Params& params() const { return params_; }
  Status status() const { return status_; }
  Vector initial_state() const { return Vector::Zero(); }

  /// dx/dt for motor torque `motor` and friction torque `friction` [N·m].
  Vector derivative(const Vector& x, T motor, T friction) const {
    const Params& p = params_;
    Vector dx;
    dx(0) = x(1);
    const T c = x(1) < T(0) ? p.back_drive_torque_per_pa : p.load_torque_per_pa;
    dx(1) = (motor - friction - c * x(2) - p.damping * x(1)) / p.inertia;
    dx(2) = x(0) >= p.idle_angle ? p.hydraulic_gain * x(1) : T(0);
    return dx;
  }

  /// One RK4 step of `dt` with the torques held.
  void step(Vector& x, T motor, T friction, T dt) const {
    auto f = [&](T, const Vector& y) { return derivative(y, motor, friction); };
    x = rk4_step(f, T(0), x, dt);
    if (x(2) < T(0)) x(2) = T(0);
  }

 private:
  Params params_;
  Status status_;
};

}  // namespace ehctl::plant
