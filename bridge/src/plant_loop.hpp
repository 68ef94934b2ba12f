#pragma once
/// @file
/// The DAQ side's loop, shared by every plant the bridge serves (EHB, EHS): per tick
/// k publish sample k, wait for the command echoing k (lockstep) or for the deadline
/// (realtime), then apply it over [t_k, t_k+1). The watchdog, the command slot, the
/// rejection counts, round-trip / jitter / deadline accounting and the status channel
/// live here; a plant node adds only its model, its messages and its fail-safe.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "ehctl_lcm/lcmt_controller_status.hpp"
#include "lcm_interface.hpp"
#include "message_auth.hpp"
#include "message_gate.hpp"
#include "rt_util.hpp"

namespace ehctl::bridge {

enum class TimingMode { kLockstep, kRealtime };

/// The model tick of every plant served (sim::kEhbTick, sim::kEhsTick) [s].
inline constexpr double kPlantTick = 1e-3;
/// lockstep: a sample whose command has not come within this long is sent again (the
/// controller answers a repeated sample with its command again, without stepping) [ns].
inline constexpr std::int64_t kLockstepResendNs = 100000000;

struct PlantLoopOptions {
  TimingMode mode = TimingMode::kLockstep;
  double duration_s = 0;            ///< 0: the scenario's length; longer runs repeat it
  double rate_hz = 1000;            ///< wall-clock tick rate (the model's tick stays 1 ms)
  int watchdog_ticks = 5;           ///< ticks without a valid command → the fail-safe
  double lockstep_timeout_s = 1.0;  ///< lockstep: wait this long for a command, then miss
  /// lockstep, after a missed tick: wait only this long until a command comes again (a
  /// dead controller costs this per tick, not lockstep_timeout_s)
  double lockstep_after_miss_s = 0.005;
  double wait_controller_s = 10;    ///< wait for a controller heartbeat first (0: don't)
  bool progress = false;            ///< progress lines on stderr
  double spin_us = 80;              ///< realtime: busy-wait the last spin_us before a deadline
  MessageAuth auth{};               ///< the run's key (disabled: --no-auth)
};

struct PlantRunStats {
  std::int64_t ticks = 0, deadline_misses = 0, commands_applied = 0, overruns = 0;
  /// lockstep: samples sent again because their command had not come within
  /// kLockstepResendNs (a datagram lost on a loaded host or under a flood)
  std::int64_t samples_resent = 0;
  /// lockstep: second answers to a sample sent twice (not rejections)
  std::int64_t extra_copies = 0;
  /// realtime: ticks the plant itself began more than half a period late (it was not
  /// running: a host stall or its own overrun). The schedule slips by the lateness, so
  /// the controller still gets a whole period for the tick; `slipped_us` is the sum.
  std::int64_t schedule_slips = 0;
  double slipped_us = 0;
  RejectCounts rejected;
  std::int64_t watchdog_trips = 0;
  std::vector<double> rtt_us, jitter_us;
  /// realtime: each missed tick's window {k, sample published, deadline} [ns, monotonic]
  /// (what a host-stall record is matched against)
  std::vector<std::array<std::int64_t, 3>> missed_windows;
  std::int64_t first_tick_ns = 0, end_ns = 0;  ///< the run's span [monotonic ns]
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
  /// The fail-safe's count the status channel and the summary report.
  virtual const Watchdog& watchdog() const { return watchdog_; }

  /// One tick's parts, public for the memq tests. Sample at t_k and send seq k.
  virtual void publish_sample(std::int64_t k) = 0;
  /// Count tick k's command (or its absence), run the watchdog, apply it over
  /// [t_k, t_k+1) (apply_tick).
  void finish_tick(std::int64_t k);
  /// Publish the plant's status (its own message type) for tick k.
  virtual void publish_status(std::int64_t k) = 0;
  /// realtime: tick k's deadline [monotonic ns]; a command handled after it is stale.
  void set_deadline_ns(std::int64_t deadline_ns) { accept_until_ns_ = deadline_ns; }

 protected:
  /// `ticks`: samples in the run.
  PlantLoop(LcmInterface& lcm, const PlantLoopOptions& options, std::int64_t ticks);

  /// Read commands of type Command from `channel`: an undecodable one is garbage, one
  /// failing the MAC unauthenticated, a copy of an earlier one replayed, one whose
  /// values `usable(cmd)` refuses (non-finite, beyond the actuator's range) invalid, one
  /// that is not the echo of the tick in flight stale, duplicate or out of order (all
  /// counted); the one accepted goes to `take(cmd)` and its round trip is recorded.
  template <typename Command, typename Usable, typename Take>
  void subscribe_commands(const char* channel, Usable usable, Take take) {
    lcm_.subscribe(channel, [this, usable, take](const void* data, int size) {
      const std::int64_t received_ns = monotonic_ns();
      Command cmd{};
      const Verdict v = receive_signed(data, size, cmd, loop_options_.auth, command_freshness_,
                                       received_ns);
      if (v != Verdict::kAccept) {
        stats_.rejected.count(v);
        return;
      }
      // On time means sent by the deadline: an authenticated command's send instant is
      // its freshness value (MAC'd, same clock); without a key only its arrival counts.
      const std::int64_t sent_ns = loop_options_.auth.enabled() ? cmd.freshness_ns : received_ns;
      if (admit_command(cmd.seq, cmd.utime, usable(cmd), sent_ns, received_ns)) take(cmd);
    });
  }
  /// The watchdog tripped (true: go to the fail-safe) or a valid command ended it.
  virtual void watchdog_changed(bool tripped) = 0;
  /// Run the fail-safe's count for tick k (`fresh`: its command came and was usable);
  /// true when the tripped state changed. The default counts fresh commands only; a
  /// plant with its own supervisor (the EHB) overrides this and watchdog() (above).
  virtual bool supervise(std::int64_t /*k*/, bool fresh) { return watchdog_.tick(fresh); }
  /// Tick k's echo came, authentic and in time, but with values usable() refused.
  bool answered_unusable() const { return answered_unusable_; }
  /// Score tick k and step the plant over [t_k, t_k+1) (`fresh`: tick k's command came).
  virtual void apply_tick(std::int64_t k, bool fresh) = 0;
  /// The plant's mode by name (progress lines, summary).
  virtual const char* mode_name() const = 0;

  /// Publish sample message `msg` of tick k with `utime`: expect its echo, time it.
  template <typename Message>
  void send_sample(std::int64_t k, std::int64_t utime, const char* channel, Message& msg) {
    slot_.expect(k, utime);
    answered_unusable_ = false;
    publish_ns_ = monotonic_ns();  // before the send: the round trip includes it
    publish_signed(lcm_, channel, msg, loop_options_.auth, freshness_, sample_buffer_);
    sample_channel_ = channel;
    sample_size_ = msg.getEncodedSize();
  }
  /// Fill the fields every plant's status shares (the plant sets `mode` and its
  /// pressure) and publish it.
  template <typename Status>
  void send_status(std::int64_t k, const char* channel, Status& s) {
    s.utime = static_cast<std::int64_t>(std::llround(double(k) * kPlantTick * 1e6));
    s.seq = k;
    s.watchdog_tripped = watchdog().tripped();
    s.ticks_since_command = watchdog().ticks_since_command();
    s.watchdog_trips = watchdog().trips();
    s.commands_applied = stats_.commands_applied;
    s.rejected_garbage = stats_.rejected.garbage;
    s.rejected_unauthenticated = stats_.rejected.unauthenticated;
    s.rejected_replayed = stats_.rejected.replayed;
    s.rejected_stale = stats_.rejected.stale;
    s.rejected_duplicate = stats_.rejected.duplicate;
    s.rejected_out_of_order = stats_.rejected.out_of_order;
    s.rejected_invalid = stats_.rejected.invalid;
    s.deadline_misses = stats_.deadline_misses;
    s.last_rtt_us = last_rtt_us_;
    publish_signed(lcm_, channel, s, loop_options_.auth, freshness_, buffer_);
  }

  LcmInterface& lcm_;
  PlantLoopOptions loop_options_;
  Watchdog watchdog_;
  CommandSlot slot_;
  PlantRunStats stats_;
  std::vector<std::uint8_t> buffer_;

 private:
  /// An authentic, fresh controller status (heartbeat) says a controller is up.
  void on_controller_status(const void* data, int size);
  bool admit_command(std::int64_t seq, std::int64_t utime, bool usable, std::int64_t sent_ns,
                     std::int64_t received_ns);
  bool wait_for_controller(std::string& error);

  std::int64_t publish_ns_ = 0;
  /// realtime: a command sent after this instant (tick k's deadline) is stale.
  std::int64_t accept_until_ns_ = std::numeric_limits<std::int64_t>::max();
  bool controller_seen_ = false;
  bool answered_unusable_ = false;
  double last_rtt_us_ = 0;
  FreshnessSource freshness_;
  FreshnessCheck command_freshness_, heartbeat_freshness_;
  /// The sample in flight, encoded, for a lockstep resend.
  std::vector<std::uint8_t> sample_buffer_;
  const char* sample_channel_ = nullptr;
  int sample_size_ = 0;
  /// The latest ticks whose sample was sent again (their answers may come twice).
  std::array<std::int64_t, 16> resent_seqs_ = filled(-1);
  std::size_t resent_next_ = 0;
  static constexpr std::array<std::int64_t, 16> filled(std::int64_t v) {
    std::array<std::int64_t, 16> a{};
    for (auto& x : a) x = v;
    return a;
  }
  void resend_sample();
};

}  // namespace ehctl::bridge
