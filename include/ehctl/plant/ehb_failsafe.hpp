#pragma once
/// @file
/// The EHB's fail-safe supervisor, on the plant side of the ECU link: it decides each
/// tick whether the controller's command is applied or the brake falls back to backup
/// braking (paper A §2, mode 2: normally-open valve open, normally-closed valve shut,
/// motor unpowered, the driver brakes through the pedal cylinder).
///
/// A tick's command is healthy when it came, is finite and within the motor's range,
/// and the controller did not flag a fault. `limit_ticks` consecutive unhealthy ticks
/// (missing: the watchdog; unusable: NaN/inf or beyond the torque limit; fault flag:
/// the controller's own verdict) put the plant into backup on the last of them, so
/// with the default 5 the brake is in backup over the 5th tick after the first bad one.
/// One bad tick alone (a lost datagram, a glitched sample) does not open the valves:
/// switching them costs tens of milliseconds of pedal feel each way.
///
/// While the count runs, a missing or unusable command holds the last healthy torque
/// (the controller's intent a tick ago); a flagged command is not trusted at all and
/// gives 0. In backup the motor gets 0. The next healthy command ends backup and the
/// plant returns to the scenario's working mode.
///
/// @code
///   const ehctl::plant::EhbFailSafe<double> supervisor;
///   auto sup = supervisor.initial_state();
///   // every tick, before stepping the plant:
///   const auto out = supervisor.step(sup, supervisor.classify(arrived, torque, fault, 3.0), torque);
///   supervisor.apply(plant, plant_state, out, ehctl::plant::EhbMode::kBrakeByWire);
///   input.motor_torque = out.motor_torque;
/// @endcode
#include <cmath>
#include <cstdint>

#include "ehctl/core/command_watchdog.hpp"
#include "ehctl/core/fields.hpp"
#include "ehctl/core/status.hpp"
#include "ehctl/plant/ehb_plant.hpp"

namespace ehctl::plant {

/// How one tick's command reached the plant.
enum class EhbCommandHealth : std::uint8_t {
  kHealthy = 0,
  kMissing,    ///< none came in time (controller dead, link lost)
  kUnusable,   ///< non-finite, or beyond the motor's torque limit
  kFaultFlag,  ///< the controller flagged its own output as a fault
};

constexpr const char* to_string(EhbCommandHealth h) {
  switch (h) {
    case EhbCommandHealth::kHealthy: return "healthy";
    case EhbCommandHealth::kMissing: return "missing";
    case EhbCommandHealth::kUnusable: return "unusable";
    case EhbCommandHealth::kFaultFlag: return "fault_flag";
  }
  return "unknown";
}

struct EhbFailSafeParams {
  /// Consecutive unhealthy ticks that put the plant into backup [ticks]: 5 ms at 1 kHz,
  /// far below a driver's reaction (≈ 1 s) and the valves' switching time, long enough
  /// that one lost datagram does not switch them.
  int limit_ticks = 5;

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    EHCTL_FIELD(v, self, limit_ticks, "unhealthy ticks in a row before backup", "ticks",
                "chosen: 5 ms at 1 kHz (ehb_failsafe.hpp)");
  }
  Status validate() const {
    if (limit_ticks < 1 || limit_ticks > 100000)
      return Status::error(StatusCode::kOutOfRange, "limit_ticks", "must be in [1, 100000]");
    return Status::ok();
  }
};

template <typename T>
class EhbFailSafe {
 public:
  using Params = EhbFailSafeParams;

  struct State {
    CommandWatchdog watchdog{EhbFailSafeParams{}.limit_ticks};
    T held_torque = T(0);  ///< last healthy torque [N·m]
    EhbCommandHealth last = EhbCommandHealth::kHealthy;
  };

  struct Output {
    T motor_torque = T(0);  ///< torque to apply over this tick [N·m]
    bool backup = false;    ///< the plant belongs in backup over this tick
    bool changed = false;   ///< this tick entered or left backup
    EhbCommandHealth health = EhbCommandHealth::kHealthy;
  };

  explicit EhbFailSafe(const Params& params = Params{}) : params_(params), status_(params.validate()) {}

  const Params& params() const { return params_; }
  /// Invalid parameters: the supervisor behaves as with limit 1 (backup at once).
  Status status() const { return status_; }

  State initial_state() const {
    State s;
    s.watchdog = CommandWatchdog(status_ ? params_.limit_ticks : 1);
    return s;
  }

  /// The health of a command: `arrived` whether one came for this tick, its torque
  /// [N·m] and fault flag, and the motor's torque limit [N·m].
  static EhbCommandHealth classify(bool arrived, T torque, bool fault, T torque_limit) {
    if (!arrived) return EhbCommandHealth::kMissing;
    if (!std::isfinite(torque) || !(std::abs(torque) <= torque_limit))
      return EhbCommandHealth::kUnusable;
    return fault ? EhbCommandHealth::kFaultFlag : EhbCommandHealth::kHealthy;
  }

  /// One tick: the command's health and torque [N·m] → what the plant gets.
  Output step(State& s, EhbCommandHealth health, T torque) const {
    Output out;
    out.health = health;
    s.last = health;
    const bool healthy = health == EhbCommandHealth::kHealthy;
    out.changed = s.watchdog.tick(healthy);
    out.backup = s.watchdog.tripped();
    if (healthy) s.held_torque = torque;
    if (out.backup || health == EhbCommandHealth::kFaultFlag)
      out.motor_torque = T(0);
    else
      out.motor_torque = s.held_torque;
    return out;
  }

  /// Puts the plant into backup when `out` says so, and back into `working` (the
  /// scenario's mode) when a healthy command ended it.
  template <class Plant>
  static void apply(const Plant& plant, typename Plant::State& plant_state, const Output& out,
                    EhbMode working) {
    if (out.backup && plant_state.mode != EhbMode::kBackup)
      plant.set_mode(plant_state, EhbMode::kBackup);
    else if (!out.backup && plant_state.mode == EhbMode::kBackup && working != EhbMode::kBackup)
      plant.set_mode(plant_state, working);
  }

 private:
  Params params_;
  Status status_;
};

}  // namespace ehctl::plant
