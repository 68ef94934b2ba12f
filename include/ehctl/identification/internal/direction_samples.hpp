#pragma once
/// @file
/// Splitting (v, F) samples into the two friction branches, shared by the
/// steady-state fits. Not public API.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <vector>

#include "ehctl/core/status.hpp"

namespace ehctl::identification::internal {

/// Magnitudes of one direction's samples, sorted by speed (ties keep input order, so
/// the fit is deterministic whatever the sort implementation).
template <typename T>
struct DirectionSamples {
  std::vector<T> speed;      ///< |v| > 0 [m/s or rad/s]
  std::vector<T> magnitude;  ///< sgn(v)·F, i.e. |F| for friction that opposes v [N or N·m]

  std::size_t size() const { return speed.size(); }
  std::size_t distinct_speeds() const {
    std::size_t count = 0;
    for (std::size_t i = 0; i < speed.size(); ++i) count += (i == 0 || speed[i] != speed[i - 1]);
    return count;
  }
};

/// v > 0 goes to `positive`, v < 0 to `negative` (as |v| and sgn(v)·F); v == 0 says
/// nothing about either branch's sliding friction and is dropped. sgn(v)·F rather
/// than |F|: a sample with the wrong sign (noise near zero force) then counts
/// against the fit instead of being folded onto the right side.
template <typename T>
Status split_by_direction(const T* v, const T* f, std::size_t n, DirectionSamples<T>& positive,
                          DirectionSamples<T>& negative) {
  if (n == 0) return Status::error(StatusCode::kInvalidInput, "n", "must be > 0 (no samples)");
  if (v == nullptr) return Status::error(StatusCode::kInvalidInput, "v", "must not be null");
  if (f == nullptr) return Status::error(StatusCode::kInvalidInput, "F", "must not be null");
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return Status::error(StatusCode::kNotFinite, "v", "must be finite");
    if (!std::isfinite(f[i])) return Status::error(StatusCode::kNotFinite, "F", "must be finite");
  }
  auto collect = [&](bool want_positive, DirectionSamples<T>& out) {
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < n; ++i) {
      if (want_positive ? v[i] > T(0) : v[i] < T(0)) order.push_back(i);
    }
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return std::abs(v[a]) < std::abs(v[b]); });
    out.speed.clear();
    out.magnitude.clear();
    for (std::size_t i : order) {
      out.speed.push_back(std::abs(v[i]));
      out.magnitude.push_back(v[i] > T(0) ? f[i] : -f[i]);
    }
  };
  collect(true, positive);
  collect(false, negative);
  return Status::ok();
}

}  // namespace ehctl::identification::internal
