#pragma once
/// @file
/// Friction compensation for a screw-driven piston that also works at rest.
///
/// Moving (|ω| ≥ `rest_speed`), the compensator is evaluated at the piston speed
/// `v = ω·P_h/2π`. At rest a static friction model says 0 there, so it is evaluated
/// at the speed the loop asks for, `v* = ṗ*/K_h·P_h/2π` (ṗ* the pressure rate the loop
/// wants), and faded in over |v*| < `band`: breakaway is compensated before motion
/// starts, without a ±F(0+) relay at zero error that would make the piston hunt.
/// Used by the sliding-mode controller and by the EHB chain's PID and fuzzy paths.

#include <cmath>

namespace ehctl::control {

template <typename T>
struct RestCompensation {
  T rest_speed;      ///< |ω| below which the rotor counts as at rest [rad/s]
  T hydraulic_gain;  ///< K_h = dp/dθ [Pa/rad]
  T stroke_per_rad;  ///< P_h/2π [m/rad]
  T band;            ///< |v*| over which the at-rest compensation fades in [m/s]; <= 0: none

  /// The piston speed the compensator is evaluated at and the weight it is faded in with.
  struct Motion {
    T speed;   ///< moving: v = ω·P_h/2π; at rest: v* [m/s]
    T weight;  ///< 1 moving; at rest min(1, |v*|/band) (1 without a band)
  };

  /// The motion at motor speed ω [rad/s] and, for the at-rest case, the wanted pressure
  /// rate `rate_at_rest` [Pa/s].
  Motion motion(T motor_speed, T rate_at_rest) const {
    const bool moving = std::abs(motor_speed) >= rest_speed;
    const T speed =
        moving ? motor_speed * stroke_per_rad : rate_at_rest / hydraulic_gain * stroke_per_rad;
    const T weight = moving || !(band > T(0)) ? T(1) : std::fmin(T(1), std::abs(speed) / band);
    return {speed, weight};
  }

  /// T̂_f [N·m] for `motion`; advances the compensator's state by `dt` [s]. A non-finite
  /// speed (an overflowing request) gives 0 and leaves the state as it was.
  template <class Compensator>
  T torque(const Compensator& compensator, typename Compensator::State& state, const Motion& m,
           T dt) const {
    if (!std::isfinite(m.speed)) return T(0);
    const T force = m.weight * compensator.force(state, m.speed);
    compensator.step(state, m.speed, dt);
    return force;
  }

  /// T̂_f [N·m] at motor speed ω [rad/s] (finite) and, for the at-rest case, the wanted
  /// pressure rate `rate_at_rest` [Pa/s] (torque(…, motion(ω, rate_at_rest), dt)).
  template <class Compensator>
  T torque(const Compensator& compensator, typename Compensator::State& state, T motor_speed,
           T rate_at_rest, T dt) const {
    return torque(compensator, state, motion(motor_speed, rate_at_rest), dt);
  }
};

}  // namespace ehctl::control
