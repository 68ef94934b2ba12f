#pragma once
/// @file
/// Host-side timing for the nodes: the monotonic clock, absolute-deadline sleeps,
/// SCHED_FIFO + mlockall on request, and percentiles of recorded samples.
#include <cstdint>
#include <string>
#include <vector>

namespace ehctl::bridge {

/// CLOCK_MONOTONIC [ns].
std::int64_t monotonic_ns();
/// clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) until `deadline_ns`; false if a
/// signal interrupted it.
bool sleep_until(std::int64_t deadline_ns);
/// Sleep until `spin_ns` before the deadline, then busy-wait on the clock up to it:
/// the wake-up latency of the timer (and of a CPU leaving a sleep state) is paid
/// before the deadline, not after it. false if a signal interrupted the sleep.
bool sleep_until_spinning(std::int64_t deadline_ns, std::int64_t spin_ns);

struct RtResult {
  bool requested = false;
  bool sched_fifo = false;
  bool mlockall = false;
  int cpu = -1;  ///< the CPU the process is pinned to (-1: not pinned)
  std::string message;  ///< what was granted and what was refused (and why)
};
/// `--rt`: SCHED_FIFO at `priority` and mlockall(MCL_CURRENT | MCL_FUTURE), each where
/// permitted; the message says which was refused.
/// Also sets the timer slack to 1 ns. Call it before the LCM instance is created:
/// LCM's udpm receive thread inherits the policy (and the CPU mask) of its creator.
/// `cpu` >= 0 pins the process to that CPU (sched_setaffinity) where it exists.
RtResult request_realtime(int priority, int cpu = -1);

/// p-th percentile (0..100, nearest rank) of `samples` (reordered); NaN when empty.
double percentile(std::vector<double>& samples, double p);

/// Stops a node's loop on SIGINT or SIGTERM (installed without SA_RESTART, so a
/// blocking wait returns).
void install_stop_handlers();
bool stop_requested();

}  // namespace ehctl::bridge
