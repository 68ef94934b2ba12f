#pragma once
/// @file
/// Least-squares fit of paper A's four-line friction (§5.2, Fig. 5) to (v, F) samples.
///
/// Per direction, on speeds s = |v| > 0 and magnitudes y = sgn(v)·F, a continuous
/// two-segment line (hinge) with knot k:
///   `y = c0 + c1·s + c2·max(s − k, 0)`
/// giving `f_zero = c0` [N], `v_min = k` [m/s], `f_min = c0 + c1·k` [N],
/// `v_max` = the largest measured speed [m/s] and `f_max` = the hinge there [N]
/// (units: N and m/s for a piston, N·m and rad/s for a shaft).
///
/// The fit is least squares within the four lines' shape (Fig. 5): friction falls from
/// f_zero to its minimum at v_min and rises from there, `c1 <= 0 <= c1 + c2`; data
/// that rise and then fall (noise, a rig artefact) are not fitted by a peak.
///
/// It is not a grid search: for a fixed knot the model is linear, and (Hudson 1966,
/// segmented regression) the free optimal knot either lies on a measured speed, or
/// strictly between two neighbouring ones, where it is the crossing of the two lines
/// fitted separately to the samples on each side. Where the free optimum breaks the
/// shape, the constrained one lies on its boundary: the falling line flat (c1 = 0), the
/// rising one flat (c1 + c2 = 0), or all flat; each is a segmented regression with the
/// same two kinds of knot.
/// Every candidate is scored for every gap in O(1) from prefix sums, the few best gaps
/// are refitted by QR least squares, and the lowest SSE of the right shape wins:
/// O(N log N) in all (the sort). The knot is searched from the second to the
/// second-to-last distinct speed, so that each line is pinned by at least two speeds.
/// Samples with v = 0 are ignored.
///
/// Setup-time code: allocates (std::vector, dynamic Eigen); not for the control loop.
///
/// @code
///   const auto fit = ehctl::identification::fit_four_line(v.data(), f.data(), v.size());
///   if (!fit.status) { report(fit.status.field(), fit.status.rule()); return; }
///   const ehctl::friction::FourLined compensator(fit.params);
/// @endcode

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "ehctl/core/status.hpp"
#include "ehctl/friction/four_line.hpp"
#include "ehctl/identification/internal/direction_samples.hpp"
#include "ehctl/identification/least_squares.hpp"

namespace ehctl::identification {

template <typename T>
struct FourLineFit {
  Status status;                                  ///< ok, or the field and rule that failed
  typename friction::FourLine<T>::Params params;  ///< fitted lines, both directions
  T rms_residual_positive = T(0);                 ///< RMS of fit − data for v > 0 [N or N·m]
  T rms_residual_negative = T(0);                 ///< same for v < 0
};

/// Fewest distinct speeds per direction: two per line, so that neither line is
/// pinned by a single speed and the fit has residual degrees of freedom.
inline constexpr std::size_t kFourLineMinDistinctSpeeds = 4;

namespace internal {

template <typename T>
struct HingeFit {
  T c0 = T(0), c1 = T(0), c2 = T(0), knot = T(0);
  T sse = std::numeric_limits<T>::infinity();
};

/// The four lines' shape: falling (or flat) to the knot, rising (or flat) after it.
template <typename T>
bool has_friction_shape(T c1, T c2) {
  return c1 <= T(0) && c1 + c2 >= T(0);
}

/// Straight line y = intercept + slope·s through samples [begin, end).
template <typename T>
LeastSquaresSolution<T> fit_line(const DirectionSamples<T>& d, std::size_t begin, std::size_t end) {
  const auto rows = static_cast<Eigen::Index>(end - begin);
  Matrix<T> a(rows, 2);
  Vector<T> b(rows);
  for (Eigen::Index i = 0; i < rows; ++i) {
    const std::size_t k = begin + static_cast<std::size_t>(i);
    a(i, 0) = T(1);
    a(i, 1) = d.speed[k];
    b(i) = d.magnitude[k];
  }
  return solve_least_squares(a, b);
}

template <typename T>
struct Line {
  T intercept, slope, sse;
};

/// The constant (mean) through samples [begin, end), as a line of slope 0.
template <typename T>
Line<T> flat_line(const DirectionSamples<T>& d, std::size_t begin, std::size_t end) {
  T mean = T(0), sse = T(0);
  for (std::size_t i = begin; i < end; ++i) mean += d.magnitude[i];
  mean /= static_cast<T>(end - begin);
  for (std::size_t i = begin; i < end; ++i) sse += (d.magnitude[i] - mean) * (d.magnitude[i] - mean);
  return {mean, T(0), sse};
}

/// Which hinge a fit with a fixed knot k is: free, y = c0 + c1·s + c2·(s − k)+; or on
/// the shape's boundary, the falling line flat (c1 = 0, y = c0 + c2·(s − k)+) or the
/// rising one (c1 + c2 = 0, y = c0 + c1·min(s, k)).
enum class HingeSide { kFree, kFlatFirst, kFlatAfter };

/// Least-squares hinge with the knot fixed; sse = +inf if the fit is not well posed.
template <typename T>
HingeFit<T> fit_hinge_at(const DirectionSamples<T>& d, T knot, HingeSide side) {
  const auto rows = static_cast<Eigen::Index>(d.size());
  Matrix<T> a(rows, side == HingeSide::kFree ? 3 : 2);
  Vector<T> b(rows);
  for (Eigen::Index i = 0; i < rows; ++i) {
    const T s = d.speed[static_cast<std::size_t>(i)];
    const T h = s > knot ? s - knot : T(0);
    a(i, 0) = T(1);
    if (side == HingeSide::kFree) {
      a(i, 1) = s;
      a(i, 2) = h;
    } else {
      a(i, 1) = side == HingeSide::kFlatFirst ? h : std::min(s, knot);
    }
    b(i) = d.magnitude[static_cast<std::size_t>(i)];
  }
  const auto x = solve_least_squares(a, b);
  if (!x.status) return {};
  if (side == HingeSide::kFree) return {x.x(0), x.x(1), x.x(2), knot, x.sse};
  if (side == HingeSide::kFlatFirst) return {x.x(0), T(0), x.x(1), knot, x.sse};
  return {x.x(0), x.x(1), -x.x(1), knot, x.sse};
}

/// Running sums of speed x and magnitude z over a run of samples (long double: the
/// candidate scores below subtract them, and a direction may hold millions of rows).
struct SampleSums {
  long double n = 0, x = 0, xx = 0, z = 0, xz = 0, zz = 0;
  void add(long double xi, long double zi) {
    n += 1;
    x += xi;
    xx += xi * xi;
    z += zi;
    xz += xi * zi;
    zz += zi * zi;
  }
  SampleSums minus(const SampleSums& o) const {
    return {n - o.n, x - o.x, xx - o.xx, z - o.z, xz - o.xz, zz - o.zz};
  }
};

/// SSE of the straight line through the samples summed in `m`; +inf if degenerate.
inline long double line_sse(const SampleSums& m) {
  const long double cxx = m.xx - m.x * m.x / m.n;
  const long double cxz = m.xz - m.x * m.z / m.n;
  const long double czz = m.zz - m.z * m.z / m.n;
  if (!(cxx > 0)) return std::numeric_limits<long double>::infinity();
  return czz - cxz * cxz / cxx;
}

/// SSE of the constant through the samples summed in `m`.
inline long double flat_sse(const SampleSums& m) { return m.zz - m.z * m.z / m.n; }

/// Approximate SSE of every knot candidate in O(1) each, from prefix sums of the
/// centred and scaled samples: gap j scores the better of its two kinds (knot on u_j,
/// knot strictly inside (u_j, u_j+1)). Only used to rank the gaps; the winners are
/// refitted exactly by QR, so the result is that of trying every gap by QR.
template <typename T>
std::vector<long double> score_gaps(const DirectionSamples<T>& d, const std::vector<std::size_t>& first) {
  const std::size_t m = first.size() - 1;
  const long double x0 = d.speed.front(), xs = (long double)d.speed.back() - x0;
  long double z0 = 0, z_lo = d.magnitude[0], z_hi = d.magnitude[0];
  for (const T y : d.magnitude) {
    z0 += y;
    z_lo = std::min<long double>(z_lo, y);
    z_hi = std::max<long double>(z_hi, y);
  }
  z0 /= static_cast<long double>(d.size());
  const long double zs = z_hi > z_lo ? z_hi - z_lo : 1;
  auto x_of = [&](T s) { return ((long double)s - x0) / xs; };
  // prefix[j]: sums over samples [0, first[j]).
  std::vector<SampleSums> prefix(m + 1);
  for (std::size_t j = 0; j < m; ++j) {
    SampleSums acc = prefix[j];
    for (std::size_t i = first[j]; i < first[j + 1]; ++i)
      acc.add(x_of(d.speed[i]), ((long double)d.magnitude[i] - z0) / zs);
    prefix[j + 1] = acc;
  }
  const SampleSums& all = prefix[m];
  const long double inf = std::numeric_limits<long double>::infinity();
  std::vector<long double> score(m, inf);
  for (std::size_t j = 1; j + 1 < m; ++j) {
    const SampleSums high = all.minus(prefix[j + 1]);  // speeds above u_j
    // Knot on u_j: columns 1, x, h = (x - k)+, intercept eliminated by centring.
    const long double k = x_of(d.speed[first[j]]);
    const long double sh = high.x - k * high.n;
    const long double shh = high.xx - 2 * k * high.x + k * k * high.n;
    const long double sxh = high.xx - k * high.x;
    const long double shz = high.xz - k * high.z;
    const long double cxx = all.xx - all.x * all.x / all.n;
    const long double cxh = sxh - all.x * sh / all.n;
    const long double chh = shh - sh * sh / all.n;
    const long double cxz = all.xz - all.x * all.z / all.n;
    const long double chz = shz - sh * all.z / all.n;
    const long double czz = all.zz - all.z * all.z / all.n;
    const long double det = cxx * chh - cxh * cxh;
    if (det > 1e-15L * cxx * chh) {
      const long double b1 = (chh * cxz - cxh * chz) / det;
      const long double b2 = (cxx * chz - cxh * cxz) / det;
      if (has_friction_shape(b1, b2)) score[j] = czz - b1 * cxz - b2 * chz;
    }
    // The shape's boundary, knot on u_j: one regressor, h (c1 = 0) or x − h = min(x, k).
    if (chh > 0 && chz >= 0) score[j] = std::min(score[j], czz - chz * chz / chh);
    const long double cgg = cxx - 2 * cxh + chh, cgz = cxz - chz;
    if (cgg > 0 && cgz <= 0) score[j] = std::min(score[j], czz - cgz * cgz / cgg);
    // Knot inside (u_j, u_j+1): two separate lines, falling then rising.
    const SampleSums& low = prefix[j + 1];
    auto slope = [](const SampleSums& q) {
      return (q.xz - q.x * q.z / q.n) / (q.xx - q.x * q.x / q.n);
    };
    if (j + 2 < m) {
      const long double down = slope(low), up = slope(high);
      if (down <= 0 && up >= 0) score[j] = std::min(score[j], line_sse(low) + line_sse(high));
      if (up >= 0) score[j] = std::min(score[j], flat_sse(low) + line_sse(high));
      if (down <= 0) score[j] = std::min(score[j], line_sse(low) + flat_sse(high));
    }
  }
  return score;
}

/// How many of the best-scored gaps are refitted exactly: more than one, so that
/// near-ties the scores cannot resolve are settled by QR.
inline constexpr std::size_t kHingeRefits = 4;

template <typename T>
HingeFit<T> fit_hinge(const DirectionSamples<T>& d) {
  // first[j]: index of the first sample at the j-th distinct speed; first[m] = size.
  std::vector<std::size_t> first;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (i == 0 || d.speed[i] != d.speed[i - 1]) first.push_back(i);
  }
  const std::size_t m = first.size();
  first.push_back(d.size());
  auto distinct = [&](std::size_t j) { return d.speed[first[j]]; };

  // The kHingeRefits best gaps by score, then refitted in increasing j (as a scan of
  // every gap would meet them, so that exact ties go the same way).
  const std::vector<long double> score = score_gaps(d, first);
  std::vector<std::size_t> gaps;
  for (std::size_t j = 1; j + 1 < m; ++j) gaps.push_back(j);
  const std::size_t keep = std::min(kHingeRefits, gaps.size());
  std::partial_sort(gaps.begin(), gaps.begin() + static_cast<std::ptrdiff_t>(keep), gaps.end(),
                    [&](std::size_t a, std::size_t b) {
                      return score[a] < score[b] || (score[a] == score[b] && a < b);
                    });
  gaps.resize(keep);
  std::sort(gaps.begin(), gaps.end());

  // All flat: inside the shape whatever the data, so the fit always has an answer.
  HingeFit<T> best;
  if (m >= 2) {
    const Line<T> flat = flat_line(d, 0, d.size());
    best = {flat.intercept, T(0), T(0), distinct(1), flat.sse};
  }
  auto keep_if_better = [&](const HingeFit<T>& c) {
    if (c.sse < best.sse && has_friction_shape(c.c1, c.c2)) best = c;
  };
  for (const std::size_t j : gaps) {
    // Knot on the measured speed u_j: free, then either side flat.
    for (const HingeSide side : {HingeSide::kFree, HingeSide::kFlatFirst, HingeSide::kFlatAfter})
      keep_if_better(fit_hinge_at(d, distinct(j), side));
    // Knot strictly inside (u_j, u_j+1): separate fits on each side, kept if they cross
    // there: two lines, or one of them flat (the shape's boundary).
    if (j + 2 < m) {
      const auto low = fit_line(d, 0, first[j + 1]);
      const auto high = fit_line(d, first[j + 1], d.size());
      if (!low.status || !high.status) continue;
      const Line<T> flat_low = flat_line(d, 0, first[j + 1]);
      const Line<T> flat_high = flat_line(d, first[j + 1], d.size());
      const Line<T> line_low{low.x(0), low.x(1), low.sse}, line_high{high.x(0), high.x(1), high.sse};
      for (const auto& [a, b] : {std::pair{line_low, line_high}, std::pair{flat_low, line_high},
                                 std::pair{line_low, flat_high}}) {
        const T slope_change = b.slope - a.slope;
        if (slope_change == T(0)) continue;
        const T knot = (a.intercept - b.intercept) / slope_change;
        if (knot > distinct(j) && knot < distinct(j + 1))
          keep_if_better({a.intercept, a.slope, slope_change, knot, a.sse + b.sse});
      }
    }
  }
  return best;
}

template <typename T>
Status fit_four_line_branch(const DirectionSamples<T>& d, bool is_positive,
                            typename friction::FourLine<T>::Branch& branch, T& rms) {
  if (d.distinct_speeds() < kFourLineMinDistinctSpeeds) {
    return Status::error(StatusCode::kInvalidInput, EHCTL_BRANCH_FIELD(is_positive, "v"),
                         "needs samples at >= 4 distinct speeds in this direction");
  }
  const HingeFit<T> hinge = fit_hinge(d);
  if (!std::isfinite(hinge.sse)) {
    return Status::error(StatusCode::kInvalidInput, EHCTL_BRANCH_FIELD(is_positive, "v"),
                         "no knot gives a well-posed line fit (speeds too clustered)");
  }
  branch.f_zero = hinge.c0;
  branch.v_min = hinge.knot;
  branch.f_min = hinge.c0 + hinge.c1 * hinge.knot;
  branch.v_max = d.speed.back();
  branch.f_max = branch.f_min + (hinge.c1 + hinge.c2) * (branch.v_max - hinge.knot);
  rms = std::sqrt(hinge.sse / static_cast<T>(d.size()));
  return branch.validate(is_positive);
}

}  // namespace internal

/// Fit both directions; see the file comment. `v` [m/s or rad/s], `f` [N or N·m], n rows.
template <typename T>
FourLineFit<T> fit_four_line(const T* v, const T* f, std::size_t n) {
  FourLineFit<T> out;
  internal::DirectionSamples<T> positive, negative;
  out.status = internal::split_by_direction(v, f, n, positive, negative);
  if (!out.status) return out;
  out.status = internal::fit_four_line_branch(positive, true, out.params.positive,
                                              out.rms_residual_positive);
  if (!out.status) return out;
  out.status = internal::fit_four_line_branch(negative, false, out.params.negative,
                                              out.rms_residual_negative);
  return out;
}

}  // namespace ehctl::identification
