#pragma once
/// @file
/// What the certified defuzzifier needs to know about a membership function, computed
/// once at setup:
///
///  - `kinks`: the points where the function is not smooth (trimf / trapmf corners,
///    the middle and ends of smf / zmf / pimf, gauss2mf's centres, gbellmf's centre,
///    dsigmf's zero). Between two kinks it is C⁴.
///  - `peaks`: its interior extrema (gaussmf / gbellmf centre, the extremum of dsigmf /
///    psigmf). Between consecutive kinks and peaks it is monotone.
///  - `derivative[n]`, n = 0…4: bounds on |μ⁽ⁿ⁾(x)| over every smooth piece.
///
/// The bounds are the exact maxima of the standard shapes, rounded up: the Gaussian
/// e^(−t²/2) has |d⁰…⁴| <= 1, e^(−1/2), 1, 1.3802, 3 (the Hermite functions' maxima);
/// the logistic 1/(1 + e^(−t)) has 1, 1/4, 0.096226, 1/8, 0.12769; smf / zmf are
/// quadratics. Products (gauss2mf, psigmf, pimf) use Leibniz's rule, dsigmf the sum.
/// gbellmf's first-derivative bound is its closed-form maximum, the higher ones a
/// proven enclosure of Faà di Bruno's formula (bell_unit); when its exponent 2b is
/// below 4 and not a whole number a derivative is unbounded at the centre, and
/// `certified == false` says that no bound is proven for integrals over it.

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>

#include "ehctl/control/fuzzy/term.hpp"

namespace ehctl::control::fuzzy {

template <typename T>
struct TermBounds {
 private:
  using Wide = std::conditional_t<(sizeof(T) < sizeof(double)), double, T>;

 public:
  static constexpr std::size_t kMaxKinks = 6;
  static constexpr std::size_t kMaxPeaks = 2;
  std::array<T, 5> derivative{};
  std::array<T, kMaxKinks> kinks{};
  std::size_t kink_count = 0;
  std::array<T, kMaxPeaks> peaks{};
  std::size_t peak_count = 0;
  bool certified = true;

  /// |(f·g)⁽ⁿ⁾| <= Σ C(n,k)|f⁽ᵏ⁾||g⁽ⁿ⁻ᵏ⁾|.
  static std::array<T, 5> product(const std::array<T, 5>& f, const std::array<T, 5>& g) {
    static constexpr T kBinomial[5][5] = {
        {1, 0, 0, 0, 0}, {1, 1, 0, 0, 0}, {1, 2, 1, 0, 0}, {1, 3, 3, 1, 0}, {1, 4, 6, 4, 1}};
    std::array<T, 5> out{};
    for (std::size_t n = 0; n < 5; ++n)
      for (std::size_t k = 0; k <= n; ++k) out[n] += kBinomial[n][k] * f[k] * g[n - k];
    return out;
  }

  static TermBounds of(const Term<T>& term) {
    TermBounds b;
    const auto p = [&](std::size_t i) { return term.parameter(i); };
    switch (term.shape()) {
      case TermShape::kTriangle:
      case TermShape::kTrapezoid:
        b.derivative = {T(1), term.rise_gain() > term.fall_gain() ? term.rise_gain() : term.fall_gain(),
                        T(0), T(0), T(0)};
        b.add_kink(term.a());
        b.add_kink(term.b());
        b.add_kink(term.c());
        b.add_kink(term.d());
        break;
      case TermShape::kLinearS:
      case TermShape::kLinearZ:
        b.derivative = {T(1), p(1) > p(0) ? T(1) / (p(1) - p(0)) : T(0), T(0), T(0), T(0)};
        b.add_kink(p(0));
        b.add_kink(p(1));
        break;
      case TermShape::kGaussian:
        b.derivative = gaussian(p(0));
        b.add_peak(p(1));
        break;
      case TermShape::kGaussian2:
        b.derivative = product(gaussian(p(0)), gaussian(p(2)));
        b.add_kink(p(1));
        b.add_kink(p(3));
        break;
      case TermShape::kBell:
        b.derivative = bell(p(0), p(1), b.certified);
        b.add_kink(p(2));
        b.add_peak(p(2));
        break;
      case TermShape::kSigmoid:
        b.derivative = logistic(p(0));
        break;
      case TermShape::kSigmoidDifference: {
        const auto f = logistic(p(0));
        const auto g = logistic(p(2));
        for (std::size_t n = 0; n < 5; ++n) b.derivative[n] = f[n] + g[n];
        b.derivative[0] = T(1);
        if (p(0) != p(2)) b.add_kink((p(0) * p(1) - p(2) * p(3)) / (p(0) - p(2)));
        b.find_peaks(term);
        break;
      }
      case TermShape::kSigmoidProduct:
        b.derivative = product(logistic(p(0)), logistic(p(2)));
        b.find_peaks(term);
        break;
      case TermShape::kS:
      case TermShape::kZ:
        b.derivative = quadratic(p(0), p(1));
        b.add_kink(p(0));
        b.add_kink((p(0) + p(1)) / T(2));
        b.add_kink(p(1));
        break;
      case TermShape::kPi:
        b.derivative = product(quadratic(p(0), p(1)), quadratic(p(2), p(3)));
        b.add_kink(p(0));
        b.add_kink((p(0) + p(1)) / T(2));
        b.add_kink(p(1));
        b.add_kink(p(2));
        b.add_kink((p(2) + p(3)) / T(2));
        b.add_kink(p(3));
        break;
    }
    return b;
  }

  /// The same bounds on [u, v] only, tighter in the tails of gaussmf, gauss2mf and the
  /// sigmoids (where the aggregate is tiny and global bounds would force tiny panels):
  ///  - e^(−t²/2)·Heₙ(t) decreases for t >= 3 (beyond the last root of Heₙ₊₁, 2.86),
  ///    so over |t| >= t₀ >= 3 each |dⁿ| is at most its value at t₀;
  ///  - for |t| >= 4 every logistic derivative of order 1…4 is a series
  ///    Σ ±kⁿe^(−k|t|) <= 1.33·e^(−|t|) (the terms decrease fast for |t| >= 4).
  std::array<T, 5> local(const Term<T>& term, T u, T v) const {
    const auto p = [&](std::size_t i) { return term.parameter(i); };
    switch (term.shape()) {
      case TermShape::kGaussian: return gaussian_tail(p(0), p(1), u, v, derivative);
      case TermShape::kGaussian2: {
        const std::array<T, 5> one = {T(1), T(0), T(0), T(0), T(0)};
        const std::array<T, 5> l = v <= p(1) ? gaussian_tail(p(0), p(1), u, v, gaussian<T>(p(0)))
                                             : (u >= p(1) ? one : gaussian<T>(p(0)));
        const std::array<T, 5> r = u >= p(3) ? gaussian_tail(p(2), p(3), u, v, gaussian<T>(p(2)))
                                             : (v <= p(3) ? one : gaussian<T>(p(2)));
        return product(l, r);
      }
      case TermShape::kSigmoid: return logistic_tail(p(0), p(1), u, v);
      case TermShape::kSigmoidDifference: {
        auto f = logistic_tail(p(0), p(1), u, v);
        const auto g = logistic_tail(p(2), p(3), u, v);
        for (std::size_t n = 1; n < 5; ++n) f[n] += g[n];
        return f;
      }
      case TermShape::kSigmoidProduct:
        return product(logistic_tail(p(0), p(1), u, v), logistic_tail(p(2), p(3), u, v));
      default: return derivative;
    }
  }

 private:
  // The per-step helpers (local() and what it calls) compute in T, so a float engine's
  // step stays in single precision (an FPU without double); for double they are the
  // same operations as before. In float, e^(−t²/2) or e^(−t) can underflow to 0 while
  // the scaled bound is not negligible: the global bound then, still an upper bound.
  static constexpr bool kNarrow = sizeof(T) < sizeof(double);
  static T distance(T c, T u, T v) { return c < u ? u - c : (c > v ? c - v : T(0)); }
  static std::array<T, 5> gaussian_tail(T sigma, T c, T u, T v, const std::array<T, 5>& global) {
    const T is = T(1) / std::fabs(sigma);
    const T t = distance(c, u, v) * is;
    if (t < T(3)) return global;
    const T g = std::exp(-t * t / T(2)) * T(1.0001);
    if (kNarrow && !(g >= std::numeric_limits<T>::min())) return global;
    const T h[5] = {T(1), t, t * t - T(1), t * t * t - T(3) * t, t * t * t * t - T(6) * t * t + T(3)};
    std::array<T, 5> out{};
    T s = T(1);
    for (std::size_t n = 0; n < 5; ++n, s *= is) out[n] = std::fabs(h[n]) * g * s;
    return out;
  }
  static std::array<T, 5> logistic_tail(T slope, T c, T u, T v) {
    const T a = std::fabs(slope);
    const T t = a * distance(c, u, v);
    if (t < T(4)) return logistic<T>(slope);
    const T e = T(1.33) * std::exp(-t);
    if (kNarrow && !(e >= std::numeric_limits<T>::min())) return logistic<T>(slope);
    return {T(1), e * a, e * a * a, e * a * a * a, e * a * a * a * a};
  }

  void add_kink(T x) {
    if (kink_count < kMaxKinks) kinks[kink_count++] = x;
  }
  void add_peak(T x) {
    if (peak_count < kMaxPeaks) peaks[peak_count++] = x;
  }

  // W: the precision they are computed in, Wide at setup, T on the step path (the
  // constants' margins, >= 1e-5 relative, cover float's rounding).
  template <typename W>
  static std::array<T, 5> scaled(const W (&unit)[5], W inverse_width) {
    std::array<T, 5> out{};
    W s = 1;
    for (std::size_t n = 0; n < 5; ++n, s *= inverse_width) out[n] = T(unit[n] * s);
    return out;
  }
  template <typename W = Wide>
  static std::array<T, 5> gaussian(T sigma) {
    static constexpr W kUnit[5] = {W(1.0), W(0.60654), W(1.0001), W(1.3802), W(3.0001)};
    return scaled<W>(kUnit, W(1) / std::fabs(W(sigma)));
  }
  template <typename W = Wide>
  static std::array<T, 5> logistic(T slope) {
    static constexpr W kUnit[5] = {W(1.0), W(0.25001), W(0.096226), W(0.12501), W(0.12769)};
    return scaled<W>(kUnit, std::fabs(W(slope)));
  }
  static std::array<T, 5> quadratic(T a, T b) {
    if (!(b > a)) return {T(1), T(0), T(0), T(0), T(0)};
    const Wide w = Wide(b) - Wide(a);
    return {T(1), T(2 / w), T(4 / (w * w)), T(0), T(0)};
  }
  // gbellmf: μ(x) = f(|x − c|/|a|), f(t) = 1/(1 + t^q), q = 2b, t > 0 (setup only).
  //  - n = 1, closed form: |f'| = q·t^(q−1)/(1 + t^q)² peaks where t^q = (q − 1)/(q + 1),
  //    at (q + 1)²/(4q)·((q − 1)/(q + 1))^(1 − 1/q) (q > 1); 1, at t → 0, for q = 1;
  //    unbounded at the centre for q < 1.
  //  - n = 2…4, an enclosure: by Faà di Bruno (u = t^q, g(u) = 1/(1 + u) with
  //    |g⁽ᵐ⁾| = m!/(1 + u)^(m+1), u⁽ᵏ⁾ = P_k·u/t^k, P_k = q(q − 1)…(q − k + 1)) f⁽ⁿ⁾ is a
  //    sum of terms ±C·m!·ΠP_k·φ(t), φ = t^(qm − n)/(1 + t^q)^(m+1) (unbounded at
  //    t -> 0 when qm < n and ΠP_k != 0), enclosed cell by cell (bell_unit). The terms
  //    cancel strongly (for 2b = 10 their magnitudes add up to ~30 times |f⁽⁴⁾|), so
  //    the enclosure keeps their signs. Relative margin 1e-6 for rounding and float.
  // An unbounded order (2b not whole and below it) keeps a sampled value, flagged
  // by `certified == false`, so that panels are still sized sensibly.
  static std::array<T, 5> bell(T width, T slope, bool& certified) {
    const std::array<double, 5> unit = bell_unit(double(slope));
    std::array<T, 5> out{};
    certified = true;
    const double s = 1 / std::fabs(double(width));
    double scale = 1;
    for (std::size_t n = 0; n < 5; ++n, scale *= s) {
      double d = unit[n];
      if (!std::isfinite(d)) {
        certified = false;
        d = bell_sampled(2 * double(slope), n);
      }
      out[n] = T(d * scale * (1 + 1e-6));
    }
    return out;
  }

 public:
  /// The bounds on |f⁽ⁿ⁾|, n = 0…4, of f(t) = 1/(1 + |t|^(2b)) (gbellmf with a = 1,
  /// c = 0) over t != 0; +inf where that derivative is unbounded near t = 0.
  static std::array<double, 5> bell_unit(double b) {
    const double q = 2 * b;
    std::array<double, 5> out{1, 0, 0, 0, 0};
    const double inf = std::numeric_limits<double>::infinity();
    if (q > 1)
      out[1] = (q + 1) * (q + 1) / (4 * q) * std::pow((q - 1) / (q + 1), 1 - 1 / q);
    else
      out[1] = q == 1 ? 1 : inf;
    // Faà di Bruno's terms of f⁽ⁿ⁾: coefficient C, m, and the orders k of u⁽ᵏ⁾.
    struct FdbTerm { int n, c, m, k[4]; };
    static constexpr FdbTerm kTerms[] = {
        {2, 1, 2, {1, 1, 0, 0}}, {2, 1, 1, {2, 0, 0, 0}},
        {3, 1, 3, {1, 1, 1, 0}}, {3, 3, 2, {1, 2, 0, 0}}, {3, 1, 1, {3, 0, 0, 0}},
        {4, 1, 4, {1, 1, 1, 1}}, {4, 6, 3, {1, 1, 2, 0}}, {4, 3, 2, {2, 2, 0, 0}},
        {4, 4, 2, {1, 3, 0, 0}}, {4, 1, 1, {4, 0, 0, 0}}};
    const auto falling = [q](int k) {
      double p = 1;
      for (int i = 0; i < k; ++i) p *= q - i;
      return p;
    };
    // Each term is C·(−1)^m·m!·ΠP_k·u^α/(1 + u)^β, α = m − n/q, β = m + 1.
    struct Signed { int n; double factor, alpha, beta; };
    Signed terms[10];
    int count = 0;
    for (const FdbTerm& term : kTerms) {
      double factor = term.m % 2 ? -term.c : term.c;
      for (int i = 2; i <= term.m; ++i) factor *= i;
      for (int i = 0; i < term.m; ++i) factor *= falling(term.k[i]);
      if (factor == 0) continue;
      const double alpha = term.m - term.n / q;
      if (alpha < 0) out[term.n] = inf;  // t^(qm−n) unbounded as t -> 0
      terms[count++] = {term.n, factor, alpha, double(term.m + 1)};
    }
    // Cells: u₀ = e^(−30), u_{c+1} = u_c·e^(0.01), up to u ≈ e^30 (pow only: no other
    // double routine is linked into a float image for this).
    constexpr double kFirst = 9.3576229688401746e-14;  // e^(−30)
    constexpr double kRatio = 1.0100501670841679;      // e^(0.01)
    constexpr int kCells = 6000;
    const auto value = [](const Signed& t, double u) {
      double d = 1 + u, p = d;
      for (int i = 1; i < int(t.beta); ++i) p *= d;
      return std::fabs(t.factor) * std::pow(u, t.alpha) / p;
    };
    double body[5] = {0, 0, 0, 0, 0};
    double previous[10];
    for (int i = 0; i < count; ++i) previous[i] = value(terms[i], kFirst);
    double u0 = kFirst;
    for (int c = 0; c < kCells; ++c) {
      const double u1 = u0 * kRatio;
      double lo[5] = {0, 0, 0, 0, 0}, hi[5] = {0, 0, 0, 0, 0};
      // On [u₀, u₁] a term is monotone (its ln is concave in ln u, peak at
      // u = α/(β − α)), so it lies between its values at the ends, or up to its peak
      // value on the peak's cell; f⁽ⁿ⁾ lies in the sum of those ranges.
      for (int i = 0; i < count; ++i) {
        const Signed& t = terms[i];
        const double v1 = value(t, u1);
        double small = std::fmin(previous[i], v1), large = std::fmax(previous[i], v1);
        const double peak = t.alpha > 0 ? t.alpha / (t.beta - t.alpha) : 0;
        if (peak > u0 && peak < u1) large = value(t, peak);
        previous[i] = v1;
        // Rounding of pow (a few ulps) is covered by the final margin.
        if (t.factor > 0) lo[t.n] += small, hi[t.n] += large;
        else lo[t.n] -= large, hi[t.n] -= small;
      }
      for (int n = 2; n < 5; ++n)
        body[n] = std::fmax(body[n], std::fmax(std::fabs(lo[n]), std::fabs(hi[n])));
      u0 = u1;
    }
    // Tails: below kFirst every term is at most its value there (α >= 0,
    // (1 + u)^(−β) <= 1); above the last cell at most |C·m!·ΠP|·u^(−1−n/q).
    for (int i = 0; i < count; ++i) {
      const Signed& t = terms[i];
      if (!std::isinf(out[t.n]))
        out[t.n] += std::fabs(t.factor) * (std::pow(kFirst, t.alpha) + std::pow(u0, -(1 + t.n / q)));
    }
    for (int n = 2; n < 5; ++n)
      if (!std::isinf(out[n])) out[n] = std::fmax(out[n], body[n]);
    return out;
  }

 private:
  // A sampled maximum of |f⁽ⁿ⁾| (Faà di Bruno on 6000 points of t ∈ [1e-6, 1e6]),
  // times 1.5: only for an order that has no bound (it grows without one near t = 0).
  static double bell_sampled(double q, std::size_t order) {
    double best = 0;
    for (int i = 0; i <= 6000; ++i) {
      const double t = std::pow(10.0, -6.0 + 12.0 * i / 6000);
      const double u = std::pow(t, q);
      const double u1 = q * u / t;
      const double u2 = q * (q - 1) * u / (t * t);
      const double u3 = q * (q - 1) * (q - 2) * u / (t * t * t);
      const double u4 = q * (q - 1) * (q - 2) * (q - 3) * u / (t * t * t * t);
      const double r = 1 / (1 + u);
      const double g1 = -r * r, g2 = 2 * r * r * r, g3 = -6 * r * r * r * r, g4 = 24 * r * r * r * r * r;
      const double d[5] = {r, g1 * u1, g2 * u1 * u1 + g1 * u2, g3 * u1 * u1 * u1 + 3 * g2 * u1 * u2 + g1 * u3,
                           g4 * u1 * u1 * u1 * u1 + 6 * g3 * u1 * u1 * u2 +
                               g2 * (3 * u2 * u2 + 4 * u1 * u3) + g1 * u4};
      if (std::isfinite(d[order]) && std::fabs(d[order]) > best) best = std::fabs(d[order]);
    }
    return best * 1.5;
  }

  // dsigmf / psigmf: the extrema, where the derivative changes sign, located on a grid
  // over the sigmoids' transition zones and refined by bisection (setup only).
  void find_peaks(const Term<T>& term) {
    const Wide a1 = std::fabs(Wide(term.parameter(0))), a2 = std::fabs(Wide(term.parameter(2)));
    const Wide c1 = term.parameter(1), c2 = term.parameter(3);
    const Wide reach = 40 / (a1 < a2 ? (a2 > 0 ? a2 : 1) : (a1 > 0 ? a1 : 1));
    const Wide lo = (c1 < c2 ? c1 : c2) - reach, hi = (c1 > c2 ? c1 : c2) + reach;
    const auto slope = [&](Wide x) {
      const Wide h = (hi - lo) * 1e-7;
      return Wide(term.membership(T(x + h))) - Wide(term.membership(T(x - h)));
    };
    const int n = 4096;
    Wide x0 = lo, s0 = slope(lo);
    for (int i = 1; i <= n && peak_count < kMaxPeaks; ++i) {
      const Wide x1 = lo + (hi - lo) * i / n, s1 = slope(x1);
      if ((s0 > 0 && s1 < 0) || (s0 < 0 && s1 > 0)) {
        Wide l = x0, r = x1;
        for (int k = 0; k < 80; ++k) {
          const Wide m = (l + r) / 2;
          ((slope(m) > 0) == (s0 > 0) ? l : r) = m;
        }
        add_peak(T((l + r) / 2));
      }
      x0 = x1;
      s0 = s1;
    }
  }
};

}  // namespace ehctl::control::fuzzy
