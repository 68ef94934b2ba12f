#pragma once
/// @file
/// The DAQ side's loop, shared by every plant the bridge serves (EHB, EHS): per tick
/// k publish sample k, wait for the command echoing k (lockstep) or for the deadline
/// (realtime), then apply it over [t_k, t_k+1). The watchdog, the command slot, the
/// rejection counts, round-trip / jitter / deadline accounting and the status channel
/// live here; a plant node adds only its model, its messages and its fail-safe.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "ehctl_lcm/lcmt_ehctl_plant_status.hpp"
#include "lcm_interface.hpp"
#include "message_gate.hpp"
#include "rt_util.hpp"

namespace ehctl::bridge {

enum class TimingMode { kLockstep, kRealtime };

/// The model tick of every plant served (sim::kEhbTick, sim::kEhsTick) [s].
inline constexpr double kPlantTick = 1e-3;

struct PlantLoopOptions {
  TimingMode mode = TimingMode::kLockstep;
  double duration_s = 0;            ///< 0: the scenario's length; longer runs repeat it
  double rate_hz = 1000;            ///< wall-clock tick rate (the model's tick stays 1 ms)
  int watchdog_ticks = 5;           ///< ticks without a valid command → the fail-safe
  double lockstep_timeout_s = 1.0;  ///< lockstep: wait this long for a command, then miss
  double wait_controller_s = 10;    ///< wait for a controller heartbeat first (0: don't)
  bool progress = false;            ///< progress lines on stderr
  double spin_us = 80;              ///< realtime: busy-wait the last spin_us before a deadline
};

struct PlantRunStats {
  std::int64_t ticks = 0, deadline_misses = 0, commands_applied = 0, overruns = 0;
  /// realtime: misses in ticks the plant itself began more than half a period late
  /// (it was not running: a host stall), as opposed to a command that came late.
  std::int64_t misses_late_start = 0;
  RejectCounts rejected;
  std::int64_t watchdog_trips = 0;
  std::vector<double> rtt_us, jitter_us;
  bool interrupted = false;
  std::string final_mode = "active";  ///< the plant's mode at the end
};

class PlantLoop {
 public:
  virtual ~PlantLoop() = default;
  PlantLoop(const PlantLoop&) = delete;
  PlantLoop& operator=(const PlantLoop&) = delete;

  /// Runs the whole scenario; returns false (with `error`) if no controller showed up.
  bool run(std::string& error);

  const PlantRunStats& stats() const { return stats_; }
  const CommandSlot& slot() const { return slot_; }

  /// One tick's parts, public for the memq tests. Sample at t_k and send seq k.
  virtual void publish_sample(std::int64_t k) = 0;
  /// Count tick k's command (or its absence), run the watchdog, apply it over
  /// [t_k, t_k+1) (apply_tick).
  void finish_tick(std::int64_t k);
  void publish_status(std::int64_t k);
  /// realtime: tick k's deadline [monotonic ns]; a command handled after it is stale.
  void set_deadline_ns(std::int64_t deadline_ns) { accept_until_ns_ = deadline_ns; }

 protected:
  /// `ticks`: samples in the run.
  PlantLoop(LcmInterface& lcm, const PlantLoopOptions& options, std::int64_t ticks);

  /// Read commands of type Command from `channel`: an undecodable one is garbage, one
  /// whose values `usable(cmd)` refuses (non-finite) invalid, one that is not the echo
  /// of the tick in flight stale, duplicate or out of order (all counted); the one
  /// accepted goes to `take(cmd)` and its round trip is recorded.
  template <typename Command, typename Usable, typename Take>
  void subscribe_commands(const char* channel, Usable usable, Take take) {
    lcm_.subscribe(channel, [this, usable, take](const void* data, int size) {
      const std::int64_t received_ns = monotonic_ns();
      Command cmd;
      if (!decode_message(data, size, cmd)) {
        stats_.rejected.count(Verdict::kGarbage);
        return;
      }
      if (admit_command(cmd.seq, cmd.utime, usable(cmd), received_ns)) take(cmd);
    });
  }
  /// The watchdog tripped (true: go to the fail-safe) or a valid command ended it.
  virtual void watchdog_changed(bool tripped) = 0;
  /// Score tick k and step the plant over [t_k, t_k+1) (`fresh`: tick k's command came).
  virtual void apply_tick(std::int64_t k, bool fresh) = 0;
  /// What EHCTL_PLANT_STATUS says of this plant: `mode`, its name (progress, summary)
  /// and `master_pressure_pa`.
  struct StatusView {
    std::int8_t mode;
    const char* mode_name;
    double pressure_pa;
  };
  virtual StatusView status_view() const = 0;

  /// Publish sample message `msg` of tick k with `utime`: expect its echo, time it.
  template <typename Message>
  void send_sample(std::int64_t k, std::int64_t utime, const char* channel, const Message& msg) {
    slot_.expect(k, utime);
    publish_ns_ = monotonic_ns();  // before the send: the round trip includes it
    publish_message(lcm_, channel, msg, buffer_);
  }

  LcmInterface& lcm_;
  PlantLoopOptions loop_options_;
  Watchdog watchdog_;
  CommandSlot slot_;
  PlantRunStats stats_;
  std::vector<std::uint8_t> buffer_;

 private:
  void on_controller_status(const void*, int) { controller_seen_ = true; }
  bool admit_command(std::int64_t seq, std::int64_t utime, bool usable, std::int64_t received_ns);
  bool wait_for_controller(std::string& error);

  std::int64_t publish_ns_ = 0;
  /// realtime: a command handled after this instant (tick k's deadline) is stale.
  std::int64_t accept_until_ns_ = std::numeric_limits<std::int64_t>::max();
  bool controller_seen_ = false;
  double last_rtt_us_ = 0;
};

}  // namespace ehctl::bridge
