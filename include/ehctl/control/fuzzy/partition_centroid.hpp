#pragma once
/// @file
/// Closed-form centroid of a Mamdani aggregate whose output terms form an ordered
/// partition: the engine's fast path for defuzzification (exact_centroid.hpp is the
/// general piecewise-linear algorithm it agrees with to rounding).

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "ehctl/control/fuzzy/exact_centroid.hpp"
#include "ehctl/control/fuzzy/norms.hpp"
#include "ehctl/control/fuzzy/term.hpp"

namespace ehctl::control::fuzzy {

/// The same exact centroid in closed form, for an output whose terms form an ordered
/// partition (checked by build(); evaluate() is the engine's fast path).
///
/// With the terms sorted by (a, d), suppose at most three consecutive ones are non-zero
/// at any x (`d_k <= a_k+3`). Inclusion–exclusion then writes the aggregate as
///
///   max_k y_k = Σ_k y_k − Σ_k min(y_k, y_k+1) − Σ_k min(y_k, y_k+2) + Σ_k min(y_k, y_k+1, y_k+2)
///
/// and each min is over the overlap [a_k+g, d_k] of its outer terms only. build()
/// checks that there the falling edge of the left one and the rising edge of the
/// right one are sloped, and that their "tent" `min(σ·(d_k − x), ρ·(x − a_k+g))` is
/// min(μ_k, μ_k+g) — and, for a triple, lies under μ_k+1 — by comparing it with 1
/// and with the other edges at its apex (every difference is piecewise linear with its
/// only kink there). With min implication every min above is then that tent clipped
/// at the least α involved: a trapezoid. With product implication (pairs only, and the
/// overlap must lie on the two edges: `b_k <= a_k+1`, `d_k <= c_k+1`) it is the tent of
/// the scaled ramps, clipped at min(α_k, α_k+1). So ∫μ and ∫x·μ are sums of trapezoid
/// integrals, one per term and one per overlap, from coefficients computed here once:
/// no breakpoints, no sort, no branches. With corners A <= P <= Q <= D and height h (x
/// relative to the middle of the universe, as in exact_centroid),
///
///   2·∫μ = h·((D − A) + (Q − P)),   6·∫x·μ = h·((D − A)(D + A + P) + (Q − P)(Q + P + D)).
///
/// A term at level 0, and an overlap with a silent term, contribute exactly 0. (The
/// next-but-one overlaps are what a partition of triangles with corners `c/3 ± 1/3`
/// computed in float has: an ulp wide.) Every term must lie in the universe.
template <typename T, std::size_t MaxTerms>
class PartitionCentroid {
  static_assert(MaxTerms >= 1 && MaxTerms <= 255, "term indices are stored as uint8");

 public:
  struct Overlap {  // [a, a + width]: where terms left and right (and middle) meet
    T a = T(0), width = T(0), sum = T(0), fall = T(0), rise = T(0), apex = T(0);
    // Min implication: 2∫ = h(a0 + h·a1), 6∫x = h(m0 + h(m1 + h·m2)).
    T a0 = T(0), a1 = T(0), m0 = T(0), m1 = T(0), m2 = T(0);
    std::uint8_t left = 0, right = 0, middle = 0;
  };

  /// Everything build() precomputes, as plain data: what a calibration computed on
  /// another machine holds (fuzzy/partition_engine.hpp).
  struct Tables {
    // Per term (by index, zero past the count): 2∫ = α(a0 + α·a1), 6∫x = α(m0 + α(m1 + α·m2)).
    std::array<T, MaxTerms> term_a0{}, term_a1{}, term_m0{}, term_m1{}, term_m2{};
    std::array<Overlap, MaxTerms> pair{};    // neighbours
    std::array<Overlap, MaxTerms> triple{};  // next-but-one, around a middle term
    std::size_t count = 0;
    std::size_t pair_count = 0;
    std::size_t triple_count = 0;
    T center = T(0);
    bool product = false;
    bool valid = false;
  };

  PartitionCentroid() = default;
  /// From tables another PartitionCentroid built (tables()): the same centroid, no
  /// setup (build() computes in double).
  explicit PartitionCentroid(const Tables& tables) : t_(tables) {}
  const Tables& tables() const { return t_; }

  /// Precompute for `terms[0..count)` over [lo, hi]; false (and valid() false) when the
  /// preconditions above do not hold.
  bool build(const Term<T>* terms, std::size_t count, T lo, T hi, Implication implication) {
    t_.valid = false;
    t_.count = 0;
    t_.pair_count = 0;
    t_.triple_count = 0;
    t_.term_a0.fill(T(0));
    t_.term_a1.fill(T(0));
    t_.term_m0.fill(T(0));
    t_.term_m1.fill(T(0));
    t_.term_m2.fill(T(0));
    if (count == 0 || count > MaxTerms || !(lo < hi)) return false;
    std::array<std::size_t, MaxTerms> order;
    for (std::size_t k = 0; k < count; ++k) order[k] = k;
    for (std::size_t i = 1; i < count; ++i)  // stable insertion sort by (a, d), setup only
      for (std::size_t j = i; j > 0; --j) {
        const Term<T>& l = terms[order[j - 1]];
        const Term<T>& r = terms[order[j]];
        if (!(r.a() < l.a() || (r.a() == l.a() && r.d() < l.d()))) break;
        const std::size_t t = order[j];
        order[j] = order[j - 1];
        order[j - 1] = t;
      }
    if (terms[order[0]].a() < lo || terms[order[count - 1]].d() > hi) return false;
    t_.center = (lo + hi) / T(2);
    t_.product = implication == Implication::kProduct;
    for (std::size_t s = 0; s < count; ++s) {
      if (s + 3 < count && !(terms[order[s]].d() <= terms[order[s + 3]].a())) return false;
      for (std::size_t gap = 1; gap <= 2 && s + gap < count; ++gap) {
        const Term<T>& l = terms[order[s]];
        const Term<T>& r = terms[order[s + gap]];
        if (!(l.d() > r.a())) continue;  // touching at most
        if (t_.product && gap == 2) return false;
        if (!(l.d() <= r.d() && l.d() > l.c() && r.b() > r.a())) return false;
        // (In Wide: a float overlap can be one ulp wide, its apex not representable.)
        const T fall = l.fall_gain();
        const T rise = r.rise_gain();
        const Wide share = Wide(fall) / (Wide(rise) + Wide(fall));  // apex along the overlap
        const Wide run = Wide(l.d()) - Wide(r.a());
        const Wide xs = Wide(r.a()) + run * share;
        const Wide ys = run * share * Wide(rise);
        if (t_.product) {
          if (!(l.b() <= r.a() && l.d() <= r.c())) return false;
        } else {
          // The tent is under l's falling and r's rising edge by construction.
          if (!(ys <= Wide(1) && under_rise(l, xs, ys) && under_fall(r, xs, ys))) return false;
          if (gap == 2) {
            const Term<T>& m = terms[order[s + 1]];
            if (!(m.a() <= r.a() && l.d() <= m.d() && under_rise(m, xs, ys) &&
                  under_fall(m, xs, ys)))
              return false;
          }
        }
        if (!(T(ys) > T(0))) return false;  // an apex that underflows
        Overlap& o = gap == 1 ? t_.pair[t_.pair_count++] : t_.triple[t_.triple_count++];
        o.left = static_cast<std::uint8_t>(order[s]);
        o.right = static_cast<std::uint8_t>(order[s + gap]);
        o.middle = static_cast<std::uint8_t>(order[s + 1]);
        const Wide oa = Wide(r.a()) - Wide(t_.center);
        const Wide od = Wide(l.d()) - Wide(t_.center);
        const Wide ow = od - oa;
        o.a = T(oa);
        o.width = T(ow);
        o.sum = T(od + oa);
        o.fall = fall;
        o.rise = rise;
        // Min implication: the ramps meet at the same place whatever the levels, so the
        // clipped tent is a polynomial in its level h = min(α…, apex): with t = h/apex
        // the plateau is [p, q] = [a + t·lr, d − t·rr], lr + rr = w, and the trapezoid
        // formulas above expand to 2∫ = h(a0 + h·a1), 6∫x = h(m0 + h(m1 + h·m2)).
        const Wide apex = ow * Wide(rise) * share;
        const Wide ia = Wide(1) / apex;
        const Wide lr = share * ow;
        const Wide rr = (Wide(1) - share) * ow;
        const Wide runs = lr + rr;
        const Wide s_ad = od + oa;
        o.apex = T(apex);
        o.a0 = T(2 * ow);
        o.a1 = T(-ia * runs);
        o.m0 = T(ow * (s_ad + oa) + ow * (oa + 2 * od));
        o.m1 = T(ia * (ow * lr + ow * (lr - rr) - runs * (oa + 2 * od)));
        o.m2 = T(-ia * ia * runs * (lr - rr));
        if (!t_.product && !(std::isfinite(o.a1) && std::isfinite(o.m1) && std::isfinite(o.m2)))
          return false;
      }
    }
    for (std::size_t k = 0; k < count; ++k) {
      // Corners p = p0 + α·p1, q = q0 + α·q1 (min: p = a + α(b − a), q = d − α(d − c);
      // product: p = b, q = c), so 2∫ and 6∫x are polynomials in α.
      const Term<T>& t = terms[k];
      const Wide a = Wide(t.a()) - Wide(t_.center);
      const Wide d = Wide(t.d()) - Wide(t_.center);
      const Wide w = d - a;
      const Wide sum = d + a;
      Wide p0, p1, q0, q1;
      if (t_.product) {
        p0 = Wide(t.b()) - Wide(t_.center);
        p1 = 0;
        q0 = Wide(t.c()) - Wide(t_.center);
        q1 = 0;
      } else {
        p0 = a;
        p1 = Wide(t.b()) - Wide(t.a());
        q0 = d;
        q1 = -(Wide(t.d()) - Wide(t.c()));
      }
      const Wide t0 = q0 - p0, t1 = q1 - p1, u0 = q0 + p0 + d, u1 = q1 + p1;
      t_.term_a0[k] = T(w + t0);
      t_.term_a1[k] = T(t1);
      t_.term_m0[k] = T(w * (sum + p0) + t0 * u0);
      t_.term_m1[k] = T(w * p1 + t0 * u1 + t1 * u0);
      t_.term_m2[k] = T(t1 * u1);
    }
    t_.count = count;
    t_.valid = true;
    return true;
  }

  bool valid() const { return t_.valid; }

  /// Centroid of max_k y_k(α_k) over the universe; `alpha[k]` is the level of term k,
  /// `alpha[0..MaxTerms)` readable, 0 past the term count.
  CentroidResult<T> evaluate(const T* alpha) const {
    CentroidResult<T> result;
    T area2 = T(0);
    T moment6 = T(0);
    // Every term, at level 0 or not: a fixed-length loop the compiler vectorises.
    for (std::size_t k = 0; k < MaxTerms; ++k) {
      const T h = alpha[k];
      area2 += h * (t_.term_a0[k] + h * t_.term_a1[k]);
      moment6 += h * (t_.term_m0[k] + h * (t_.term_m1[k] + h * t_.term_m2[k]));
    }
    if (t_.product) {
      // Scaled ramps (d − x)·α_l·fall and (x − a)·α_r·rise, crossing at the apex height
      // w·u·v/(u + v) (u, v the scaled slopes); clipped at min(α_l, α_r), which only
      // matters when the overlap reaches a plateau.
      for (std::size_t i = 0; i < t_.pair_count; ++i) {
        const Overlap& c = t_.pair[i];
        const T hl = alpha[c.left];
        const T hr = alpha[c.right];
        const T u = hl * c.fall;
        const T v = hr * c.rise;
        const T den = u + v;
        const T inv = den > T(0) ? T(1) / den : T(0);
        const T apex = c.width * u * (v * inv);
        T h = hl < hr ? hl : hr;
        h = apex < h ? apex : h;
        const T t = h < apex ? h / apex : T(1);  // apex == 0 gives h == 0: t unused
        const T p = c.a + t * c.width * (u * inv);
        const T q = c.a + c.width - t * c.width * (v * inv);
        const T top = q - p;
        area2 -= h * (c.width + top);
        moment6 -= h * (c.width * (c.sum + p) + top * (q + p + c.a + c.width));
      }
    } else {
      // Pairs: −tent(min(α_l, α_r)); next-but-one: −tent(min(α_l, α_r)) +
      // tent(min(α_l, α_m, α_r)), i.e. zero unless the middle term is the lowest.
      for (std::size_t i = 0; i < t_.pair_count; ++i) {
        const Overlap& c = t_.pair[i];
        const T hl = alpha[c.left];
        const T hr = alpha[c.right];
        T h = hl < hr ? hl : hr;
        h = c.apex < h ? c.apex : h;
        area2 -= h * (c.a0 + h * c.a1);
        moment6 -= h * (c.m0 + h * (c.m1 + h * c.m2));
      }
      for (std::size_t i = 0; i < t_.triple_count; ++i) {
        const Overlap& c = t_.triple[i];
        const T hl = alpha[c.left];
        const T hr = alpha[c.right];
        const T hm = alpha[c.middle];
        T h = hl < hr ? hl : hr;
        h = c.apex < h ? c.apex : h;
        const T g = hm < h ? hm : h;
        area2 -= h * (c.a0 + h * c.a1) - g * (c.a0 + g * c.a1);
        moment6 -= h * (c.m0 + h * (c.m1 + h * c.m2)) - g * (c.m0 + g * (c.m1 + g * c.m2));
      }
    }
    if (area2 > T(0)) {
      result.area = area2 / T(2);
      result.value = t_.center + moment6 / (T(3) * area2);
    }
    return result;
  }

 private:
  // Setup arithmetic in at least double, so float coefficients are correctly rounded.
  using Wide = std::conditional_t<(sizeof(T) < sizeof(double)), double, T>;

  // The tent (apex (xs, ys)) under the rising / falling edge of t over an overlap that
  // lies in t's support: the difference is piecewise linear, >= 0 at the overlap's
  // ends, with its only kink at xs. A vertical edge is μ = 1 over the support.
  static bool under_rise(const Term<T>& t, Wide xs, Wide ys) {
    return !(t.b() > t.a()) || ys <= (xs - Wide(t.a())) * Wide(t.rise_gain());
  }
  static bool under_fall(const Term<T>& t, Wide xs, Wide ys) {
    return !(t.d() > t.c()) || ys <= (Wide(t.d()) - xs) * Wide(t.fall_gain());
  }

  Tables t_{};
};

}  // namespace ehctl::control::fuzzy
