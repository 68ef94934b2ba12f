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

struct RtResult {
  bool requested = false;
  bool sched_fifo = false;
  bool mlockall = false;
  std::string message;  ///< what was granted and what was refused (and why)
};
/// `--rt`: SCHED_FIFO at `priority` and mlockall(MCL_CURRENT | MCL_FUTURE), each where
/// permitted; the message says which was refused.
RtResult request_realtime(int priority);

/// p-th percentile (0..100, nearest rank) of `samples` (reordered); NaN when empty.
double percentile(std::vector<double>& samples, double p);

/// Stops a node's loop on SIGINT or SIGTERM (installed without SA_RESTART, so a
/// blocking wait returns).
void install_stop_handlers();
bool stop_requested();

}  // namespace ehctl::bridge
