#pragma once
/// @file
/// Full electro-hydraulic brake model (paper A §3.1), the plant the controllers are
/// judged on.
///
/// Actuator (piston inertia folded into J_e, friction as a torque versus piston speed):
///   `J_e·dω/dt = T_m − T_f(v) − T_p − B_m·ω`,  `dθ/dt = ω`,  `v = x_m' = ω·P_h/2π`,
///   `T_p = P_h·(p_m·A_m − F_driver)/(2π·η_h)`.
/// Master cylinder, sealed once the piston is past the idle stroke (dead zone):
///   `dp_m/dt = β/V_m·(A_m·dx_m/dt − Σq_i)`,  `V_m = (L_m − x_m)·A_m + V_dead`.
/// Laminar pipelines and pad/caliper stiffness (wheel inertia neglected, V_w/β ≪ A_w²/k_w):
///   `q_i = K_mw,i·(p_m − p_w,i)`,  `dp_w,i/dt = k_w,i/A_w,i²·q_i`.
/// Units SI: rad, rad/s, m, Pa, N·m.
///
/// Stiction: with a static friction model (Tustin, four-line, ...) the rotor sticks
/// while |drive torque| stays below `breakaway_force()` (Karnopp); a model with a
/// state (LuGre) handles pre-sliding itself. Hard stops at θ = 0 and at L_m.
///
/// Modes (valve states, paper A §2): active and brake-by-wire (normally-open valve
/// closed: the motor alone drives the piston; in brake-by-wire the pedal simulator
/// takes the driver's fluid), boost (normally-open valve open: the driver's pedal
/// cylinder pushes the piston with `driver_force` beside the motor) and backup (the
/// fail-safe: the nut is decoupled and the driver moves the piston through the
/// pedal cylinder, x_m = max(nut, backup_ratio·push_rod)).
///
/// @code
///   ehctl::plant::EhbPlant<double> plant;             // defaults of EhbParams, Tustin friction
///   auto state = plant.initial_state();
///   ehctl::plant::EhbInput<double> in{/*motor_torque=*/1.0};
///   plant.step(state, in, 1e-3);                        // one 1 ms tick
/// @endcode

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "ehctl/core/integrators.hpp"
#include "ehctl/core/math.hpp"
#include "ehctl/core/status.hpp"
#include "ehctl/friction/friction_model.hpp"
#include "ehctl/friction/four_line.hpp"
#include "ehctl/friction/tustin.hpp"
#include "ehctl/plant/ehb_params.hpp"

namespace ehctl::plant {

enum class EhbMode : int { kActive = 0, kBrakeByWire = 1, kBoost = 2, kBackup = 3 };

constexpr const char* to_string(EhbMode mode) {
  switch (mode) {
    case EhbMode::kActive: return "active";
    case EhbMode::kBrakeByWire: return "brake_by_wire";
    case EhbMode::kBoost: return "boost";
    case EhbMode::kBackup: return "backup";
  }
  return "unknown";
}

/// Inputs held over one tick.
template <typename T>
struct EhbInput {
  T motor_torque = T(0);     ///< commanded motor torque [N·m] (saturated by the plant)
  T push_rod_stroke = T(0);  ///< driver's push-rod stroke at the end of the tick [m]
  T driver_force = T(0);     ///< driver's force on the piston in boost mode [N]
};

/// Default "true" friction of the EHB actuator, a torque [N·m] versus piston speed
/// [m/s]: ball-screw preload torque (≈0.05–0.1 N·m, catalogue) plus master-cylinder
/// cup seals (≈100 N at the piston = 0.035 N·m through the 2 mm lead), with a Stribeck
/// drop from f_s = 0.20 to f_c = 0.12 N·m by v_s = 10 mm/s and 0.5 N·m·s/m viscous
/// (0.05 N·m at 100 mm/s) — about 15 % of the 10 MPa load torque, the size at which
/// paper A's uncompensated loop lost 0.86 MPa RMS.
template <typename T>
typename friction::Tustin<T>::Params default_ehb_friction() {
  typename friction::Tustin<T>::Params p;
  p.shape = friction::StribeckShape::kExponential;
  p.positive = {T(0.12), T(0.20), T(0.01), T(0.5)};
  p.negative = {T(0.11), T(0.18), T(0.01), T(0.5)};  // retraction: seals unloaded slightly
  return p;
}

/// Paper A's compensator for that friction: its four-line linearisation over the
/// identification range ±100 mm/s (paper A §5.2).
template <typename T>
typename friction::FourLine<T>::Params default_ehb_compensator() {
  return friction::FourLine<T>::from_tustin(default_ehb_friction<T>(), T(0.1), T(0.1));
}

template <typename T, typename Friction = friction::Tustin<T>>
class EhbPlant {
  static_assert(friction::is_friction_model_v<Friction>, "Friction must be a friction model");
  static constexpr bool kStaticFriction =
      std::is_same<typename Friction::State, friction::NoState>::value;

 public:
  using Scalar = T;
  using Params = EhbParams<T>;
  static constexpr int kMaxCircuits = Params::kMaxCircuits;
  /// [θ, ω, p_m, p_w,0..3]
  using Vector = Eigen::Matrix<T, 3 + kMaxCircuits, 1>;

  struct State {
    T theta = T(0);                ///< motor angle θ [rad], 0 = piston home
    T omega = T(0);                ///< motor speed ω [rad/s]
    T master_pressure = T(0);      ///< p_m [Pa]
    T wheel_pressure[kMaxCircuits] = {};  ///< p_w,i [Pa]
    T push_rod_stroke = T(0);      ///< driver's push-rod stroke [m] (last input)
    T piston_stroke = T(0);        ///< x_m [m]
    T friction_torque = T(0);      ///< T_f applied over the last sub-step [N·m]
    T motor_torque = T(0);         ///< saturated motor torque applied [N·m]
    T time = T(0);                 ///< [s]
    bool stuck = true;             ///< rotor held by static friction
    EhbMode mode = EhbMode::kActive;
    typename Friction::State friction{};
  };

  explicit EhbPlant(const Params& params = Params{},
                    const Friction& friction = Friction(default_ehb_friction<T>()))
      : params_(params), friction_(friction) {
    status_ = params_.validate();
    if (status_) status_ = friction_.status();
    k_ = params_.stroke_per_rad();
    for (int i = 0; i < params_.circuit_count; ++i) {
      laminar_[i] = params_.laminar_coefficient(i);
      wheel_gain_[i] = params_.circuits[static_cast<std::size_t>(i)].wheel_stiffness /
                       (params_.circuits[static_cast<std::size_t>(i)].wheel_area *
                        params_.circuits[static_cast<std::size_t>(i)].wheel_area);
    }
  }

  const Params& params() const { return params_; }
  const Friction& friction() const { return friction_; }
  Status status() const { return status_; }

  State initial_state() const {
    State s;
    s.friction = friction_.initial_state();
    return s;
  }

  /// Saturated motor torque for a command at speed ω: |T| <= T_max, and in the
  /// direction of motion at most T_max·(1 − |ω|/ω_0). NaN commands give 0.
  T saturate_torque(T command, T omega) const {
    if (!std::isfinite(command)) return T(0);
    T limit = params_.torque_limit;
    if (command * omega > T(0))
      limit *= clamp(T(1) - std::abs(omega) / params_.no_load_speed, T(0), T(1));
    return saturate(command, limit);
  }

  /// Advance one tick of length `dt` [s] with inputs held (push-rod stroke ramps
  /// linearly from the previous tick's value to `input.push_rod_stroke`).
  void step(State& s, const EhbInput<T>& input, T dt) const {
    const int n = params_.integration.substeps(params_.substeps);
    const T h = dt / T(n);
    const T rod_start = s.push_rod_stroke;
    const T rod_rate = (input.push_rod_stroke - rod_start) / dt;
    for (int i = 0; i < n; ++i) {
      const T rod = rod_start + rod_rate * (T(i) * h);
      substep(s, input, rod, rod_rate, h);
    }
    s.push_rod_stroke = input.push_rod_stroke;
    s.time += dt;
  }

  /// Set the valve mode. Entering backup releases the nut from the piston.
  void set_mode(State& s, EhbMode mode) const { s.mode = mode; }

  T piston_speed(const State& s) const { return s.omega * k_; }

 private:
  struct Kinematics {
    T stroke;  // x_m [m]
    T speed;   // dx_m/dt [m/s]
  };

  Kinematics piston(const State& s, T theta, T omega, T rod, T rod_rate) const {
    const T nut = theta * k_;
    if (s.mode == EhbMode::kBackup) {
      const T driven = params_.backup_ratio * rod;
      if (driven > nut) return {driven, params_.backup_ratio * rod_rate};
    }
    return {nut, omega * k_};
  }

  /// Hydraulic derivatives for a given piston motion; p = [p_m, p_w...] in x(2..).
  void hydraulics(const Kinematics& km, const Vector& x, Vector& dx) const {
    const T p_m = km.stroke < params_.idle_stroke ? T(0) : x(2);
    T outflow = T(0);
    for (int i = 0; i < params_.circuit_count; ++i) {
      const T q = laminar_[i] * (p_m - x(3 + i));
      outflow += q;
      dx(3 + i) = wheel_gain_[i] * q;
    }
    if (km.stroke < params_.idle_stroke) {
      dx(2) = T(0);  // compensation port open: the chamber vents to the reservoir
      return;
    }
    const T volume = std::max(params_.max_stroke - km.stroke, T(0)) * params_.piston_area +
                     params_.dead_volume;
    dx(2) = params_.bulk_modulus / volume * (params_.piston_area * km.speed - outflow);
    if (x(2) <= T(0) && dx(2) < T(0)) dx(2) = T(0);  // no tension: fluid cavitates at 0
  }

  /// Torque driving the rotor except friction [N·m].
  T drive_torque(const State& s, T motor, T omega, T p_m, T driver_force) const {
    T piston_force = p_m * params_.piston_area;
    if (s.mode == EhbMode::kBoost) piston_force -= driver_force;
    T load = k_ * piston_force / params_.screw_efficiency;
    if (s.mode == EhbMode::kBackup) load = T(0);  // nut decoupled from the piston
    return motor - load - params_.motor_damping * omega;
  }

  void substep(State& s, const EhbInput<T>& input, T rod, T rod_rate, T h) const {
    const T driver = input.driver_force;
    const T motor = saturate_torque(input.motor_torque, s.omega);
    s.motor_torque = motor;

    Vector x = Vector::Zero();
    x(0) = s.theta;
    x(1) = s.omega;
    x(2) = s.master_pressure;
    for (int i = 0; i < params_.circuit_count; ++i) x(3 + i) = s.wheel_pressure[i];

    // Karnopp stick test for static friction models: at rest the rotor stays put
    // while the drive torque is below the breakaway level in its direction.
    bool stuck = false;
    if (kStaticFriction && s.omega == T(0)) {
      const T drive = drive_torque(s, motor, T(0), s.master_pressure, driver);
      const T breakaway = friction_.breakaway_force(drive);
      stuck = std::abs(drive) <= breakaway;
      s.friction_torque = stuck ? drive : sgn(drive) * breakaway;
    }
    // Static model at the breakaway instant: friction takes its 0+ value in the
    // direction the drive torque pushes.
    const T breakaway_direction = kStaticFriction && s.omega == T(0) && !stuck
                                      ? sgn(drive_torque(s, motor, T(0), s.master_pressure, driver))
                                      : T(0);

    auto derivative = [&](T /*t*/, const Vector& y) {
      Vector dy = Vector::Zero();
      const T omega = stuck ? T(0) : y(1);
      const Kinematics km = piston(s, y(0), omega, rod, rod_rate);
      hydraulics(km, y, dy);
      if (!stuck) {
        const T v = omega * k_;
        T f;
        if (kStaticFriction && omega == T(0))
          f = breakaway_direction * friction_.breakaway_force(breakaway_direction);
        else
          f = friction_.force(s.friction, v);
        const T p_m = km.stroke < params_.idle_stroke ? T(0) : y(2);
        dy(0) = omega;
        dy(1) = (drive_torque(s, motor, omega, p_m, driver) - f) / params_.inertia;
      }
      return dy;
    };

    const T omega_before = s.omega;
    Vector next = integration_step(params_.integration, derivative, s.time, x, h,
                                   StiffBlock{2, 1 + params_.circuit_count});  // p_m, p_w

    if (!stuck) {
      s.friction_torque = friction_.force(s.friction, omega_before * k_);
      if (!kStaticFriction) friction_.step(s.friction, omega_before * k_, h);
    }
    // A static model cannot reverse the rotor by itself: a sign change of ω within
    // the sub-step is a stop, and the next sub-step runs the stick test.
    if (kStaticFriction && !stuck && omega_before != T(0) && next(1) * omega_before <= T(0))
      next(1) = T(0);
    if (kStaticFriction && omega_before == T(0) && !stuck && next(1) * breakaway_direction < T(0))
      next(1) = T(0);

    // Hard stops: piston home (θ = 0) and the end of the bore.
    const T theta_max = params_.max_stroke / k_;
    if (next(0) < T(0)) {
      next(0) = T(0);
      if (next(1) < T(0)) next(1) = T(0);
    } else if (next(0) > theta_max) {
      next(0) = theta_max;
      if (next(1) > T(0)) next(1) = T(0);
    }

    s.theta = next(0);
    s.omega = stuck ? T(0) : next(1);
    s.stuck = stuck;
    const Kinematics km = piston(s, s.theta, s.omega, rod + rod_rate * h, rod_rate);
    s.piston_stroke = km.stroke;
    s.master_pressure = km.stroke < params_.idle_stroke ? T(0) : std::max(next(2), T(0));
    for (int i = 0; i < params_.circuit_count; ++i)
      s.wheel_pressure[i] = std::max(next(3 + i), T(0));
  }

  Params params_;
  Friction friction_;
  Status status_;
  T k_ = T(0);
  T laminar_[kMaxCircuits] = {};
  T wheel_gain_[kMaxCircuits] = {};
};

using EhbPlantd = EhbPlant<double>;
using EhbPlantf = EhbPlant<float>;

}  // namespace ehctl::plant
