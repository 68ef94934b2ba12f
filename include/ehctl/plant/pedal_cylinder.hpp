#pragma once
/// @file
/// The EHB's pedal cylinder (paper A §2): a single-chamber cylinder whose piston is
/// the driver's push rod, with the pedal linkage folded in (its inertia reflected
/// to the rod, its return spring). Below the port stroke the compensating port is
/// open and the chamber vents to the reservoir; past it
///
///   `dp_c/dt = β/V_c·(A_c·dx_r/dt − q_NO − q_NC)`,  `V_c = V_c0 + (L_c − x_r)·A_c`,
///   `m_r·d²x_r/dt² = F_driver − p_c·A_c − (F_r0 + k_r·x_r)`.
///
/// Units: m, m², m³, kg, N, N/m.

#include "ehctl/core/fields.hpp"
#include "ehctl/core/status.hpp"

namespace ehctl::plant {

template <typename T>
struct PedalCylinderParams {
  /// A_c [m²]: 7/8" bore as the master cylinder: the push rod moves the master piston
  /// 1:1 in backup, as in the conventional brake paper A measured (§4.2).
  T area = T(3.8777e-4);
  /// L_c [m]: stroke, 36 mm as the master cylinder.
  T stroke = T(0.036);
  /// V_c0 [m³]: ports, valve block passages and the hose to the HCU, 5 cm³.
  T dead_volume = T(5e-6);
  /// Port stroke [m]: the compensating port closes after 0.2 mm (central valve).
  T port_stroke = T(0.2e-3);
  /// m_r [kg]: pedal arm reflected to the rod (≈0.25 kg at the pad × 3.4²) + rod.
  T rod_mass = T(3.0);
  /// F_r0 [N]: pedal return spring preload at the rod (10 N at the pad × 3.4).
  T return_preload = T(34);
  /// k_r [N/m]: pedal return spring rate at the rod.
  T return_stiffness = T(500);

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    EHCTL_FIELD(v, self, area, "A_c, pedal cylinder bore", "m^2",
                "7/8 in, the master's: push rod moves the piston 1:1 in backup");
    EHCTL_FIELD(v, self, stroke, "L_c, stroke", "m", "as the master cylinder");
    EHCTL_FIELD(v, self, dead_volume, "V_c0, ports, passages, hose", "m^3", "chosen, 5 cm^3");
    EHCTL_FIELD(v, self, port_stroke, "compensating port closes after", "m",
                "central-valve cylinder, 0.2 mm");
    EHCTL_FIELD(v, self, rod_mass, "m_r, pedal and rod reflected to the rod", "kg",
                "0.25 kg at the pad x 3.4^2");
    EHCTL_FIELD(v, self, return_preload, "F_r0, pedal return spring preload at the rod", "N",
                "10 N at the pad");
    EHCTL_FIELD(v, self, return_stiffness, "k_r, pedal return spring rate at the rod", "N/m",
                "chosen");
  }

  /// Field names carry the section of EhbParams they appear in.
  Status validate() const {
    EHCTL_RETURN_IF_ERROR(check::positive(area, "pedal_cylinder.area"));
    EHCTL_RETURN_IF_ERROR(check::positive(stroke, "pedal_cylinder.stroke"));
    EHCTL_RETURN_IF_ERROR(check::positive(dead_volume, "pedal_cylinder.dead_volume"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(port_stroke, "pedal_cylinder.port_stroke"));
    if (!(port_stroke < stroke))
      return Status::error(StatusCode::kOrdering, "pedal_cylinder.port_stroke", "must be < stroke");
    EHCTL_RETURN_IF_ERROR(check::positive(rod_mass, "pedal_cylinder.rod_mass"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(return_preload, "pedal_cylinder.return_preload"));
    return check::non_negative(return_stiffness, "pedal_cylinder.return_stiffness");
  }

  /// Return spring force at push-rod stroke x [m] (none behind the home stop) [N].
  T return_force(T x) const { return x > T(0) ? return_preload + return_stiffness * x : T(0); }
};

}  // namespace ehctl::plant
