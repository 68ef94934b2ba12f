#pragma once
/// @file
/// Paper B's two-module fuzzy controller (§4.2) moved onto paper A's EHB: master-cylinder
/// pressure error → motor torque, with the friction estimate of the four-line
/// compensator entering module 1. Neither paper has this; it is a cross-comparison of
/// the two papers' controllers. The EHB chain (ehb_pressure_controller.hpp) adds the load torque
/// at the measured pressure, c_p·p, and clamps to the motor's torque limit:
/// `T_m = sat(c_p·p + T_fz, ±T_max)`.
///
///   module 1 (friction):  (e/E, T̂_f/E_f)      → m      modified error
///   module 2 (PD):        (m, ė/E_d)           → u_n    normalised torque
///   fuzzy torque          T_fz = U · u_n  [N·m]
///
/// with e = p_des − p [Pa] (> 0: more pressure wanted, positive torque), ė its rate
/// [Pa/s] and T̂_f the signed compensator torque [N·m] (positive while the piston
/// advances). The rule tables, terms and inference are paper B's controller's exactly
/// (kFuzzyFrictionRules, kFuzzyPdRules, FuzzyFrictionController::module_params: seven
/// triangles NB…PB per variable, a partition of unity on [−1, 1], inputs clamped, output
/// universes [−4/3, 4/3], min–max inference, exact centroid):
///
///   module 1, m(e, T̂_f)            module 2, u_n(m, ė)
///         T̂_f: NB NM NS ZE PS PM PB      ė: NB NM NS ZE PS PM PB
///   e = NB      NB NB NB NB NM NS ZE  m = NB  NB NB NB NB NM NS ZE
///       NM      NB NB NB NM NS ZE PS      NM  NB NB NB NM NS ZE PS
///       NS      NB NB NB NS ZE PS PM      NS  NB NB NM NS ZE PS PM
///       ZE      NB NM NS ZE PS PM PB      ZE  NB NM NS ZE PS PM PB
///       PS      NM NS ZE PS PB PB PB      PS  NM NS ZE PS PM PB PB
///       PM      NS ZE PS PM PB PB PB      PM  NS ZE PS PM PB PB PB
///       PB      ZE PS PM PB PB PB PB      PB  ZE PS PM PB PB PB PB
///
/// Module 1 is the saturated index sum e ⊕ T̂_f, one step more where both are small and
/// of the same sign (breakaway: the error asks for motion the friction resists); module 2
/// is the diagonal PD table u_n ≈ m + ė/E_d. What changes on the EHB is the scales,
/// and one signal:
///
///  - U = the motor's torque limit (3 N·m): the fuzzy part can use the whole motor.
///  - E_f = U: in the linear region T_fz ≈ U·(e/E + T̂_f/E_f + ė/E_d), so E_f = U adds the
///    compensator's torque 1:1, as the SMC and PID paths do.
///  - E = 0.5 MPa: a slope U/E = 6e-6 N·m/Pa, near the SMC's at rest,
///    (J/K_h)·η·λ + K·λ/Φ = 5.2e-6 N·m/Pa. With J/K_h = 5.4e-10 N·m·s²/Pa the loop's
///    natural frequency is √(U/E·K_h/J) ≈ 100 rad/s, a decade below the 1 kHz tick.
///  - E_d = 4e7 Pa/s: the diagonal table switches on e + ė·E/E_d = 0, a first-order
///    error decay with E/E_d = 12.5 ms (the SMC's 1/λ on requests: 12.5 ms), and a
///    damping ratio ≈ ½·(U/E_d)·(K_h/J)/ω_n ≈ 0.7 in the linear region.
///  - Large requests: while e ≥ E (PB) the PB row gives u_n ≈ 1 + ė/E_d, zero at
///    ė = −E_d, so the table holds the approach rate near E_d (with the load torque fed
///    forward at the measured pressure the rotor coasts at u_n = 0). E_d is therefore
///    also the pressure slew rate of large steps: 10 MPa takes ≈ 0.25 s + settling
///    (ehb-rect: 0.335 s to the 2 % band against the SMC's 0.134 s). A
///    faster E_d (6e7, 8e7, 1.2e8) overshoots 0.15, 0.34, 0.89 MPa on the 10 MPa request:
///    the braking distance E_d²/(2·(K_h/J)·T_max) outgrows E, where braking starts.
///    Chosen: no overshoot rather than fast large steps (grid E ∈ {0.5, 0.75, 1} MPa ×
///    E_d ∈ {4, 6, 8, 12}·1e7 Pa/s on ehb-rect/step/pedal, README "EHB").
///  - ė is not a difference of the measured pressure (12-bit ADC, 10 kPa noise: 1e7 Pa/s
///    at 1 ms) but, as in the SMC, the model's ė = ṗ_des − K_h·ω from the encoder speed.
///
/// evaluate() is const, allocates nothing, throws nothing. A non-finite input gives
/// `ok == false` (the chain then holds its last command and raises its fault flag).
///
/// @code
///   const ehctl::control::EhbFuzzyPressuref fuzzy({});       // check fuzzy.status()
///   const auto out = fuzzy.evaluate(p_des - p, p_des_rate - k_h * omega, friction);
///   if (out.ok) torque = load_feedforward + out.torque;
/// @endcode

#include "ehctl/control/fuzzy_friction_controller.hpp"
#include "ehctl/core/fields.hpp"
#include "ehctl/core/status.hpp"

namespace ehctl::control {

template <typename T>
class EhbFuzzyPressure {
 public:
  using Scalar = T;
  using Engine = typename FuzzyFrictionController<T>::Engine;

  struct Params {
    T error_scale = T(5e5);       ///< E [Pa]: pressure error at the edge of its universe
    T error_rate_scale = T(4e7);  ///< E_d [Pa/s]: error rate at the edge; E/E_d = 12.5 ms
    T friction_scale = T(3);      ///< E_f [N·m]: = U, the estimate passes 1:1
    T output_scale = T(3);        ///< U [N·m]: the motor torque limit
    fuzzy::TNorm conjunction = fuzzy::TNorm::kMinimum;  ///< AND of both modules

    template <class Self, class Visitor>
    static void visit_fields(Self& self, Visitor& v) {
      EHCTL_FIELD(v, self, error_scale, "E, error universe edge", "Pa",
                  "U/E = 6e-6 N*m/Pa, the active SMC's slope at rest (5.2e-6), grid-checked "
                  "(ehb_fuzzy_pressure.hpp)");
      EHCTL_FIELD(v, self, error_rate_scale, "E_d, error-rate universe edge", "Pa/s",
                  "E/E_d = 12.5 ms decay; also the slew rate of large steps, faster overshoots "
                  "(grid, ehb_fuzzy_pressure.hpp)");
      EHCTL_FIELD(v, self, friction_scale, "E_f", "N*m",
                  "= output_scale, so the compensator's torque passes 1:1");
      EHCTL_FIELD(v, self, output_scale, "U", "N*m",
                  "= plant.torque_limit, the fuzzy part may use the whole motor");
      EHCTL_DERIVED_FIELD(v, self, conjunction, "AND of both modules", "-");
    }

    Status validate() const {
      EHCTL_RETURN_IF_ERROR(check::positive(error_scale, "error_scale"));
      EHCTL_RETURN_IF_ERROR(check::positive(error_rate_scale, "error_rate_scale"));
      EHCTL_RETURN_IF_ERROR(check::positive(friction_scale, "friction_scale"));
      return check::positive(output_scale, "output_scale");
    }
  };

  struct Output {
    T torque = T(0);          ///< T_fz = U·u_n [N·m]
    T modified_error = T(0);  ///< m (normalised)
    bool ok = false;          ///< false: a non-finite input (torque meaningless)
  };

  /// Part of the chain (EhbPressureController's `Fuzzy`; see EhbNoFuzzyPressure).
  static constexpr bool kAvailable = true;

  explicit EhbFuzzyPressure(const Params& params = Params{})
      : params_(params),
        status_(params.validate()),
        friction_module_(
            FuzzyFrictionController<T>::module_params(kFuzzyFrictionRules, params.conjunction)),
        pd_module_(FuzzyFrictionController<T>::module_params(kFuzzyPdRules, params.conjunction)) {
    if (status_) status_ = friction_module_.status();
    if (status_) status_ = pd_module_.status();
  }

  const Params& params() const { return params_; }
  Status status() const { return status_; }

  /// e = p_des − p [Pa], ė [Pa/s], T̂_f [N·m] → the fuzzy torque [N·m].
  Output evaluate(T error, T error_rate, T friction_torque) const {
    Output out;
    if (!status_) return out;
    const auto m = friction_module_.evaluate(
        {error / params_.error_scale, friction_torque / params_.friction_scale});
    const auto u = pd_module_.evaluate({m.outputs[0], error_rate / params_.error_rate_scale});
    out.ok = m.ok() && u.ok();
    out.modified_error = m.outputs[0];
    out.torque = params_.output_scale * u.outputs[0];
    return out;
  }

 private:
  Params params_;
  Status status_;
  Engine friction_module_;
  Engine pd_module_;
};

/// Stands in for EhbFuzzyPressure in a chain built without the fuzzy controller, e.g.
/// an ECU image that runs the SMC only: no engines (≈ 8 KB of RAM) and none of their
/// setup code is linked. The chain refuses `controller = kFuzzy` with it (status).
template <typename T>
class EhbNoFuzzyPressure {
 public:
  using Scalar = T;
  using Params = typename EhbFuzzyPressure<T>::Params;
  using Output = typename EhbFuzzyPressure<T>::Output;
  static constexpr bool kAvailable = false;

  explicit EhbNoFuzzyPressure(const Params& /*params*/ = Params{}) {}
  Status status() const { return Status::ok(); }
  Output evaluate(T /*error*/, T /*error_rate*/, T /*friction_torque*/) const { return {}; }
};

using EhbFuzzyPressured = EhbFuzzyPressure<double>;
using EhbFuzzyPressuref = EhbFuzzyPressure<float>;

}  // namespace ehctl::control
