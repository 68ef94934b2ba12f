#pragma once
/// @file
/// Exact centroid of a Mamdani aggregate: the max of clipped (or scaled) trapezoids.
///
/// Each implied consequent is a trapezoid `y_i(x)` of height h_i with corners
/// `a_i <= p_i <= q_i <= d_i` (min implication: `p = a + h·(b − a)`,
/// `q = d − h·(d − c)`; product implication: `p = b`, `q = c`, edges scaled by h).
/// The aggregate `μ(x) = max_i y_i(x)` is piecewise linear, so its centroid
///
///   x* = ∫ x·μ(x) dx / ∫ μ(x) dx   over the output universe [lo, hi]
///
/// is computed exactly (to rounding), with no sampling:
///  1. the corners of every trapezoid, clamped to [lo, hi], cut the universe into
///     elementary intervals on which every `y_i` is linear;
///  2. on such an interval the maximum of lines is convex; if one line is highest at
///     both ends it is highest throughout. Otherwise the line highest at the left (A)
///     and at the right (B) cross at t_c; if no line rises above them there, the
///     envelope is A then B, else the interval is split at t_c around the higher line
///     and each half is treated the same way (each split finds a new envelope
///     piece, so it ends after at most n − 1 splits);
///  3. every linear piece from (x0, y0) to (x1, y1) adds exactly
///     `∫μ = w·(y0 + y1)/2` and `∫x·μ = w·(x0·(2y0 + y1) + x1·(y0 + 2y1))/6`, w = x1 − x0.
/// x is taken relative to the middle of the universe so that a universe far from 0
/// (e.g. 300…3000 N) does not cost digits in float.
///
/// fuzzylite samples the aggregate at 100 points instead: error up to ~1e-3 of the
/// universe, and a 100-point loop per evaluation.
///
/// @code
///   using namespace ehctl::control::fuzzy;
///   const std::array<ImpliedTerm<double>, 1> shapes{
///       ImpliedTerm<double>::make(Termd::triangle(0, 1, 2), 0.5, Implication::kMinimum)};
///   const auto c = exact_centroid<double, 1>(shapes.data(), 1, 0.0, 2.0);  // c.value == 1
/// @endcode

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "ehctl/control/fuzzy/norms.hpp"
#include "ehctl/control/fuzzy/term.hpp"

namespace ehctl::control::fuzzy {

/// A consequent term after implication with firing strength `height` in [0, 1]:
/// `y(x) = (x − a)·rise_gain` on [a, p), `height` on [p, q], `(d − x)·fall_gain` on (q, d].
template <typename T>
struct ImpliedTerm {
  T a = T(0);
  T p = T(0);
  T q = T(0);
  T d = T(0);
  T height = T(0);
  T rise_gain = T(0);
  T fall_gain = T(0);

  static ImpliedTerm make(const Term<T>& term, T height, Implication implication) {
    ImpliedTerm s;
    s.a = term.a();
    s.d = term.d();
    s.height = height;
    if (implication == Implication::kProduct) {
      s.p = term.b();
      s.q = term.c();
      s.rise_gain = height * term.rise_gain();
      s.fall_gain = height * term.fall_gain();
    } else {
      s.p = term.a() + height * (term.b() - term.a());
      s.q = term.d() - height * (term.d() - term.c());
      s.rise_gain = term.rise_gain();
      s.fall_gain = term.fall_gain();
    }
    return s;
  }

  T value(T x) const {
    if (x < a || x > d) return T(0);
    if (x < p) return (x - a) * rise_gain;
    if (x <= q) return height;
    return (d - x) * fall_gain;
  }
};

template <typename T>
struct CentroidResult {
  T value = std::numeric_limits<T>::quiet_NaN();  ///< x*; NaN when area == 0
  T area = T(0);                                  ///< ∫μ dx over the universe
};

namespace internal {

// ∫ over one linear piece, accumulated as 2·area and 6·moment (divisions at the end).
template <typename T>
inline void integrate_piece(T u0, T u1, T y0, T y1, T& area2, T& moment6) {
  const T w = u1 - u0;
  area2 += w * (y0 + y1);
  moment6 += w * (u0 * (y0 + y0 + y1) + u1 * (y0 + y1 + y1));
}

}  // namespace internal

/// Exact centroid over [lo, hi] of `max_i shapes[i](x)`, `count <= MaxShapes`.
template <typename T, std::size_t MaxShapes>
CentroidResult<T> exact_centroid(const ImpliedTerm<T>* shapes, std::size_t count, T lo, T hi) {
  CentroidResult<T> result;
  if (count == 0 || count > MaxShapes || !(lo < hi)) return result;
  const T center = (lo + hi) / T(2);

  std::array<T, 4 * MaxShapes + 2> xs;
  std::size_t n = 0;
  T max_height = T(0);
  xs[n++] = lo;
  for (std::size_t i = 0; i < count; ++i) {
    const ImpliedTerm<T>& s = shapes[i];
    const T corners[4] = {s.a, s.p, s.q, s.d};
    for (T v : corners) xs[n++] = v < lo ? lo : (v > hi ? hi : v);
    if (s.height > max_height) max_height = s.height;
  }
  xs[n++] = hi;
  // Insertion sort: corners come in order per shape, and the shapes of a partition are
  // usually in order along the universe, so the list is nearly sorted already.
  for (std::size_t i = 1; i < n; ++i) {
    const T v = xs[i];
    std::size_t j = i;
    for (; j > 0 && xs[j - 1] > v; --j) xs[j] = xs[j - 1];
    xs[j] = v;
  }
  // A line may beat the crossing of two others by rounding alone; ignoring such a
  // rise changes the area by O(eps), splitting on it would only cost time.
  const T tolerance = T(64) * std::numeric_limits<T>::epsilon() * max_height;

  T area2 = T(0);
  T moment6 = T(0);
  std::array<T, MaxShapes> y0;
  std::array<T, MaxShapes> y1;
  struct Span {
    T t_lo, t_hi;
    std::size_t left, right;  // highest line at t_lo, at t_hi
  };
  std::array<Span, 2 * MaxShapes + 2> stack;

  for (std::size_t k = 0; k + 1 < n; ++k) {
    const T x0 = xs[k];
    const T x1 = xs[k + 1];
    if (!(x1 > x0)) continue;
    const T mid = (x0 + x1) / T(2);
    std::size_t w0 = 0, w1 = 0;
    T l0 = T(-1), l1 = T(-1), r0 = T(-1), r1 = T(-1);  // below any value: i = 0 leads
    for (std::size_t i = 0; i < count; ++i) {
      const ImpliedTerm<T>& s = shapes[i];
      T v0, v1;
      if (mid <= s.a || mid >= s.d) {
        v0 = v1 = T(0);
      } else if (mid < s.p) {
        v0 = (x0 - s.a) * s.rise_gain;
        v1 = (x1 - s.a) * s.rise_gain;
      } else if (mid <= s.q) {
        v0 = v1 = s.height;
      } else {
        v0 = (s.d - x0) * s.fall_gain;
        v1 = (s.d - x1) * s.fall_gain;
      }
      y0[i] = v0;
      y1[i] = v1;
      // Highest at the left end, ties to the one that rises; mirror at the right end.
      // The leaders' values stay in registers (reading y0[w0] back would wait on the
      // store just made).
      if (v0 > l0 || (v0 == l0 && v1 > l1)) {
        w0 = i;
        l0 = v0;
        l1 = v1;
      }
      if (v1 > r1 || (v1 == r1 && v0 > r0)) {
        w1 = i;
        r0 = v0;
        r1 = v1;
      }
    }
    const T u0 = x0 - center;
    const T u1 = x1 - center;
    if (w0 == w1) {
      if (y0[w0] > T(0) || y1[w0] > T(0))
        internal::integrate_piece(u0, u1, y0[w0], y1[w0], area2, moment6);
      continue;
    }
    const T width = u1 - u0;
    std::size_t top = 0;
    stack[top++] = Span{T(0), T(1), w0, w1};
    std::size_t splits = 0;
    while (top > 0) {
      const Span span = stack[--top];
      const std::size_t A = span.left;
      const std::size_t B = span.right;
      const T a_lo = y0[A] + span.t_lo * (y1[A] - y0[A]);
      const T a_hi = y0[A] + span.t_hi * (y1[A] - y0[A]);
      const T b_lo = y0[B] + span.t_lo * (y1[B] - y0[B]);
      const T b_hi = y0[B] + span.t_hi * (y1[B] - y0[B]);
      const T gap_lo = a_lo - b_lo;  // >= 0
      const T gap_hi = b_hi - a_hi;  // >= 0
      const T ul = u0 + span.t_lo * width;
      const T uh = u0 + span.t_hi * width;
      if (!(gap_lo + gap_hi > T(0))) {  // the same line
        internal::integrate_piece(ul, uh, a_lo, a_hi, area2, moment6);
        continue;
      }
      const T t_c = span.t_lo + (span.t_hi - span.t_lo) * (gap_lo / (gap_lo + gap_hi));
      const T y_c = y0[A] + t_c * (y1[A] - y0[A]);
      std::size_t higher = count;
      T best = y_c + tolerance;
      for (std::size_t i = 0; i < count; ++i) {
        const T yi = y0[i] + t_c * (y1[i] - y0[i]);
        if (yi > best) {
          best = yi;
          higher = i;
        }
      }
      if (higher == count || top + 2 > stack.size() || ++splits > 2 * MaxShapes) {
        const T uc = u0 + t_c * width;
        internal::integrate_piece(ul, uc, a_lo, y_c, area2, moment6);
        internal::integrate_piece(uc, uh, y_c, b_hi, area2, moment6);
        continue;
      }
      stack[top++] = Span{t_c, span.t_hi, higher, B};
      stack[top++] = Span{span.t_lo, t_c, A, higher};
    }
  }
  if (area2 > T(0)) {
    result.area = area2 / T(2);
    result.value = center + moment6 / (T(3) * area2);
  }
  return result;
}

}  // namespace ehctl::control::fuzzy
