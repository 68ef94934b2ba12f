#pragma once
// The parameters of the EHB's operating-mode scenarios (`scenario.*` of `ehctl params
// ehb`; the scenarios themselves: ehb_mode_scenarios.hpp).
#include "ehctl/core/fields.hpp"
#include "ehctl/core/status.hpp"
#include "ehctl/vehicle/longitudinal.hpp"
#include "ehctl/vehicle/regen_limit.hpp"

namespace ehctl::sim {

/// How the controller fails in ehb-failsafe at `fault_time`.
enum class EhbControllerFault : int {
  kNone = 0,    ///< it does not (the HIL test kills the process instead)
  kSilent,      ///< no more commands: the watchdog's case
  kFaultFlag,   ///< commands with fault = true (and zero torque)
  kNonFinite,   ///< commands with a NaN torque
};
inline constexpr const char* kEhbControllerFaultNames[] = {"none", "silent", "fault_flag",
                                                           "non_finite"};
constexpr EnumNames enum_names(EhbControllerFault) { return {kEhbControllerFaultNames, 4}; }

/// The mode scenarios' own parameters (`scenario.*` in `ehctl params ehb`).
struct EhbModeScenarioParams {
  EhbControllerFault fault = EhbControllerFault::kSilent;
  double fault_time = 1.0;  ///< [s] into ehb-failsafe, mid-pedal
  /// ehb-failsafe: the backup relation is judged from this long after the switch on
  /// [s]: the valves switch in 5 ms, but the unpowered rotor takes about 0.1 s to be
  /// back-driven out of the piston's way (its inertia against the screw's back-drive
  /// torque less friction); until then the nut still holds the piston.
  double backup_settle_time = 0.1;
  /// Booster ratio (pedal feel): master force p_m·A_m over the driver's push-rod force [-].
  double boost_ratio = 4.0;
  double initial_speed = 20.0;  ///< ehb-regen: speed at the start [m/s] (72 km/h)
  vehicle::LongitudinalVehicleParams<double> vehicle{};
  vehicle::RegenLimitParams<double> regen{};

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    EHCTL_FIELD(v, self, fault, "ehb-failsafe: how the controller fails (none|silent|fault_flag|non_finite)",
                "-", "");
    EHCTL_FIELD(v, self, fault_time, "ehb-failsafe: when the controller fails", "s",
                "mid-pedal (ehb_mode_scenarios.cpp)");
    EHCTL_FIELD(v, self, backup_settle_time,
                "ehb-failsafe: backup relation judged from this long after the switch", "s",
                "the unpowered rotor back-driven clear, ~0.1 s");
    EHCTL_FIELD(v, self, boost_ratio, "ehb-boost: booster ratio, master force / push-rod force",
                "-", "chosen: a vacuum booster's servo ratio is 4-8");
    EHCTL_FIELD(v, self, initial_speed, "ehb-regen: vehicle speed at the start", "m/s",
                "72 km/h, chosen");
    v.section("vehicle", "longitudinal vehicle (vehicle/longitudinal.hpp)", self.vehicle);
    v.section("regen", "regenerative limit at the wheels (vehicle/regen_limit.hpp)", self.regen);
  }

  Status validate() const {
    EHCTL_RETURN_IF_ERROR(check::non_negative(fault_time, "fault_time"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(backup_settle_time, "backup_settle_time"));
    if (!(boost_ratio >= 1 && boost_ratio <= 20))
      return Status::error(StatusCode::kOutOfRange, "boost_ratio", "must be in [1, 20]");
    if (!(initial_speed >= 0 && initial_speed <= 70))
      return Status::error(StatusCode::kOutOfRange, "initial_speed", "must be in [0, 70] m/s");
    EHCTL_RETURN_IF_ERROR(vehicle.validate());
    return regen.validate();
  }
};

}  // namespace ehctl::sim
