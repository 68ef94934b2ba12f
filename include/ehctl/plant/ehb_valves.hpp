#pragma once
/// @file
/// The EHB's solenoid valves (paper A §2, Fig. 1) and the valve state of each
/// operating mode.
///
/// A 2/2 solenoid valve passes `q = K·u·Δp` (laminar: the orifice law
/// `q = C_d·A·sqrt(2·Δp/ρ)` replaced by its secant at a rated Δp, which keeps the
/// flow smooth through Δp = 0 where the square root's slope is infinite) with the
/// opening `u ∈ [0, 1]` moving towards its command at `1/t_switch` per second: a
/// finite switching time.
///
/// Valves of the circuit:
/// - NO (normally open): pedal cylinder ↔ the master cylinder's low-pressure chamber;
/// - NC (normally closed): pedal cylinder → pedal stroke simulator;
/// - vent (normally closed): low-pressure chamber → reservoir. Paper A does not say
///   where the low-pressure chamber's fluid goes when the piston retracts with the
///   NO valve shut; without a path the retracting piston would be hydraulically
///   locked and the brake could not release in active or brake-by-wire braking, so
///   the model gives the chamber this vent. The one-way valve (reservoir → chamber)
///   is ideal and lives in the plant: it keeps the chamber from going below
///   reservoir pressure.
///
/// Unpowered (backup: the fail-safe) every valve is at rest: NO open, NC and vent
/// closed, so the driver's pedal cylinder pushes the master piston.
///
/// @code
///   const auto cmd = ehctl::plant::ehb_valve_command(ehctl::plant::EhbMode::kBrakeByWire);
///   // cmd.no_open == false, cmd.nc_open == true: the simulator takes the pedal's fluid
/// @endcode

#include "ehctl/core/fields.hpp"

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

/// Commanded valve positions (true = open).
struct EhbValveCommand {
  bool no_open = true;     ///< NO valve, pedal cylinder ↔ low-pressure chamber
  bool nc_open = false;    ///< NC valve, pedal cylinder → simulator
  bool vent_open = false;  ///< low-pressure chamber → reservoir
};

/// The valve state of each mode (regenerative braking uses brake-by-wire's):
/// - active: the motor alone; pedal cylinder shut off (NO, NC closed), chamber vented;
/// - brake-by-wire: the simulator takes the pedal's fluid (NC open, NO closed),
///   chamber vented;
/// - boost: the driver's pedal pressure acts on the piston beside the motor (NO
///   open, NC and vent closed);
/// - backup: every valve unpowered, the same path as boost with the motor off.
constexpr EhbValveCommand ehb_valve_command(EhbMode mode) {
  switch (mode) {
    case EhbMode::kActive: return {false, false, true};
    case EhbMode::kBrakeByWire: return {false, true, true};
    case EhbMode::kBoost: return {true, false, false};
    case EhbMode::kBackup: return {true, false, false};
  }
  return {true, false, false};  // unknown: unpowered
}

/// One valve's flow characteristic and switching time.
template <typename T>
struct SolenoidValveParams {
  /// Laminar conductance K fully open [m³/(s·Pa)].
  T conductance = T(9.6e-11);
  /// Time for a full stroke of the opening [s].
  T switching_time = T(5e-3);

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    EHCTL_FIELD(v, self, conductance, "K, laminar conductance fully open", "m^3/(s*Pa)",
                "2 mm orifice, C_d 0.7, secant of the orifice law at 1 MPa");
    EHCTL_FIELD(v, self, switching_time, "full-stroke switching time", "s",
                "ABS/ESC solenoid valves switch in a few ms");
  }

};

/// The opening after `h` [s] moving towards `open` at 1/t_switch per second.
template <typename T>
T valve_opening_step(T opening, bool open, const SolenoidValveParams<T>& p, T h) {
  const T rate = h / p.switching_time;
  if (open) return opening + rate >= T(1) ? T(1) : opening + rate;
  return opening - rate <= T(0) ? T(0) : opening - rate;
}

}  // namespace ehctl::plant
