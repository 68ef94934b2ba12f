#pragma once
/// @file
/// The driver's foot on the push rod. A driver told to follow a stroke profile is a
/// stiff spring–damper whose free end moves along that profile; a foot pushes, it
/// does not pull, and a leg's force is bounded:
///
///   `F = clamp(k_f·(x_cmd − x_r) + c_f·(v_cmd − v_r), 0, F_max)`.
///
/// A foot off the pedal (x_cmd = 0, rod home) pushes nothing, so a pure force input
/// (EhbInput::driver_force) is the force-driven driver. A stroke-driven driver
/// meeting a locked pedal (every valve shut) stalls at F_max instead of producing an
/// impossible pressure. Units: m, m/s, N, N/m, N·s/m.

#include <algorithm>

#include "ehctl/core/fields.hpp"
#include "ehctl/core/status.hpp"

namespace ehctl::plant {

template <typename T>
struct DriverFootParams {
  /// k_f [N/m] at the rod: stiff, the rod lags the profile by F/k_f (0.6 mm at 1.2 kN).
  T stiffness = T(2e6);
  /// c_f [N·s/m] at the rod: ζ ≈ 0.7 with the pedal's 3 kg reflected mass.
  T damping = T(3400);
  /// F_max [N] at the rod: 1000 N at the pad, a strong driver's panic force.
  T max_force = T(3400);

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    EHCTL_FIELD(v, self, stiffness, "k_f, leg stiffness at the rod", "N/m",
                "chosen stiff: 0.6 mm lag at 1.2 kN");
    EHCTL_FIELD(v, self, damping, "c_f, leg damping at the rod", "N*s/m",
                "zeta 0.7 with the pedal's reflected mass");
    EHCTL_FIELD(v, self, max_force, "F_max, strongest push at the rod", "N",
                "1000 N at the pedal pad (panic stop)");
  }

  /// Field names carry the section of EhbParams they appear in.
  Status validate() const {
    EHCTL_RETURN_IF_ERROR(check::positive(stiffness, "driver.stiffness"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(damping, "driver.damping"));
    return check::positive(max_force, "driver.max_force");
  }

  /// Foot force [N] for the commanded stroke/speed and the rod's.
  T force(T x_cmd, T v_cmd, T x_rod, T v_rod) const {
    if (!(x_cmd > T(0)) && !(x_rod < x_cmd)) return T(0);  // foot off the pedal
    const T f = stiffness * (x_cmd - x_rod) + damping * (v_cmd - v_rod);
    return std::min(std::max(f, T(0)), max_force);
  }
};

}  // namespace ehctl::plant
