#pragma once
/// @file
/// Figures that depend on sensor noise are reported as the mean over a range of seeds
/// with its standard error (sample standard deviation / √n). `run_seeds` runs one
/// closure per seed on a small thread pool and returns the results in seed order, so
/// the table does not depend on the number of workers.

#include <atomic>
#include <cstdint>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace ehctl::sim {

/// An inclusive seed range `first..last`, written "N" or "A-B" on the command line.
struct SeedRange {
  std::uint64_t first = 1;
  std::uint64_t last = 1;
  std::size_t count() const { return static_cast<std::size_t>(last - first + 1); }
};

/// Parse "7" or "1-20". Throws cli::InputError naming `option` on anything else
/// (empty, signs, A > B, more than kMaxSeeds seeds).
SeedRange parse_seed_range(const std::string& text, const std::string& option = "--seeds");
inline constexpr std::size_t kMaxSeeds = 10000;

/// Mean and standard error of one figure over seeds. Non-finite values are not
/// averaged: `non_finite` counts them and the mean and error are NaN if any occurred
/// (a NaN metric is an error, never silently dropped). With one value the standard
/// error is 0.
struct SeedStatistic {
  double mean = 0.0;
  double std_error = 0.0;
  std::size_t count = 0;
  std::size_t non_finite = 0;
};
SeedStatistic seed_statistic(const std::vector<double>& values);

/// Number of worker threads for `run_seeds`: $EHCTL_JOBS if set (≥ 1), else the
/// hardware concurrency (≥ 1).
unsigned default_seed_workers();

/// Run `run(seed)` for every seed of `range` on `workers` threads (0: the default) and
/// return the results in seed order. The first exception thrown by a run is rethrown
/// after all workers have stopped.
template <typename Result, typename Run>
std::vector<Result> run_seeds(const SeedRange& range, Run run, unsigned workers = 0);

template <typename Result, typename Run>
std::vector<Result> run_seeds(const SeedRange& range, Run run, unsigned workers) {
  const std::size_t n = range.count();
  std::vector<Result> results(n);
  if (workers == 0) workers = default_seed_workers();
  if (workers > n) workers = static_cast<unsigned>(n);
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&] {
    for (std::size_t i = next++; i < n; i = next++) {
      try {
        results[i] = run(range.first + i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = n;  // stop handing out seeds
      }
    }
  };
  if (workers <= 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(workers);
    for (unsigned w = 0; w < workers; ++w) pool.emplace_back(work);
    for (auto& t : pool) t.join();
  }
  if (failure) std::rethrow_exception(failure);
  return results;
}

}  // namespace ehctl::sim
