#pragma once
/// @file
/// What a real cylinder's seal friction does that the LuGre model of paper B
/// (eqs. 1–4) does not: the EHS plant's "true" friction family.
///
/// `lugre`: the plant carries paper B's model unchanged (the ablation in which the
/// compensator's model family equals the truth).
/// `seal` (default): LuGre with three changes, each a documented property of
/// elastomer/PTFE cylinder seals:
/// - Pressure-energised contact: a lip or PTFE piston seal is pressed on the bore by
///   the pressure difference across it, so its friction grows with |p1 − p2|. Contact
///   force ≈ Δp × seal contact band (π·D·b), friction ≈ μ × that (Müller & Nau, "Fluid
///   Sealing Technology", 1998, ch. on reciprocating seals). With μ = 0.05 (PTFE on
///   honed steel, lubricated), D = 0.04 m, b = 1 mm: 6.3 N per MPa, 3.5 % per MPa of
///   the ≈ 180 N Coulomb level. Every force term is scaled by
///   `s = 1 + pressure_coefficient·|p1 − p2|`, so the bristle state is unchanged.
/// - Position ripple: bore honing and rod straightness tolerances make the friction
///   vary along the stroke; `s` gets `+ ripple_amplitude·sin(2π·y/ripple_wavelength)`
///   (2 % over 25 mm, chosen: the order of the stroke-position scatter in measured
///   cylinder friction maps, e.g. Tran, Hafizah & Yanada, Mechatronics 22 (2012)).
/// - Velocity-dependent micro-damping: the bristle damping σ1 fades with sliding
///   speed, `σ1(v) = σ1·exp(−(v/v_d)²)`, v_d = damping_velocity_ratio·v_s (Canudas de
///   Wit, Olsson, Åström, Lischinsky, IEEE TAC 40 (1995) §II, who take v_d of the order
///   of the Stribeck velocity; Olsson et al., Eur. J. Control 4 (1998)):
///   pre-sliding keeps its damping, while a constant σ1 multiplies the Stribeck
///   curve's falling slope during sliding and makes the friction an energy source at
///   the hydraulic mode (docs/models.md, "EHS ring").
/// Units SI; `scale()` and `micro_damping()` allocate nothing.

#include <cmath>

#include "ehctl/core/fields.hpp"
#include "ehctl/core/status.hpp"

namespace ehctl::plant {

enum class EhsFrictionModel : int { kLugre = 0, kSeal = 1 };
inline constexpr const char* kEhsFrictionModelNames[] = {"lugre", "seal"};
constexpr EnumNames enum_names(EhsFrictionModel) { return {kEhsFrictionModelNames, 2}; }

template <typename T>
struct EhsSealFrictionParams {
  static constexpr T kPi = T(3.14159265358979323846);

  EhsFrictionModel model = EhsFrictionModel::kSeal;
  /// Friction rise per Pa of |p1 − p2| [1/Pa]: μ·π·D·b / F_c ≈ 0.05·π·0.04·0.001/180.
  T pressure_coefficient = T(3.5e-8);
  /// Relative friction ripple along the stroke [-].
  T ripple_amplitude = T(0.02);
  /// Its wavelength [m].
  T ripple_wavelength = T(0.025);
  /// v_d / v_s [-]: σ1 has fallen to 1/e at the branch's Stribeck velocity.
  T damping_velocity_ratio = T(1);

  bool is_seal() const { return model == EhsFrictionModel::kSeal; }

  /// Factor on every friction force term at chamber pressures p1, p2 [Pa] and
  /// piston position y [m]; 1 for the plain LuGre family.
  T scale(T p1, T p2, T y) const {
    if (!is_seal()) return T(1);
    return T(1) + pressure_coefficient * std::abs(p1 - p2) +
           ripple_amplitude * std::sin(T(2) * kPi * y / ripple_wavelength);
  }
  /// σ1(v)/σ1 [-] for a branch of Stribeck velocity v_s [m/s]; 1 for plain LuGre.
  T micro_damping(T v, T v_s) const {
    if (!is_seal()) return T(1);
    const T r = v / (damping_velocity_ratio * v_s);
    return std::exp(-r * r);
  }

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    EHCTL_FIELD(v, self, model, "true friction family: seal (LuGre + seal effects) | lugre", "-",
                "ehs_seal_friction.hpp");
    EHCTL_FIELD(v, self, pressure_coefficient, "friction rise per Pa across the piston seal",
                "1/Pa", "mu*pi*D*b/F_c, Mueller & Nau (ehs_seal_friction.hpp)");
    EHCTL_FIELD(v, self, ripple_amplitude, "relative friction ripple along the stroke", "-",
                "chosen (ehs_seal_friction.hpp)");
    EHCTL_FIELD(v, self, ripple_wavelength, "wavelength of the stroke ripple", "m",
                "chosen (ehs_seal_friction.hpp)");
    EHCTL_FIELD(v, self, damping_velocity_ratio,
                "speed at which sigma1 has fallen to 1/e, over the Stribeck velocity", "-",
                "Canudas de Wit et al. 1995 (ehs_seal_friction.hpp)");
  }

  Status validate() const {
    EHCTL_RETURN_IF_ERROR(check::non_negative(pressure_coefficient, "pressure_coefficient"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(ripple_amplitude, "ripple_amplitude"));
    if (!(ripple_amplitude < T(0.5)))
      return Status::error(StatusCode::kOutOfRange, "ripple_amplitude", "must be < 0.5");
    EHCTL_RETURN_IF_ERROR(check::positive(ripple_wavelength, "ripple_wavelength"));
    return check::positive(damping_velocity_ratio, "damping_velocity_ratio");
  }
};

}  // namespace ehctl::plant
