#include "rt_util.hpp"

#include <sched.h>
#include <sys/prctl.h>
#include <unistd.h>
#include <signal.h>
#include <sys/mman.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>

namespace ehctl::bridge {
namespace {
volatile sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }
}  // namespace

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::int64_t(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

bool sleep_until(std::int64_t deadline_ns) {
  const timespec ts{static_cast<time_t>(deadline_ns / 1000000000),
                    static_cast<long>(deadline_ns % 1000000000)};
  for (;;) {
    const int rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    if (rc == 0) return true;
    if (rc == EINTR && g_stop) return false;
    if (rc != EINTR) return false;
  }
}

bool sleep_until_spinning(std::int64_t deadline_ns, std::int64_t spin_ns) {
  if (spin_ns > 0 && !sleep_until(deadline_ns - spin_ns)) return false;
  while (monotonic_ns() < deadline_ns) {
  }
  return true;
}

RtResult request_realtime(int priority, int cpu) {
  RtResult r;
  r.requested = true;
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  sched_param sp{};
  sp.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &sp) == 0) {
    r.sched_fifo = true;
    r.message = "SCHED_FIFO priority " + std::to_string(priority);
  } else {
    r.message = std::string("SCHED_FIFO refused (") + std::strerror(errno) +
                "; needs CAP_SYS_NICE or an rtprio limit), running SCHED_OTHER";
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    r.mlockall = true;
    r.message += ", memory locked";
  } else {
    r.message += std::string(", mlockall refused (") + std::strerror(errno) + ")";
  }
  if (cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    if (cpu < sysconf(_SC_NPROCESSORS_ONLN) && sched_setaffinity(0, sizeof set, &set) == 0) {
      r.cpu = cpu;
      r.message += ", pinned to CPU " + std::to_string(cpu);
    } else {
      r.message += ", CPU " + std::to_string(cpu) + " refused (" + std::strerror(errno) + ")";
    }
  }
  return r;
}

double percentile(std::vector<double>& samples, double p) {
  if (samples.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto n = samples.size();
  auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * double(n)));
  rank = std::clamp<std::size_t>(rank, 1, n);
  std::nth_element(samples.begin(), samples.begin() + long(rank - 1), samples.end());
  return samples[rank - 1];
}

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: waits return EINTR
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool stop_requested() { return g_stop != 0; }

}  // namespace ehctl::bridge
