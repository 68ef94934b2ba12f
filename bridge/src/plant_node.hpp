#pragma once
/// @file
/// The DAQ side of the bridge: EhbPlant<double> with the DAQ emulation (EhbSensors,
/// seeded) behind LCM. Per tick k: sample at t_k, publish seq k, apply the command
/// echoing k over [t_k, t_k+1). The loop of `ehctl sim` split at the wire, so that
/// lockstep reproduces it to the last digit.
#include <cstdint>
#include <string>
#include <vector>

#include "ehctl_lcm/lcmt_ehctl_actuator_command.hpp"
#include "ehctl_lcm/lcmt_ehctl_plant_status.hpp"
#include "ehctl_lcm/lcmt_ehctl_sensors.hpp"
#include "lcm_interface.hpp"
#include "message_gate.hpp"
#include "sim/ehb_scenario.hpp"

namespace ehctl::bridge {

enum class TimingMode { kLockstep, kRealtime };

struct PlantNodeOptions {
  sim::EhbScenarioOptions scenario{};
  TimingMode mode = TimingMode::kLockstep;
  double duration_s = 0;           ///< 0: the scenario's length; longer runs repeat it
  double rate_hz = 1000;           ///< wall-clock tick rate (the model's tick stays 1 ms)
  int watchdog_ticks = 5;          ///< ticks without a valid command → backup mode
  double lockstep_timeout_s = 1.0; ///< lockstep: wait this long for a command, then miss
  double wait_controller_s = 10;   ///< wait for a controller heartbeat first (0: don't)
  bool progress = false;           ///< progress lines on stderr
  double spin_us = 80;             ///< realtime: busy-wait the last spin_us before a deadline
};

struct PlantRunStats {
  std::int64_t ticks = 0, deadline_misses = 0, commands_applied = 0, overruns = 0;
  /// realtime: misses in ticks the plant itself began more than half a period late
  /// (it was not running: a host stall), as opposed to a command that came late.
  std::int64_t misses_late_start = 0;
  RejectCounts rejected;
  std::int64_t watchdog_trips = 0;
  std::vector<double> rtt_us, jitter_us;
  sim::EhbMetrics metrics{};
  bool interrupted = false;
  plant::EhbMode final_mode = plant::EhbMode::kActive;
};

class PlantNode {
 public:
  /// Throws cli::InputError for invalid parameters.
  PlantNode(LcmInterface& lcm, const PlantNodeOptions& options);

  /// Runs the whole scenario; returns false (with `error`) if no controller showed up.
  bool run(std::string& error);

  const PlantRunStats& stats() const { return stats_; }
  /// Feed one raw command (tests drive this through memq://).
  const CommandSlot& slot() const { return slot_; }
  plant::EhbMode mode() const { return state_.mode; }

  /// One tick's parts, public for the memq tests.
  void publish_sample(std::int64_t k);
  void finish_tick(std::int64_t k);
  void publish_status(std::int64_t k);

 private:
  void on_command(const void* data, int size);
  void on_controller_status(const void*, int) { controller_seen_ = true; }
  bool wait_for_controller(std::string& error);

  LcmInterface& lcm_;
  PlantNodeOptions options_;
  plant::EhbPlant<double> plant_;
  plant::EhbPlant<double>::State state_;
  plant::EhbSensors<double> sensors_;
  sim::EhbMetricsAccumulator scoring_;
  Watchdog watchdog_;
  CommandSlot slot_;
  std::int64_t scenario_ticks_ = 0;
  // The tick in flight: its reference, true pressure at t_k, publish time.
  sim::EhbReference reference_{};
  double t_sample_ = 0, p_true_at_sample_ = 0;
  std::int64_t publish_ns_ = 0;
  // Newest valid command.
  double torque_ = 0, p_des_ = 0;
  bool have_command_ = false;
  bool controller_seen_ = false;
  double last_rtt_us_ = 0;
  PlantRunStats stats_;
  std::vector<std::uint8_t> buffer_;
};

}  // namespace ehctl::bridge
