#pragma once
/// @file
/// Pedal stroke simulator (paper A §2): a piston of area A_s behind the NC valve,
/// held by a two-stage spring (a soft spring from rest, a second, stiff one that
/// engages at the knee, as multi-spring pedal emulators are built) and a damper:
///
///   `p_s·A_s = F_s(x_s) + c_s·dx_s/dt`,  `F_s(x) = k_1·x + k_2·max(0, x − x_knee)`,
///
/// with x_s >= 0. The chamber is stiff next to the springs, so its fluid is
/// incompressible here: `q = A_s·dx_s/dt`. Fed through a valve of conductance
/// K·u from the pedal cylinder at p_c, the flow is then algebraic:
///
///   `dx_s/dt = K·u·(p_c − F_s(x_s)/A_s) / (A_s + K·u·c_s/A_s)`.
///
/// The defaults give, with a 7/8" pedal cylinder and a 3.4 pedal ratio, a pedal
/// force–travel curve like a conventional pedal's (≈ 0.8 N/mm soft first stage to
/// 50 mm of pedal, ≈ 5.8 N/mm beyond: 110 N at 60 mm, 340 N at 100 mm of pedal).
/// Units: m, m², N, N/m, N·s/m, Pa.

#include <algorithm>

#include "ehctl/core/fields.hpp"
#include "ehctl/core/status.hpp"

namespace ehctl::plant {

template <typename T>
struct PedalSimulatorParams {
  /// A_s [m²]: 7/8" bore, the pedal cylinder's, so simulator travel = push-rod travel.
  T area = T(3.8777e-4);
  /// k_1 [N/m]: first stage, 0.8 N/mm at the pedal pad = 0.8·3.4² N/mm at the rod.
  T soft_stiffness = T(9.248e3);
  /// x_knee [m]: the second spring engages at 50 mm of pedal = 14.7 mm of rod.
  T knee = T(14.7e-3);
  /// k_2 [N/m]: second stage, 5 N/mm more at the pedal = 5·3.4² N/mm at the rod.
  T stiff_stiffness = T(5.78e4);
  /// c_s [N·s/m]: damping orifice, +30 N at the rod for a 0.1 m/s apply.
  T damping = T(300);

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    constexpr const char* kFeel = "conventional pedal feel, 0.8 then 5.8 N/mm at the pedal";
    EHCTL_FIELD(v, self, area, "A_s, simulator piston", "m^2", "7/8 in bore");
    EHCTL_FIELD(v, self, soft_stiffness, "k_1, first-stage spring", "N/m", kFeel);
    EHCTL_FIELD(v, self, knee, "x_knee, second spring engages", "m", "50 mm of pedal");
    EHCTL_FIELD(v, self, stiff_stiffness, "k_2, second-stage spring", "N/m", kFeel);
    EHCTL_FIELD(v, self, damping, "c_s, damping orifice", "N*s/m", "+30 N at 0.1 m/s (chosen)");
  }

  /// Field names carry the section of EhbParams they appear in.
  Status validate() const {
    EHCTL_RETURN_IF_ERROR(check::positive(area, "simulator.area"));
    EHCTL_RETURN_IF_ERROR(check::positive(soft_stiffness, "simulator.soft_stiffness"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(knee, "simulator.knee"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(stiff_stiffness, "simulator.stiff_stiffness"));
    return check::non_negative(damping, "simulator.damping");
  }

  /// Spring force F_s(x) [N] at simulator travel x [m].
  T spring_force(T x) const {
    return soft_stiffness * x + stiff_stiffness * std::max(x - knee, T(0));
  }

  /// dx_s/dt [m/s] fed at pressure `p_c` [Pa] through conductance `k` [m³/(s·Pa)].
  T travel_rate(T x, T p_c, T k) const {
    T rate = k * (p_c - spring_force(x) / area) / (area + k * damping / area);
    if (x <= T(0) && rate < T(0)) rate = T(0);  // piston on its stop
    return rate;
  }
};

}  // namespace ehctl::plant
