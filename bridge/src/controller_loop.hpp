#pragma once
/// @file
/// The ECU side's bookkeeping, shared by every controller the bridge serves (EHB,
/// EHS): the sensor channel's sequence check and rejection counts, compute-time
/// accounting, and the status channel (EHCTL_CONTROLLER_STATUS). A controller node
/// adds only its message types, its range check and its controller.
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "ehctl_lcm/lcmt_controller_status.hpp"
#include "lcm_interface.hpp"
#include "message_auth.hpp"
#include "message_gate.hpp"
#include "rt_util.hpp"

namespace ehctl::bridge {

/// What a controller node sends: a command and its fault flag. The default is the safe
/// command (0) with the fault set, for a sample the node refuses.
struct GuardedCommand {
  double command = 0;
  bool fault = true;
};

/// A controller output as sent by the nodes whose safe command is 0 (EHS, DC motor):
/// the controller's command, or the safe command with the fault set when the controller
/// reports a fault or its command is not finite.
template <typename Output>
GuardedCommand guarded_command(const Output& out) {
  const double command = double(out.command);
  if (!std::isfinite(command) || out.fault) return {};
  return {command, false};
}

class ControllerLoop {
 public:
  virtual ~ControllerLoop() = default;
  ControllerLoop(const ControllerLoop&) = delete;
  ControllerLoop& operator=(const ControllerLoop&) = delete;

  /// Publish the controller status (heartbeat).
  void publish_status();

  const RejectCounts& rejected() const { return rejected_; }
  std::int64_t commands_sent() const { return commands_sent_; }
  /// Commands sent again for a sample the plant repeated (lockstep, authenticated).
  std::int64_t commands_resent() const { return commands_resent_; }
  /// Late copies of an already answered sample (authenticated), ignored.
  std::int64_t late_copies() const { return late_copies_; }
  std::int64_t fault_count() const { return fault_count_; }
  /// Compute time of every step so far [ns] (reserved up front).
  std::vector<double>& compute_times_ns() { return compute_ns_; }
  /// The DSP's view of the DAQ: samples that never arrived (gaps in the accepted seq;
  /// in realtime, ticks the plant did not send in time or that were lost) and the wall
  /// time between consecutive accepted samples [ns] (reserved up front).
  std::int64_t missed_samples() const { return missed_samples_; }
  std::vector<double>& sample_intervals_ns() { return interval_ns_; }
  std::vector<double>& sample_deliveries_ns() { return delivery_ns_; }

 protected:
  /// `auth`: the run's key (disabled: --no-auth).
  ControllerLoop(LcmInterface& lcm, const MessageAuth& auth);

  /// Answer each sample of type Sample on `sensors_channel` with a Command on
  /// `command_channel`: an undecodable sample is garbage, one failing the MAC
  /// unauthenticated, a copy of an earlier one replayed, one whose seq is not above
  /// the last accepted one stale or duplicate (counted, not answered); otherwise
  /// `fill(sample, command)` sets the command's values and fault flag, and the command
  /// goes out echoing seq and utime, with its compute time (unless `fill` returns false).
  template <typename Sample, typename Command, typename Fill>
  void answer_samples(const char* sensors_channel, const char* command_channel, Fill fill) {
    lcm_.subscribe(sensors_channel, [this, command_channel, fill](const void* data, int size) {
      const std::int64_t received_ns = monotonic_ns();
      Sample m{};
      const Verdict v = receive_signed(data, size, m, auth_, sample_freshness_, received_ns);
      if (v != Verdict::kAccept) {
        rejected_.count(v);
        return;
      }
      // Authenticated and fresh, yet the seq just answered: the plant sent it again
      // (its command was lost); answer with the same command, without stepping.
      if (auth_.enabled() && m.seq == sequence_.last() && command_size_ > 0) {
        resend_command(command_channel);
        return;
      }
      // A late copy of the sample before the last (sent twice, answered, and then the
      // copy came): expected, not a rejection.
      if (auth_.enabled() && m.seq == sequence_.last() - 1) {
        ++late_copies_;
        return;
      }
      if (!admit_sample(m.seq, m.utime, received_ns)) return;
      record_delivery(received_ns - m.freshness_ns);
      Command cmd{};
      cmd.utime = m.utime;
      cmd.seq = m.seq;
      const std::int64_t t0 = monotonic_ns();
      // `fill` may return false: no answer to this sample (a scripted dead controller).
      if constexpr (std::is_same_v<decltype(fill(m, cmd)), bool>) {
        if (!fill(m, cmd)) {
          command_size_ = 0;  // nor to a resend of it
          return;
        }
      } else {
        fill(m, cmd);
      }
      cmd.compute_time_ns = static_cast<std::int32_t>(monotonic_ns() - t0);
      publish_signed(lcm_, command_channel, cmd, auth_, freshness_, command_buffer_);
      command_size_ = cmd.getEncodedSize();
      command_sent(cmd.fault, cmd.compute_time_ns);
    });
  }

  LcmInterface& lcm_;

 private:
  /// The sequence check of a decoded sample: accepts it (true) or counts the reject.
  bool admit_sample(std::int64_t seq, std::int64_t utime, std::int64_t received_ns);
  void command_sent(bool fault, std::int32_t compute_ns);
  /// Sample delivery: the plant's publish instant (its freshness value) to this
  /// handler [ns]; a host stall of the controller's CPU shows here, not in the plant.
  void record_delivery(std::int64_t ns) {
    if (delivery_ns_.size() < delivery_ns_.capacity()) delivery_ns_.push_back(double(ns));
  }
  void resend_command(const char* command_channel);

  MessageAuth auth_;
  FreshnessSource freshness_;
  FreshnessCheck sample_freshness_;
  IncreasingSequence sequence_;
  RejectCounts rejected_;
  std::int64_t commands_sent_ = 0, fault_count_ = 0, last_utime_ = 0;
  std::int64_t missed_samples_ = 0, last_received_ns_ = 0;
  bool last_fault_ = false;
  std::int32_t compute_last_ns_ = 0, compute_max_ns_ = 0;
  double compute_sum_ns_ = 0;
  std::vector<double> compute_ns_, interval_ns_, delivery_ns_;
  std::vector<std::uint8_t> buffer_;
  std::vector<std::uint8_t> command_buffer_;  ///< the last command, for a resend
  int command_size_ = 0;
  std::int64_t commands_resent_ = 0, late_copies_ = 0;
  ehctl_lcm::lcmt_controller_status status_{};
};

/// What the controller nodes of the plants with one library controller share (EHS, DC
/// motor): the scenario's options, the controller built as `ehctl sim --scalar float`
/// builds it, its state and its last output. A plant adds the sample subscription
/// (answer_samples), its range check and the command message.
template <typename Scenario, typename ControllerType>
class ScenarioControllerNode : public ControllerLoop {
 public:
  using Controller = ControllerType;

 protected:
  ScenarioControllerNode(LcmInterface& lcm, const Scenario& options, const MessageAuth& auth,
                         Controller controller)
      : ControllerLoop(lcm, auth),
        options_(options),
        controller_(controller),
        state_(controller_.initial_state()) {}

  Scenario options_;
  Controller controller_;
  typename Controller::State state_;
  /// published again (with the safe command) for a rejected sample
  typename Controller::Output last_{};
};

/// An encoder word within ±2^40 counts (far beyond any piston's travel); beyond it, a
/// corrupted one.
inline bool plausible_encoder_counts(std::int64_t counts) {
  return counts > -(std::int64_t(1) << 40) && counts < (std::int64_t(1) << 40);
}

}  // namespace ehctl::bridge
