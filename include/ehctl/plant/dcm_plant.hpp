#pragma once
/// @file
/// DC-motor position servo ("dcm"): a brushed permanent-magnet motor with its load
/// inertia on the shaft, driven by an average bridge voltage u. Units SI: rad, rad/s,
/// A, V, N·m.
///
///   `L·di/dt = u − R·i − k·ω`,   `J·dω/dt = k·i − T_f(ω)`,   `dθ/dt = ω`,
///
/// with J = J_r + J_l and T_f the template's friction model in shaft coordinates
/// (torque [N·m] against speed [rad/s]; Tustin with `default_dcm_friction()` by
/// default). u is saturated to ±U_max; a non-finite command gives 0 V.
///
/// Integration: [θ, ω, i] by RK4 with h = dt/substeps. The fastest mode is the
/// armature's −R/L ≈ −9.6e3 1/s (the mechanical one −1/τ_m ≈ −53 1/s); the default
/// h = 100 µs keeps h·|λ| ≈ 0.96, inside RK4's real-axis bound 2.78.
/// Stiction: with a static friction model the shaft sticks while the motor torque
/// k·i stays within `breakaway_force()` in its direction (Karnopp, as the EHB plant
/// does); a speed that would change sign within a sub-step stops at 0 and the next
/// sub-step runs the stick test again. A model with a state (LuGre) is stepped with
/// the speed held over each sub-step and handles pre-sliding itself.
///
/// @code
///   ehctl::plant::DcmPlant<double> plant;   // DcmParams defaults, Tustin friction
///   auto state = plant.initial_state();
///   plant.step(state, 6.0, 1e-3);          // 6 V over one 1 ms tick
///   const double angle = state.position;   // [rad]
/// @endcode

#include <Eigen/Core>
#include <cmath>

#include "ehctl/core/integrators.hpp"
#include "ehctl/core/math.hpp"
#include "ehctl/core/status.hpp"
#include "ehctl/friction/friction_context.hpp"
#include "ehctl/friction/friction_model.hpp"
#include "ehctl/friction/tustin.hpp"
#include "ehctl/plant/dcm_params.hpp"

namespace ehctl::plant {

/// Default true friction of the servo's shaft, a torque [N·m] against speed [rad/s]:
/// the motor's own losses (a no-load current of ≈ 20 mA × k ≈ 0.5 mN·m in this
/// catalogue class) plus the load shaft's bearings and lip seal, chosen so that the
/// Coulomb level is ≈ 15 % of the motor's continuous torque (≈ 28 mN·m): 4 mN·m
/// sliding, 6 mN·m breakaway (a usual static/Coulomb ratio of 1.5), Stribeck speed
/// 2 rad/s, viscous 2e-6 N·m·s/rad (0.2 mN·m at 100 rad/s). Symmetric: a motor has
/// no preferred direction.
template <typename T>
typename friction::Tustin<T>::Params default_dcm_friction() {
  typename friction::Tustin<T>::Params p;
  p.shape = friction::StribeckShape::kExponential;
  p.positive = {T(4e-3), T(6e-3), T(2.0), T(2e-6)};
  p.negative = p.positive;
  return p;
}

template <typename T, typename Friction = friction::Tustin<T>>
class DcmPlant {
  static_assert(friction::is_friction_model_v<Friction>, "Friction must be a friction model");

 public:
  using Scalar = T;
  using Params = DcmParams<T>;
  /// [θ, ω, i]
  using Vector = Eigen::Matrix<T, 3, 1>;

  struct State {
    T position = T(0);         ///< θ [rad]
    T velocity = T(0);         ///< ω [rad/s]
    T current = T(0);          ///< armature current i [A]
    T voltage = T(0);          ///< u applied over the last tick (after saturation) [V]
    T friction_torque = T(0);  ///< T_f at the start of the last sub-step [N·m]
    bool stuck = false;        ///< the last sub-step was stuck (static friction models)
    T time = T(0);             ///< [s]
    typename Friction::State friction{};
  };

  explicit DcmPlant(const Params& params = Params{},
                    const Friction& friction = Friction(default_dcm_friction<T>()))
      : params_(params), friction_(friction) {
    status_ = params_.validate();
    if (status_) status_ = friction_.status();
    inertia_ = params_.inertia();
  }

  const Params& params() const { return params_; }
  const Friction& friction() const { return friction_; }
  Status status() const { return status_; }

  /// At rest at angle `position` [rad], no current.
  State initial_state(T position = T(0)) const {
    State s;
    s.position = position;
    s.friction = friction_.initial_state();
    return s;
  }

  /// Advance one tick of `dt` [s] with the bridge voltage `voltage` [V] held.
  void step(State& s, T voltage, T dt) const {
    const T u = std::isfinite(voltage)
                    ? clamp(voltage, -params_.supply_voltage, params_.supply_voltage)
                    : T(0);
    s.voltage = u;
    const int n = params_.substeps;
    const T h = dt / T(n);
    for (int i = 0; i < n; ++i) substep(s, u, h);
    s.time += dt;
  }

 private:
  // The friction torque at speed v; at rest after a breakaway (`direction` ±1) the
  // static model's breakaway level, since its force at exactly 0 is 0.
  T friction_torque(const typename Friction::State& fs, T v, T direction) const {
    if (static_friction_ && v == T(0) && direction != T(0))
      return direction * friction_.breakaway_force(direction);
    return friction_.force(fs, v);
  }

  Vector derivative(const State& s, T u, const Vector& x, bool stuck, T direction) const {
    const Params& p = params_;
    Vector dx;
    dx(0) = stuck ? T(0) : x(1);
    dx(1) = stuck ? T(0)
                  : (p.torque_constant * x(2) - friction_torque(s.friction, x(1), direction)) /
                        inertia_;
    dx(2) = (u - p.resistance * x(2) - p.torque_constant * x(1)) / p.inductance;
    return dx;
  }

  void substep(State& s, T u, T h) const {
    const T drive = params_.torque_constant * s.current;
    T direction = T(0);
    bool stuck = false;
    if (static_friction_ && s.velocity == T(0)) {
      const T up = friction_.breakaway_force(T(1)), down = friction_.breakaway_force(T(-1));
      if (drive > up)
        direction = T(1);
      else if (drive < -down)
        direction = T(-1);
      else
        stuck = up > T(0) || down > T(0);  // without any static level nothing holds it
    }
    Vector x;
    x << s.position, s.velocity, s.current;
    const T v_before = s.velocity;
    auto f = [&](T /*t*/, const Vector& y) { return derivative(s, u, y, stuck, direction); };
    Vector next = rk4_step(f, s.time, x, h);
    s.friction_torque = stuck ? drive : friction_torque(s.friction, v_before, direction);
    if (!static_friction_) friction_.step(s.friction, v_before, h);
    if (static_friction_) {
      // A static model cannot reverse the shaft by itself: a sign change is a stop.
      if (stuck || (v_before != T(0) && next(1) * v_before <= T(0)) ||
          (v_before == T(0) && next(1) * direction < T(0)))
        next(1) = T(0);
    }
    s.stuck = stuck;
    s.position = next(0);
    s.velocity = next(1);
    s.current = next(2);
  }

  Params params_;
  Friction friction_;
  Status status_;
  T inertia_ = T(1);
  /// No friction state: the plant decides sticking itself (Karnopp).
  bool static_friction_ = friction::memoryless(friction_);
};

using DcmPlantd = DcmPlant<double>;
using DcmPlantf = DcmPlant<float>;

}  // namespace ehctl::plant
