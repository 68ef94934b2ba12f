#pragma once
/// @file
/// Defuzzification of any Mamdani aggregate, with a proven error bound.
///
/// The aggregate over the output universe [lo, hi] is
///
///   μ(x) = AGG_s IMP(h_s, μ_s(x))     IMP: min(h, μ) | h·μ     AGG: max | sum | probor
///
/// over the implied sets s (term μ_s fired at level h_s). exact_centroid.hpp handles
/// the piecewise-linear max-aggregated centroid in closed form; this file handles the
/// rest: curved terms, sum and probor aggregation, bisector, mom, som and lom.
///
/// Integration (centroid and bisector) cuts [lo, hi] at every term's kinks
/// (term_bounds.hpp), so that on each segment every μ_s is C⁴ with known derivative
/// bounds D_s⁽ⁿ⁾, and integrates each segment by panels [u, v] (w = v − u):
///  - on a panel each implied set is decided to be the constant h (μ_s − h >= m_s at
///    the three Simpson nodes, m_s = D_s⁽²⁾(w/2)²/8 the largest gap between a C²
///    function and its chord, so μ_s >= h throughout) or the curve (h − μ_s >= m_s),
///    and, for max, one set is the leader with the same margin over every other;
///    then μ is one C⁴ function there and Simpson's rule is within
///    w⁵·D⁽⁴⁾/2880 (x·μ: w⁵(X·D⁽⁴⁾ + 4D⁽³⁾)/2880, X = max |x − centre|), with D the
///    leader's bounds, their sum (sum) or Leibniz's rule on Π(1 − y) (probor);
///  - otherwise (a clip point or a crossing inside) μ is still Lipschitz with L the
///    largest (max) or summed first-derivative bound, and the midpoint rule is within
///    L·w²/4;
///  - a panel is halved until its bound is at most its share (w / (hi − lo)) of the
///    target, up to a fixed depth and panel budget.
/// The target for ∫μ and ∫x·μ is set from the requested tolerance on the output; the
/// bound on the output, (δM + |x* − centre|·δA)/(A − δA), is checked afterwards and the
/// integration repeated (at most three times) with a tighter target if it is larger.
/// The result carries that bound; `certified` is false when a term has no proven
/// derivative bound (gbellmf with 2b < 4 not whole) or the budget ran out first.
/// Rounding is not in the bound (it is ~1e-16 of the range in double).
///
/// Maximum-based methods (mom, som, lom) look for the maximum among the candidate
/// points where it can be: the universe's ends, every kink and peak, and every point
/// where μ_s = h_s (found by bisection on the monotone pieces). With max aggregation
/// this is exact (each implied set is unimodal or monotone between those points);
/// with sum or probor it is exact for piecewise-linear terms, `certified == false`
/// otherwise. The set of maximisers is the union of the plateaus between candidates
/// (μ at both ends and the middle within a few ulps of the maximum) and isolated
/// candidate points; som / lom are its ends, mom the mean over its plateaus (by
/// length) or, when it has none, of its points.
///
/// Everything is on the stack with capacities fixed by the template arguments; no
/// allocation, no exceptions.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "ehctl/control/fuzzy/norms.hpp"
#include "ehctl/control/fuzzy/term.hpp"
#include "ehctl/control/fuzzy/term_bounds.hpp"

namespace ehctl::control::fuzzy {

/// How the implied sets of the rules are combined (MATLAB's AggMethod).
enum class Aggregation : std::uint8_t { kMaximum, kSum, kProbabilisticSum };

/// MATLAB's DefuzzMethod; the last two are Sugeno's.
enum class Defuzzification : std::uint8_t {
  kCentroid,
  kBisector,
  kMeanOfMaximum,
  kSmallestOfMaximum,
  kLargestOfMaximum,
  kWeightedAverage,
  kWeightedSum,
};

/// One fired rule's consequent (or one term's aggregated level, for max).
template <typename T>
struct ImpliedSet {
  const Term<T>* term = nullptr;
  const TermBounds<T>* bounds = nullptr;
  T level = T(0);
};

template <typename T>
struct Defuzzified {
  T value = std::numeric_limits<T>::quiet_NaN();  ///< NaN when μ is 0 everywhere
  T area = T(0);                                  ///< ∫μ (centroid, bisector); max μ otherwise
  T error_bound = T(0);                           ///< |value − exact| <= error_bound
  bool certified = true;
};

template <typename T, std::size_t MaxSets>
class Defuzzifier {
 public:
  struct Problem {
    const ImpliedSet<T>* sets = nullptr;
    std::size_t count = 0;
    T lo = T(0);
    T hi = T(1);
    Implication implication = Implication::kMinimum;
    Aggregation aggregation = Aggregation::kMaximum;
    Defuzzification method = Defuzzification::kCentroid;
    T tolerance = T(1e-9);  ///< on the output, as a fraction of hi − lo
  };

  static Defuzzified<T> run(const Problem& pr) {
    Defuzzified<T> out;
    if (pr.count == 0 || pr.count > MaxSets || !(pr.lo < pr.hi)) return out;
    switch (pr.method) {
      case Defuzzification::kMeanOfMaximum:
      case Defuzzification::kSmallestOfMaximum:
      case Defuzzification::kLargestOfMaximum: return maximum(pr);
      case Defuzzification::kBisector: return integrate(pr, true);
      default: return integrate(pr, false);
    }
  }

  /// μ(x) of the aggregate.
  static T aggregate_at(const Problem& pr, T x) {
    T acc = T(0);
    for (std::size_t s = 0; s < pr.count; ++s)
      acc = combine(pr.aggregation, acc, implied(pr, pr.sets[s], pr.sets[s].term->membership(x)));
    return acc;
  }

 private:
  static constexpr std::size_t kMaxSegments = MaxSets * TermBounds<T>::kMaxKinks + 2;
  static constexpr std::size_t kMaxDepth = 48;
  static constexpr std::size_t kPanelBudget = 1u << 18;
  static constexpr std::size_t kInitialPanels = 1u << 14;

  static T implied(const Problem& pr, const ImpliedSet<T>& s, T mu) {
    return pr.implication == Implication::kProduct ? s.level * mu : (mu < s.level ? mu : s.level);
  }
  static T combine(Aggregation a, T acc, T y) {
    switch (a) {
      case Aggregation::kSum: return acc + y;
      case Aggregation::kProbabilisticSum: return acc + y - acc * y;
      default: return y > acc ? y : acc;
    }
  }

  // Sorted, de-duplicated cut points inside [lo, hi] (both included).
  static std::size_t cut_points(const Problem& pr, bool with_peaks, T* xs) {
    std::size_t n = 0;
    xs[n++] = pr.lo;
    xs[n++] = pr.hi;
    for (std::size_t s = 0; s < pr.count; ++s) {
      const TermBounds<T>& b = *pr.sets[s].bounds;
      for (std::size_t k = 0; k < b.kink_count; ++k)
        if (b.kinks[k] > pr.lo && b.kinks[k] < pr.hi) xs[n++] = b.kinks[k];
      if (with_peaks)
        for (std::size_t k = 0; k < b.peak_count; ++k)
          if (b.peaks[k] > pr.lo && b.peaks[k] < pr.hi) xs[n++] = b.peaks[k];
    }
    for (std::size_t i = 1; i < n; ++i) {
      const T v = xs[i];
      std::size_t j = i;
      for (; j > 0 && xs[j - 1] > v; --j) xs[j] = xs[j - 1];
      xs[j] = v;
    }
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (m == 0 || xs[i] > xs[m - 1]) xs[m++] = xs[i];
    return m;
  }

  struct Panel {
    T area = T(0), moment = T(0), area_bound = T(0), moment_bound = T(0);
  };

  // Integrate μ and (x − centre)·μ over [u, v] (inside one segment) as described above.
  static Panel panel(const Problem& pr, T u, T v, T centre) {
    const T w = v - u;
    const T m = (u + v) / T(2);
    const T nodes[3] = {u, m, v};
    const T margin_factor = (w / T(2)) * (w / T(2)) / T(8);
    std::array<std::array<T, 3>, MaxSets> y;
    std::array<std::array<T, 5>, MaxSets> d;
    bool smooth = true;
    T lipschitz = T(0);
    for (std::size_t s = 0; s < pr.count; ++s) {
      const ImpliedSet<T>& set = pr.sets[s];
      const std::array<T, 5> db = set.bounds->local(*set.term, u, v);
      T mu[3];
      for (int k = 0; k < 3; ++k) mu[k] = set.term->membership(nodes[k]);
      if (pr.implication == Implication::kProduct) {
        for (int k = 0; k < 3; ++k) y[s][k] = set.level * mu[k];
        for (int n = 0; n < 5; ++n) d[s][n] = set.level * db[n];
      } else {
        const T margin = db[2] * margin_factor;
        bool above = true, below = true;
        for (int k = 0; k < 3; ++k) {
          above = above && mu[k] - set.level >= margin;
          below = below && set.level - mu[k] >= margin;
          y[s][k] = mu[k] < set.level ? mu[k] : set.level;
        }
        if (above) {
          d[s] = {set.level, T(0), T(0), T(0), T(0)};
        } else {
          d[s] = db;
          d[s][0] = set.level;
          smooth = smooth && below;
        }
      }
      const T l = d[s][1];
      lipschitz = pr.aggregation == Aggregation::kMaximum ? (l > lipschitz ? l : lipschitz) : lipschitz + l;
    }
    std::array<T, 5> da{};
    if (pr.aggregation == Aggregation::kMaximum) {
      std::size_t lead = 0;
      for (std::size_t s = 1; s < pr.count; ++s)
        if (y[s][1] > y[lead][1]) lead = s;
      for (std::size_t s = 0; s < pr.count && smooth; ++s) {
        if (s == lead) continue;
        const T margin = (d[lead][2] + d[s][2]) * margin_factor;
        for (int k = 0; k < 3; ++k) smooth = smooth && y[lead][k] - y[s][k] >= margin;
      }
      da = d[lead];
    } else if (pr.aggregation == Aggregation::kSum) {
      for (std::size_t s = 0; s < pr.count; ++s)
        for (int n = 0; n < 5; ++n) da[n] += d[s][n];
    } else {  // probor: 1 − Π(1 − y_s); |1 − y_s| <= 1
      std::array<T, 5> prod = {T(1), T(0), T(0), T(0), T(0)};
      for (std::size_t s = 0; s < pr.count; ++s) {
        std::array<T, 5> f = d[s];
        f[0] = T(1);
        prod = TermBounds<T>::product(prod, f);
      }
      da = prod;
      da[0] = T(1);
      lipschitz = prod[1];
    }
    T agg[3];
    for (int k = 0; k < 3; ++k) {
      T acc = T(0);
      for (std::size_t s = 0; s < pr.count; ++s) acc = combine(pr.aggregation, acc, y[s][k]);
      agg[k] = acc;
    }
    const T x0 = u - centre, x1 = m - centre, x2 = v - centre;
    const T reach = std::fabs(x0) > std::fabs(x2) ? std::fabs(x0) : std::fabs(x2);
    Panel p;
    if (smooth) {
      p.area = w / T(6) * (agg[0] + T(4) * agg[1] + agg[2]);
      p.moment = w / T(6) * (x0 * agg[0] + T(4) * x1 * agg[1] + x2 * agg[2]);
      const T w5 = w * w * w * w * w / T(2880);
      p.area_bound = w5 * da[4];
      p.moment_bound = w5 * (reach * da[4] + T(4) * da[3]);
    } else {
      T top = T(0);
      for (std::size_t s = 0; s < pr.count; ++s)
        top = pr.aggregation == Aggregation::kMaximum ? (d[s][0] > top ? d[s][0] : top) : top + d[s][0];
      if (pr.aggregation == Aggregation::kProbabilisticSum) top = T(1);
      p.area = w * agg[1];
      p.moment = w * x1 * agg[1];
      p.area_bound = lipschitz * w * w / T(4);
      p.moment_bound = (reach * lipschitz + top) * w * w / T(4);
    }
    return p;
  }

  struct Totals {
    T area = T(0), moment = T(0), area_bound = T(0), moment_bound = T(0);
    bool exhausted = false;
  };

  // Integrate over [lo, hi] with per-unit-width targets; if `stop_area` is finite,
  // stop at the panel where the running area reaches it and return its position.
  static Totals integrate_all(const Problem& pr, T area_rate, T moment_rate, T stop_area,
                              T* stop_x) {
    Totals t;
    std::array<T, kMaxSegments> xs;
    const std::size_t n = cut_points(pr, false, xs.data());
    const T centre = (pr.lo + pr.hi) / T(2);
    T d4 = T(0);
    for (std::size_t s = 0; s < pr.count; ++s) d4 += pr.sets[s].bounds->derivative[4];
    std::size_t budget = kPanelBudget;
    struct Item {
      T u, v;
      std::size_t depth;
    };
    std::array<Item, kMaxDepth + 2> stack;
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const T len = xs[k + 1] - xs[k];
      std::size_t panels = 1;
      if (d4 > T(0) && area_rate > T(0)) {
        const T w0 = std::pow(T(2880) * area_rate / d4, T(0.25));
        const T want = std::ceil(len / w0);
        panels = want >= T(kInitialPanels) ? kInitialPanels : (want < T(1) ? 1 : std::size_t(want));
      }
      for (std::size_t q = 0; q < panels; ++q) {
        const T a = xs[k] + len * T(q) / T(panels);
        const T b = q + 1 == panels ? xs[k + 1] : xs[k] + len * T(q + 1) / T(panels);
        std::size_t top = 0;
        stack[top++] = Item{a, b, 0};
        while (top > 0) {
          const Item it = stack[--top];
          const Panel p = panel(pr, it.u, it.v, centre);
          const T w = it.v - it.u;
          const bool fine = p.area_bound <= area_rate * w && p.moment_bound <= moment_rate * w;
          if (!fine && it.depth < kMaxDepth && budget > 0 && top + 2 <= stack.size()) {
            --budget;
            const T mid = (it.u + it.v) / T(2);
            stack[top++] = Item{mid, it.v, it.depth + 1};  // right first: left is done first
            stack[top++] = Item{it.u, mid, it.depth + 1};
            continue;
          }
          if (!fine) t.exhausted = true;
          if (stop_x != nullptr && t.area + p.area >= stop_area) {
            // Inside this panel: μ is taken as the parabola through its three nodes
            // (the one Simpson's rule integrates), so the part up to u + s is a cubic.
            const T y0 = aggregate_at(pr, it.u), ym = aggregate_at(pr, (it.u + it.v) / T(2));
            const T y1 = aggregate_at(pr, it.v);
            const T c1 = -T(3) * y0 + T(4) * ym - y1, c2 = T(2) * (y0 - T(2) * ym + y1);
            const T need = stop_area - t.area;
            T l = T(0), r = w;
            for (int i = 0; i < 200; ++i) {
              const T s = (l + r) / T(2);
              if (!(s > l && s < r)) break;
              const T f = s / w;
              const T part = s * (y0 + f * (c1 / T(2) + f * c2 / T(3)));
              (part < need ? l : r) = s;
            }
            *stop_x = it.u + (l + r) / T(2);
            t.area_bound += p.area_bound;
            return t;
          }
          t.area += p.area;
          t.moment += p.moment;
          t.area_bound += p.area_bound;
          t.moment_bound += p.moment_bound;
        }
      }
    }
    return t;
  }

  static bool all_certified(const Problem& pr) {
    for (std::size_t s = 0; s < pr.count; ++s)
      if (!pr.sets[s].bounds->certified) return false;
    return true;
  }

  static Defuzzified<T> integrate(const Problem& pr, bool bisector) {
    Defuzzified<T> out;
    const T range = pr.hi - pr.lo;
    const T centre = (pr.lo + pr.hi) / T(2);
    const T target = pr.tolerance * range;
    T top = T(0);
    for (std::size_t s = 0; s < pr.count; ++s) top = pr.sets[s].level > top ? pr.sets[s].level : top;
    // First guess: the aggregate covers at least 1 % of the universe at its height.
    T rate = pr.tolerance * top * T(0.01);
    for (int pass = 0; pass < 4; ++pass) {
      const Totals t = integrate_all(pr, rate, rate * range / T(2), T(0), nullptr);
      if (!(t.area > t.area_bound) || !(t.area > T(0))) {
        if (!(t.area > T(0))) return out;
        rate *= T(0.01);
        continue;
      }
      T value, bound;
      if (bisector) {
        // The half-area point: its error is the area error over μ there (at least
        // the smaller of μ's values at the two ends of the panel found).
        T x = centre;
        const Totals h = integrate_all(pr, rate, rate * range / T(2), t.area / T(2), &x);
        const T mu = aggregate_at(pr, x);
        value = x;
        bound = mu > T(0) ? (h.area_bound + t.area_bound) / mu : range;
        out.certified = !t.exhausted && !h.exhausted && mu > T(0);
      } else {
        value = centre + t.moment / t.area;
        bound = (t.moment_bound + std::fabs(value - centre) * t.area_bound) / (t.area - t.area_bound);
        out.certified = !t.exhausted;
      }
      out.value = value;
      out.area = t.area;
      out.error_bound = bound;
      if (bound <= target || pass == 3) break;
      const T shrink = target / bound * T(0.5);
      rate *= shrink > T(1e-6) ? shrink : T(1e-6);
    }
    out.certified = out.certified && out.error_bound <= target && all_certified(pr);
    return out;
  }

  static Defuzzified<T> maximum(const Problem& pr) {
    Defuzzified<T> out;
    std::array<T, kMaxSegments + MaxSets * (2 * TermBounds<T>::kMaxPeaks + 4)> xs;
    std::size_t n = cut_points(pr, true, xs.data());
    // Monotone pieces: between consecutive cut points (kinks and peaks) each μ_s is
    // monotone, so μ_s = h has at most one root per piece per set.
    const std::size_t pieces = n;
    if (pr.implication == Implication::kMinimum) {
      for (std::size_t s = 0; s < pr.count; ++s) {
        const ImpliedSet<T>& set = pr.sets[s];
        for (std::size_t k = 0; k + 1 < pieces && n < xs.size(); ++k) {
          T l = xs[k], r = xs[k + 1];
          const T fl = set.term->membership(l) - set.level;
          const T fr = set.term->membership(r) - set.level;
          if (!((fl < T(0) && fr > T(0)) || (fl > T(0) && fr < T(0)))) continue;
          for (int i = 0; i < 200; ++i) {
            const T m = (l + r) / T(2);
            if (!(m > l && m < r)) break;
            ((set.term->membership(m) - set.level < T(0)) == (fl < T(0)) ? l : r) = m;
          }
          // Both ends of the bracket: the plateau μ >= h starts at one of them.
          xs[n++] = l;
          if (n < xs.size()) xs[n++] = r;
        }
      }
      for (std::size_t i = 1; i < n; ++i) {
        const T v = xs[i];
        std::size_t j = i;
        for (; j > 0 && xs[j - 1] > v; --j) xs[j] = xs[j - 1];
        xs[j] = v;
      }
    }
    std::array<T, xs.size()> ys;
    T best = T(0);
    for (std::size_t i = 0; i < n; ++i) {
      ys[i] = aggregate_at(pr, xs[i]);
      best = ys[i] > best ? ys[i] : best;
    }
    if (!(best > T(0))) return out;
    const T tie = T(16) * std::numeric_limits<T>::epsilon() * (best > T(1) ? best : T(1));
    T lo = std::numeric_limits<T>::infinity(), hi = -lo;
    T length = T(0), weighted = T(0), points = T(0), point_sum = T(0);
    for (std::size_t i = 0; i < n; ++i) {
      if (ys[i] < best - tie) continue;
      lo = xs[i] < lo ? xs[i] : lo;
      hi = xs[i] > hi ? xs[i] : hi;
      points += T(1);
      point_sum += xs[i];
      if (i + 1 < n && ys[i + 1] >= best - tie &&
          aggregate_at(pr, (xs[i] + xs[i + 1]) / T(2)) >= best - tie) {
        const T len = xs[i + 1] - xs[i];
        length += len;
        weighted += len * (xs[i] + xs[i + 1]) / T(2);
      }
    }
    out.area = best;
    switch (pr.method) {
      case Defuzzification::kSmallestOfMaximum: out.value = lo; break;
      case Defuzzification::kLargestOfMaximum: out.value = hi; break;
      default: out.value = length > T(0) ? weighted / length : point_sum / points; break;
    }
    // A clip point is known to the bisection's last interval, a few ulps.
    out.error_bound = T(4) * std::numeric_limits<T>::epsilon() * (pr.hi - pr.lo);
    bool linear = true;
    for (std::size_t s = 0; s < pr.count; ++s) linear = linear && pr.sets[s].term->piecewise_linear();
    out.certified = pr.aggregation == Aggregation::kMaximum || linear;
    return out;
  }
};

}  // namespace ehctl::control::fuzzy
