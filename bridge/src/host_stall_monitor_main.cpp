/// @file
/// host_stall_monitor: records when this host took a CPU away from everything running
/// on it. One thread per CPU, pinned, SCHED_FIFO above the HIL nodes (99 against their
/// 80), wakes on an absolute timer every --period-us; a wake-up more than
/// --threshold-us late means nothing in the guest could run there (the hypervisor, or
/// the kernel itself, held the CPU). Each such interval [last wake-up, late wake-up]
/// is written, with the CPU, to the --out JSON when the monitor ends (SIGINT / SIGTERM
/// or --duration). The tests run it beside realtime HIL runs to tell a deadline miss
/// that no controller could have met from one that the bridge caused.
#include <pthread.h>
#include <sys/prctl.h>
#include <csignal>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "csv.hpp"
#include "errors.hpp"
#include "rt_util.hpp"

namespace {

using ehctl::bridge::monotonic_ns;

struct Stall {
  std::int64_t from_ns, to_ns;
};

struct CpuRecord {
  int cpu = 0;
  bool pinned = false, sched_fifo = false;
  std::int64_t wakeups = 0;
  std::vector<Stall> stalls;      ///< reserved before the loop starts
  std::vector<double> lateness_us;  ///< every wake-up's lateness (reserved)
  std::int64_t dropped = 0;       ///< stalls beyond the reserved capacity
};

std::atomic<bool> g_stop{false};

void watch(CpuRecord& r, int priority, std::int64_t period_ns, std::int64_t threshold_ns,
           std::int64_t end_ns) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(r.cpu, &set);
  r.pinned = pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
  sched_param sp{};
  sp.sched_priority = priority;
  r.sched_fifo = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
  std::int64_t last_ns = monotonic_ns();
  std::int64_t next_ns = last_ns + period_ns;
  while (!g_stop.load(std::memory_order_relaxed) && !ehctl::bridge::stop_requested() &&
         next_ns < end_ns) {
    ehctl::bridge::sleep_until(next_ns);
    const std::int64_t now = monotonic_ns();
    const std::int64_t late = now - next_ns;
    ++r.wakeups;
    if (r.lateness_us.size() < r.lateness_us.capacity()) r.lateness_us.push_back(double(late) * 1e-3);
    if (late > threshold_ns) {
      if (r.stalls.size() < r.stalls.capacity())
        r.stalls.push_back({last_ns, now});
      else
        ++r.dropped;
      next_ns = now;  // skip the periods the CPU was gone
    }
    last_ns = now;
    next_ns += period_ns;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"host_stall_monitor: record intervals in which this host took a CPU away"};
  std::vector<int> cpus;
  double period_us = 200, threshold_us = 300, duration_s = 3600;
  int priority = 99;
  std::string out;
  app.add_option("--cpus", cpus, "CPUs to watch (default: every online CPU)");
  app.add_option("--period-us", period_us, "wake-up period [µs] (default 200)")
      ->check(CLI::Range(20.0, 100000.0));
  app.add_option("--threshold-us", threshold_us, "lateness that counts as a stall [µs] (default 300)")
      ->check(CLI::Range(1.0, 1e7));
  app.add_option("--priority", priority, "SCHED_FIFO priority (default 99)")->check(CLI::Range(1, 99));
  app.add_option("--duration", duration_s, "stop after this long [s] (default 3600)")
      ->check(CLI::Range(0.01, 86400.0));
  app.add_option("--out", out, "JSON file written when the monitor ends")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? ehctl::cli::kExitOk : ehctl::cli::kExitBadInput;
  }
  const long online = sysconf(_SC_NPROCESSORS_ONLN);
  if (cpus.empty())
    for (int c = 0; c < online; ++c) cpus.push_back(c);
  for (int c : cpus) {
    if (c < 0 || c >= online) {
      std::cerr << "error: --cpus: CPU " << c << " is not online (0.." << online - 1 << ")\n";
      return ehctl::cli::kExitBadInput;
    }
  }
  ehctl::bridge::install_stop_handlers();
  // It ends with whoever started it (a test session killed by SIGKILL included).
  const pid_t parent = getppid();
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent) return ehctl::cli::kExitRunFailure;
  const bool locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
  const auto period_ns = static_cast<std::int64_t>(period_us * 1e3);
  const auto threshold_ns = static_cast<std::int64_t>(threshold_us * 1e3);
  const std::int64_t start_ns = monotonic_ns();
  const std::int64_t end_ns = start_ns + static_cast<std::int64_t>(duration_s * 1e9);
  const auto wakeups = static_cast<std::size_t>(std::min(duration_s * 1e6 / period_us, 2e7));
  std::vector<CpuRecord> records(cpus.size());
  for (std::size_t i = 0; i < cpus.size(); ++i) {
    records[i].cpu = cpus[i];
    records[i].stalls.reserve(100000);
    records[i].lateness_us.reserve(wakeups);
  }
  std::vector<std::thread> threads;
  for (auto& r : records)
    threads.emplace_back(watch, std::ref(r), priority, period_ns, threshold_ns, end_ns);
  std::fprintf(stdout, "ready\n");
  std::fflush(stdout);
  for (auto& t : threads) t.join();
  g_stop = true;

  nlohmann::json stalls = nlohmann::json::array(), per_cpu = nlohmann::json::array();
  for (auto& r : records) {
    double longest = 0;
    for (const Stall& s : r.stalls) {
      stalls.push_back({r.cpu, s.from_ns, s.to_ns});
      longest = std::max(longest, double(s.to_ns - s.from_ns) * 1e-3);
    }
    per_cpu.push_back({{"cpu", r.cpu},
                       {"pinned", r.pinned},
                       {"sched_fifo", r.sched_fifo},
                       {"wakeups", r.wakeups},
                       {"stalls", r.stalls.size()},
                       {"stalls_dropped", r.dropped},
                       {"longest_stall_us", longest},
                       {"lateness_us_p50", ehctl::bridge::percentile(r.lateness_us, 50)},
                       {"lateness_us_p99", ehctl::bridge::percentile(r.lateness_us, 99)},
                       {"lateness_us_max", ehctl::bridge::percentile(r.lateness_us, 100)}});
  }
  const nlohmann::json summary = {{"start_ns", start_ns},
                                  {"end_ns", monotonic_ns()},
                                  {"period_us", period_us},
                                  {"threshold_us", threshold_us},
                                  {"priority", priority},
                                  {"mlockall", locked},
                                  {"cpus", per_cpu},
                                  {"stalls", stalls}};
  try {
    ehctl::cli::write_text_file(out, summary.dump(1) + "\n");
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return ehctl::cli::kExitRunFailure;
  }
  return ehctl::cli::kExitOk;
}
