#include "plant_loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ehctl::bridge {
namespace {
constexpr std::int64_t kStatusEveryTicks = 10;
}

PlantLoop::PlantLoop(LcmInterface& lcm, const PlantLoopOptions& options, std::int64_t ticks)
    : lcm_(lcm), loop_options_(options), watchdog_(options.watchdog_ticks) {
  stats_.ticks = ticks;
  stats_.rtt_us.reserve(static_cast<std::size_t>(ticks));
  stats_.jitter_us.reserve(static_cast<std::size_t>(ticks));
  if (options.mode == TimingMode::kRealtime)
    stats_.missed_windows.reserve(static_cast<std::size_t>(std::min<std::int64_t>(ticks, 100000)));
  buffer_.resize(256);
  sample_buffer_.resize(256);
  lcm_.subscribe(kControllerStatusChannel,
                 [this](const void* d, int n) { on_controller_status(d, n); });
}

bool PlantLoop::admit_command(std::int64_t seq, std::int64_t utime, bool usable,
                              std::int64_t sent_ns, std::int64_t received_ns) {
  Verdict v = slot_.check(seq, utime);
  // Sent after the tick's deadline: too late for [t_k, t_k+1), a miss like one that
  // never came. (Sent in time but handled late, because the plant was not running, is
  // the plant's lateness, not the controller's: it is applied.)
  if (v == Verdict::kAccept && sent_ns > accept_until_ns_) v = Verdict::kStale;
  if (v == Verdict::kAccept && !usable) {
    v = Verdict::kInvalid;
    answered_unusable_ = true;  // lockstep: the answer came, the tick need not wait on
  }
  // The controller's answer to a sample sent twice may come twice: the later copy is
  // expected, not a rejection.
  if ((v == Verdict::kDuplicate || v == Verdict::kStale) &&
      std::find(resent_seqs_.begin(), resent_seqs_.end(), seq) != resent_seqs_.end()) {
    ++stats_.extra_copies;
    return false;
  }
  if (v != Verdict::kAccept) {
    stats_.rejected.count(v);
    return false;
  }
  slot_.accept();
  controller_seen_ = true;
  last_rtt_us_ = double(received_ns - publish_ns_) * 1e-3;
  stats_.rtt_us.push_back(last_rtt_us_);
  return true;
}

// Apply tick k's command (or hold the last one; the fail-safe once the watchdog
// trips) over [t_k, t_k+1).
void PlantLoop::finish_tick(std::int64_t k) {
  const bool fresh = slot_.received();
  if (!fresh) ++stats_.deadline_misses;
  if (!fresh && stats_.missed_windows.size() < stats_.missed_windows.capacity())
    stats_.missed_windows.push_back({k, publish_ns_, accept_until_ns_});
  if (fresh) ++stats_.commands_applied;
  if (supervise(k, fresh)) {
    watchdog_changed(watchdog().tripped());
    publish_status(k);
  }
  apply_tick(k, fresh);
  if (k % kStatusEveryTicks == 0) publish_status(k);
}

void PlantLoop::on_controller_status(const void* data, int size) {
  ehctl_lcm::lcmt_controller_status status;
  const Verdict v =
      receive_signed(data, size, status, loop_options_.auth, heartbeat_freshness_, monotonic_ns());
  if (v == Verdict::kAccept)
    controller_seen_ = true;
  else
    stats_.rejected.count(v);
}

void PlantLoop::resend_sample() {
  if (sample_channel_ == nullptr) return;
  restamp(sample_buffer_.data(), sample_size_, loop_options_.auth, freshness_);
  lcm_.publish(sample_channel_, sample_buffer_.data(), sample_size_);
  ++stats_.samples_resent;
  resent_seqs_[resent_next_++ % resent_seqs_.size()] = slot_.seq();
}

bool PlantLoop::wait_for_controller(std::string& error) {
  if (loop_options_.wait_controller_s <= 0) return true;
  const std::int64_t give_up =
      monotonic_ns() + static_cast<std::int64_t>(loop_options_.wait_controller_s * 1e9);
  while (!controller_seen_ && !stop_requested()) {
    if (monotonic_ns() >= give_up) {
      error = "no controller status on " + std::string(kControllerStatusChannel) + " within " +
              std::to_string(loop_options_.wait_controller_s) + " s";
      return false;
    }
    lcm_.handle_until(std::min(give_up, monotonic_ns() + 50000000));
  }
  return true;
}

bool PlantLoop::run(std::string& error) {
  if (!wait_for_controller(error)) return false;
  const auto& o = loop_options_;
  const bool realtime = o.mode == TimingMode::kRealtime;
  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / o.rate_hz));
  const auto lockstep_timeout_ns = static_cast<std::int64_t>(o.lockstep_timeout_s * 1e9);
  const auto after_miss_ns = static_cast<std::int64_t>(
      std::min(o.lockstep_after_miss_s, o.lockstep_timeout_s) * 1e9);
  bool missed_last = false;
  const std::int64_t progress_every = std::max<std::int64_t>(1, stats_.ticks / 10);
  const auto spin_ns = static_cast<std::int64_t>(o.spin_us * 1e3);
  std::int64_t start_ns = monotonic_ns() + 2 * period_ns;
  if (realtime) sleep_until_spinning(start_ns, spin_ns);
  stats_.first_tick_ns = monotonic_ns();

  for (std::int64_t k = 0; k < stats_.ticks; ++k) {
    if (stop_requested()) {
      stats_.interrupted = true;
      stats_.ticks = k;
      break;
    }
    if (realtime) {
      // Begun more than half a period late, the plant was not running (a host stall, or
      // its own overrun): slip the schedule so that the controller still gets a whole
      // period for this tick, rather than counting the plant's lateness against it.
      const std::int64_t late_ns = monotonic_ns() - (start_ns + k * period_ns);
      if (late_ns > period_ns / 2) {
        start_ns += late_ns;
        ++stats_.schedule_slips;
        stats_.slipped_us += double(late_ns) * 1e-3;
      }
    }
    const std::int64_t deadline = start_ns + (k + 1) * period_ns;
    if (realtime) set_deadline_ns(deadline);
    publish_sample(k);
    if (realtime) {
      // Handle messages until the command of tick k is in, then sleep to the next
      // deadline on the absolute clock; the plant steps in the slack.
      while (!slot_.received() && monotonic_ns() < deadline && !stop_requested())
        lcm_.handle_until(deadline);
      while (lcm_.handle_until(0) > 0) {
      }  // drain what else is queued (late duplicates, injected traffic)
      finish_tick(k);
      if (monotonic_ns() > deadline) ++stats_.overruns;
      sleep_until_spinning(deadline, spin_ns);
      stats_.jitter_us.push_back(double(monotonic_ns() - deadline) * 1e-3);
    } else {
      // A lost datagram (sample or command) costs a resend, not the tick. After a miss
      // the controller is presumed dead: the run goes on at the short wait until it
      // answers again.
      const std::int64_t give_up =
          monotonic_ns() + (missed_last ? after_miss_ns : lockstep_timeout_ns);
      std::int64_t resend_at = monotonic_ns() + kLockstepResendNs;
      while (!slot_.received() && !answered_unusable_ && monotonic_ns() < give_up &&
             !stop_requested()) {
        lcm_.handle_until(std::min(give_up, resend_at));
        if (!slot_.received() && monotonic_ns() >= resend_at && monotonic_ns() < give_up) {
          resend_sample();
          resend_at = monotonic_ns() + kLockstepResendNs;
        }
      }
      missed_last = !slot_.received() && !answered_unusable_;
      finish_tick(k);
    }
    if (o.progress && ((k + 1) % progress_every == 0 || k + 1 == stats_.ticks)) {
      std::fprintf(stderr, "[plant] tick %lld/%lld  mode %s  misses %lld  rejected %lld\n",
                   static_cast<long long>(k + 1), static_cast<long long>(stats_.ticks),
                   mode_name(), static_cast<long long>(stats_.deadline_misses),
                   static_cast<long long>(stats_.rejected.total()));
    }
  }
  stats_.end_ns = monotonic_ns();
  publish_status(stats_.ticks);
  stats_.watchdog_trips = watchdog().trips();
  stats_.final_mode = mode_name();
  return true;
}

}  // namespace ehctl::bridge
