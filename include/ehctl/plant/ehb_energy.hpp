#pragma once
/// @file
/// Energy bookkeeping of the EHB plant: work integrals [J] since the state was made,
/// accumulated sub-step by sub-step (trapezoid on the powers at both ends), so a
/// test can close the balance over an apply/release cycle:
///
///   motor = friction + damping + screw losses + contact + fluid + stops
///           + ΔE_kin + ΔE_spring.
///
/// The screw's two legs are kept apart: while the motor drives the nut, the rotor
/// gives `screw_forward_in` and the nut passes `screw_forward_out` = η_f of it to the
/// piston; while the thrust back-drives the screw, the nut takes `screw_back_in` from
/// the piston and the rotor receives `screw_back_out` = η_b of it.

namespace ehctl::plant {

template <typename T>
struct EhbEnergy {
  T motor = T(0);              ///< ∫T_m·ω dt, the motor's shaft work
  T friction = T(0);           ///< ∫T_f·ω dt, dissipated by the actuator's friction
  T damping = T(0);            ///< ∫(B_m·ω² + c_p·v_p²) dt, motor and cup-seal drag
  T screw_forward_in = T(0);   ///< rotor → screw while driving [J]
  T screw_forward_out = T(0);  ///< nut → piston contact while driving [J]
  T screw_back_in = T(0);      ///< piston contact → nut while back-driven [J]
  T screw_back_out = T(0);     ///< screw → rotor while back-driven [J]
  T contact = T(0);            ///< ∫F_c·(v_n − v_p) dt, into the nut–piston contact
  T fluid = T(0);              ///< ∫(p_m·A_m − p_l·A_l)·v_p dt, piston work on the fluid
  T driver = T(0);             ///< ∫F_driver·v_r dt, the driver's work on the push rod
  /// Kinetic energy taken by the hard stops (nut, piston, rod hitting home or the end
  /// of their bores) and by a static friction model stopping the rotor [J].
  T stops = T(0);

  /// Work lost in the screw on both legs [J].
  T screw_loss() const {
    return (screw_forward_in - screw_forward_out) + (screw_back_in - screw_back_out);
  }
};

}  // namespace ehctl::plant
