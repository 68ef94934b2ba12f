#pragma once
/// @file
/// Default true friction of the EHB actuator with structure (friction/loaded_lugre.hpp):
/// a torque [N·m] against piston speed [m/s], piston stroke [m] and master pressure
/// [Pa], referred to the motor shaft through the 2 mm lead (k = P_h/2π = 3.183e-4 m/rad)
/// and η_h = 0.9 (plant/ehb_params.hpp). Each term is sized from catalogue-style figures
/// for a passenger-car unit, independently of any closed-loop result:
///
/// - Ball-screw preload drag: THK's estimate T_d = 0.05·tan(β)^−0.5·F_a0·P_h/2π for a
///   12×2 mm screw (tan β = 0.053), preload F_a0 = 5 % of C_a ≈ 3 kN = 150 N:
///   0.010 N·m.
/// - Motor bearings and shaft seal of a 400 W BLDC: datasheet friction torque ≈ 0.010 N·m.
/// - Master-cylinder cups at zero pressure, tandem Ø22.2 mm: ≈ 30 N sliding resistance
///   at the piston (catalogue release force figures 20–40 N) = 0.0106 N·m.
///   Sum f_c = 0.031 N·m forward; on the return stroke the primary cups' lips trail:
///   0.028 N·m. Stiction ≈ 1.4 × sliding (elastomer seals 1.3–1.5): f_s 0.043 / 0.039.
///   Stribeck speed 5 mm/s (elastomer seals on lubricated bores: 1–10 mm/s). Viscous
///   σ2 = 0.02 N·m·s/m (lip-seal hydrodynamic drag ≈ 50 N·s/m at the piston).
/// - Pre-sliding: the level f_c is reached after ≈ 10 µm of piston travel (rubber
///   seals tens of µm, a preloaded ball nut a few µm): σ0 = 0.031/1e-5 ≈ 3000 N·m/m;
///   σ1 = 80 N·m·s/m, critical damping 2·sqrt(σ0·J_e/k) of the 1.8e-4 kg·m² rotor on
///   that stiffness (Canudas de Wit et al. 1995's choice of σ1).
/// - Seal friction growing with pressure: the Parker O-ring Handbook's F_h = f_h·A_p,
///   f_h ≈ 2.5 % of the pressure, projected lip area A_p = π·22.2 mm·1.5 mm =
///   1.05e-4 m², two pressurised primary cups: 5.2e-6 N/Pa at the piston = 1.84e-9 N·m/Pa
///   (0.018 N·m at 10 MPa), both directions.
/// - The back-driven ball screw's lower efficiency (η_b) is not friction here: the
///   plant charges the screw load with η_f forward and η_b back-driven itself
///   (plant/ehb_params.hpp), so the load term is the seals' only, in both directions.
/// - Preload-torque variation along the screw: JIS B 1192 / catalogue tolerance ±40 %
///   of a 0.01–0.04 N·m preload torque, taken once per screw revolution (2 mm of piston
///   travel): amplitude 0.004 N·m.

#include "ehctl/friction/either_friction.hpp"
#include "ehctl/friction/loaded_lugre.hpp"
#include "ehctl/friction/tustin.hpp"

namespace ehctl::plant {

template <typename T>
friction::LoadedLugreParams<T> default_ehb_actuator_friction() {
  friction::LoadedLugreParams<T> p;
  p.lugre.positive = {T(0.031), T(0.043), T(0.005), T(3000), T(80), T(0.02)};
  p.lugre.negative = {T(0.028), T(0.039), T(0.005), T(3000), T(80), T(0.02)};
  p.load_coefficient_positive = T(1.84e-9);
  p.load_coefficient_negative = T(1.84e-9);
  p.ripple_amplitude = T(0.004);
  p.ripple_period = T(2e-3);
  p.ripple_phase = T(0);
  return p;
}

/// The plant's true friction as `ehctl sim` builds it: the structured model above
/// (`plant.friction.model = lugre-load-ripple`, default) or paper A's Tustin curve
/// (`tustin`, the ablation in which a four-line fit can match the truth).
template <typename T>
using EhbTrueFriction = friction::EitherFriction<friction::LoadedLugre<T>, friction::Tustin<T>>;

}  // namespace ehctl::plant
