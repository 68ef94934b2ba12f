#pragma once
/// @file
/// Parameters of the DC-motor position servo ("dcm"), the library's third plant: a
/// small brushed permanent-magnet motor driving an inertia disc directly, fed by a
/// PWM H-bridge whose average voltage is the command.
///
/// Motor figures: rounded values of the kind a catalogue lists for a 25 mm, 20 W
/// ironless-rotor motor with graphite brushes and a 24 V winding (the Maxon RE 25
/// class). They are not copied from one data sheet; they are kept consistent with
/// each other (test/plant/dcm_plant_test.cpp): no-load speed U/k ≈ 1020 rad/s
/// (9750 rpm), stall torque k·U/R ≈ 0.245 N·m, mechanical time constant
/// J·R/k² ≈ 19 ms with the load, electrical time constant L/R ≈ 0.1 ms.
/// The load and everything else are chosen here and say why.
///
/// Units SI: V, Ω, H, N·m/A (= V·s/rad), kg·m², rad, rad/s, A.

#include "ehctl/core/fields.hpp"
#include "ehctl/core/status.hpp"

namespace ehctl::plant {

template <typename T>
struct DcmParams {
  /// Supply (bridge) voltage U_max [V]: the winding's nominal voltage; the command is
  /// saturated to ±U_max.
  T supply_voltage = T(24);
  /// Terminal resistance R [Ω]: catalogue class of a 24 V, 20 W winding.
  T resistance = T(2.3);
  /// Terminal inductance L [H]: 0.24 mH, same class.
  T inductance = T(0.24e-3);
  /// Torque constant k [N·m/A], equal to the back-EMF constant in V·s/rad (SI):
  /// 23.5 mN·m/A (speed constant 406 rpm/V).
  T torque_constant = T(0.0235);
  /// Rotor inertia J_r [kg·m²]: 10.8 g·cm², same class.
  T rotor_inertia = T(1.08e-6);
  /// Load inertia J_l [kg·m²]: an aluminium disc Ø40 mm × 5 mm on the shaft
  /// (2700 kg/m³ → 17 g, J = m·r²/2 = 3.4e-6), about three times the rotor's, a usual
  /// inertia ratio for a direct-drive servo.
  T load_inertia = T(3.4e-6);
  /// RK4 sub-steps per tick [-]: the fastest mode is the armature's R/L ≈ 9.6e3 1/s;
  /// h = 1 ms/10 keeps h·|λ| ≈ 0.96, inside RK4's real-axis bound 2.78.
  int substeps = 10;

  /// J = J_r + J_l [kg·m²].
  T inertia() const { return rotor_inertia + load_inertia; }
  /// Mechanical time constant τ_m = J·R/k² [s] (friction neglected).
  T mechanical_time_constant() const {
    return inertia() * resistance / (torque_constant * torque_constant);
  }
  /// Electrical time constant τ_e = L/R [s].
  T electrical_time_constant() const { return inductance / resistance; }
  /// No-load speed U_max/k [rad/s] (friction neglected).
  T no_load_speed() const { return supply_voltage / torque_constant; }
  /// Stall torque k·U_max/R [N·m].
  T stall_torque() const { return torque_constant * supply_voltage / resistance; }

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    EHCTL_FIELD(v, self, supply_voltage, "bridge supply voltage U_max (command limit)", "V",
                "24 V winding, catalogue class (dcm_params.hpp)");
    EHCTL_FIELD(v, self, resistance, "terminal resistance R", "Ohm",
                "25 mm 20 W graphite-brush motor, catalogue class (dcm_params.hpp)");
    EHCTL_FIELD(v, self, inductance, "terminal inductance L", "H", "same catalogue class");
    EHCTL_FIELD(v, self, torque_constant, "torque constant k = back-EMF constant", "N*m/A",
                "same catalogue class (406 rpm/V)");
    EHCTL_FIELD(v, self, rotor_inertia, "rotor inertia J_r", "kg*m^2",
                "same catalogue class (10.8 g*cm^2)");
    EHCTL_FIELD(v, self, load_inertia, "load inertia J_l", "kg*m^2",
                "aluminium disc 40 x 5 mm, chosen (dcm_params.hpp)");
    EHCTL_FIELD(v, self, substeps, "RK4 sub-steps per 1 ms tick", "-",
                "fastest mode R/L = 9.6e3 1/s");
  }

  Status validate() const {
    EHCTL_RETURN_IF_ERROR(check::positive(supply_voltage, "supply_voltage"));
    EHCTL_RETURN_IF_ERROR(check::positive(resistance, "resistance"));
    EHCTL_RETURN_IF_ERROR(check::positive(inductance, "inductance"));
    EHCTL_RETURN_IF_ERROR(check::positive(torque_constant, "torque_constant"));
    EHCTL_RETURN_IF_ERROR(check::positive(rotor_inertia, "rotor_inertia"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(load_inertia, "load_inertia"));
    // The sub-step count decides a step's work: bounded above as well.
    if (substeps < 1 || substeps > 1000)
      return Status::error(StatusCode::kOutOfRange, "substeps", "must be in 1..1000");
    return Status::ok();
  }
};

}  // namespace ehctl::plant
