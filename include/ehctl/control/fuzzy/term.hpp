#pragma once
/// @file
/// Membership functions (terms) of a fuzzy variable: every function MATLAB's Fuzzy Logic
/// Toolbox documents, with MATLAB's parameter order.
///
///   trimf [a b c], trapmf [a b c d]     piecewise linear (below)
///   linsmf [a b], linzmf [a b]          ramp up / down from a to b
///   gaussmf [σ c]                       exp(−(x − c)²/(2σ²))
///   gauss2mf [σ1 c1 σ2 c2]              left Gaussian below c1, right one above c2, 1 between
///   gbellmf [a b c]                     1/(1 + |(x − c)/a|^(2b))
///   sigmf [a c]                         1/(1 + exp(−a(x − c)))
///   dsigmf [a1 c1 a2 c2]                |sigmf(a1, c1) − sigmf(a2, c2)|
///   psigmf [a1 c1 a2 c2]                sigmf(a1, c1) · sigmf(a2, c2)
///   smf [a b], zmf [a b]                quadratic S / Z spline from a to b (a step at
///                                       (a + b)/2 when a >= b)
///   pimf [a b c d]                      smf(a, b) · zmf(c, d)
///
/// The triangle and trapezoid are stored as the trapezoid `a <= b <= c <= d` (a
/// triangle has `b == c`):
///
///   μ(x) = 0                 for x < a or x > d
///        = (x − a)/(b − a)   for a <= x < b      (rising edge)
///        = 1                 for b <= x <= c     (plateau)
///        = (d − x)/(d − c)   for c < x <= d      (falling edge)
///
/// A vertical edge (`a == b` or `c == d`, a "shoulder") has μ = 1 at the corner, as
/// MATLAB's trimf/trapmf. The inverse edge widths are computed once by the factory
/// so that membership() is branch-free with no division (fuzzylite divides on every
/// call).
///
/// @code
///   const auto ps = ehctl::control::fuzzy::Term<float>::triangle(0.f, 1.f / 3, 2.f / 3);
///   const float mu = ps.membership(0.25f);  // 0.75
/// @endcode

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "ehctl/core/status.hpp"

namespace ehctl::control::fuzzy {

enum class TermShape : std::uint8_t {
  kTriangle,
  kTrapezoid,
  kLinearS,
  kLinearZ,
  kGaussian,
  kGaussian2,
  kBell,
  kSigmoid,
  kSigmoidDifference,
  kSigmoidProduct,
  kS,
  kZ,
  kPi,
};

/// MATLAB's name of a shape ("trimf", "gaussmf", ...).
constexpr const char* matlab_name(TermShape shape) {
  switch (shape) {
    case TermShape::kTriangle: return "trimf";
    case TermShape::kTrapezoid: return "trapmf";
    case TermShape::kLinearS: return "linsmf";
    case TermShape::kLinearZ: return "linzmf";
    case TermShape::kGaussian: return "gaussmf";
    case TermShape::kGaussian2: return "gauss2mf";
    case TermShape::kBell: return "gbellmf";
    case TermShape::kSigmoid: return "sigmf";
    case TermShape::kSigmoidDifference: return "dsigmf";
    case TermShape::kSigmoidProduct: return "psigmf";
    case TermShape::kS: return "smf";
    case TermShape::kZ: return "zmf";
    case TermShape::kPi: return "pimf";
  }
  return "";
}

/// Number of MATLAB parameters of a shape.
constexpr std::size_t parameter_count(TermShape shape) {
  switch (shape) {
    case TermShape::kTriangle:
    case TermShape::kBell: return 3;
    case TermShape::kLinearS:
    case TermShape::kLinearZ:
    case TermShape::kGaussian:
    case TermShape::kSigmoid:
    case TermShape::kS:
    case TermShape::kZ: return 2;
    default: return 4;
  }
}

template <typename T>
class Term {
 public:
  using Scalar = T;

  /// An invalid term (a = d = 0); validate() rejects it. Exists so that fixed-capacity
  /// arrays of terms can be default-constructed.
  constexpr Term() = default;

  /// Triangle with feet a, c and peak b (MATLAB trimf [a b c]).
  static constexpr Term triangle(T a, T b, T c) { return Term(TermShape::kTriangle, a, b, b, c); }
  /// Trapezoid with feet a, d and plateau [b, c] (MATLAB trapmf [a b c d]).
  static constexpr Term trapezoid(T a, T b, T c, T d) { return Term(TermShape::kTrapezoid, a, b, c, d); }
  /// Any shape from its MATLAB parameters (`parameter_count(shape)` of them).
  static Term from_parameters(TermShape shape, const T* p) {
    if (shape == TermShape::kTriangle) return triangle(p[0], p[1], p[2]);
    if (shape == TermShape::kTrapezoid) return trapezoid(p[0], p[1], p[2], p[3]);
    Term t;
    t.shape_ = shape;
    for (std::size_t i = 0; i < parameter_count(shape); ++i) t.p_[i] = p[i];
    return t;
  }
  static Term gaussian(T sigma, T center) {
    const T p[2] = {sigma, center};
    return from_parameters(TermShape::kGaussian, p);
  }
  static Term bell(T width, T slope, T center) {
    const T p[3] = {width, slope, center};
    return from_parameters(TermShape::kBell, p);
  }
  static Term sigmoid(T slope, T center) {
    const T p[2] = {slope, center};
    return from_parameters(TermShape::kSigmoid, p);
  }

  TermShape shape() const { return shape_; }
  /// trimf and trapmf: the corners a() … d() below describe the term completely.
  bool piecewise_linear() const {
    return shape_ == TermShape::kTriangle || shape_ == TermShape::kTrapezoid;
  }
  /// MATLAB parameter i (i < parameter_count(shape())), as given to the factory.
  T parameter(std::size_t i) const {
    if (shape_ == TermShape::kTriangle) {
      const T v[3] = {a_, b_, d_};
      return i < 3 ? v[i] : T(0);
    }
    if (shape_ == TermShape::kTrapezoid) {
      const T v[4] = {a_, b_, c_, d_};
      return i < 4 ? v[i] : T(0);
    }
    return i < 4 ? p_[i] : T(0);
  }
  T a() const { return a_; }  ///< left foot
  T b() const { return b_; }  ///< left end of the plateau (triangle: the peak)
  T c() const { return c_; }  ///< right end of the plateau (triangle: the peak)
  T d() const { return d_; }  ///< right foot
  /// 1/(b − a), or 0 for a vertical rising edge (never used there).
  T rise_gain() const { return rise_gain_; }
  /// 1/(d − c), or 0 for a vertical falling edge.
  T fall_gain() const { return fall_gain_; }

  T membership(T x) const {
    if (!piecewise_linear()) return curved_membership(x);
    return linear_membership(x);
  }

  /// membership() of a trimf / trapmf (piecewise_linear() true), without the curved
  /// shapes' code: what the partition fast path calls, so that an image using only it
  /// links no exp / pow.
  T linear_membership(T x) const {
    // Branch-free (the same values as the case analysis above): both edges as lines,
    // a vertical edge as a step of height 1, then clip to [0, 1]. Inputs sweep across
    // the terms, so branches here would be mispredicted on almost every call.
    const T up = (x - a_) * rise_gain_ + (x >= a_ ? rise_step_ : T(0));
    const T down = (d_ - x) * fall_gain_ + (x <= d_ ? fall_step_ : T(0));
    const T m = up < down ? up : down;
    return m < T(0) ? T(0) : (m > T(1) ? T(1) : m);
  }

  /// Finite corners in order a <= b <= c <= d with a < d (a term of zero width has no
  /// area, so it could never be defuzzified).
  Status validate() const {
    if (!piecewise_linear()) return validate_curved();
    if (!(std::isfinite(a_) && std::isfinite(b_) && std::isfinite(c_) && std::isfinite(d_)))
      return Status::error(StatusCode::kNotFinite, "term", "corners must be finite");
    if (!(a_ <= b_ && b_ <= c_ && c_ <= d_))
      return Status::error(StatusCode::kOrdering, "term", "corners must satisfy a <= b <= c <= d");
    if (!(a_ < d_)) return Status::error(StatusCode::kOrdering, "term", "must have a < d");
    return Status::ok();
  }

 private:
  static T logistic(T slope, T center, T x) { return T(1) / (T(1) + std::exp(-slope * (x - center))); }
  // MATLAB smf: 0 below a, 2((x−a)/(b−a))² up to the middle, 1 − 2((x−b)/(b−a))², 1 above b.
  static T s_curve(T a, T b, T x) {
    if (!(a < b)) return x >= (a + b) / T(2) ? T(1) : T(0);
    if (x <= a) return T(0);
    if (x >= b) return T(1);
    const T w = b - a;
    if (x <= (a + b) / T(2)) {
      const T u = (x - a) / w;
      return T(2) * u * u;
    }
    const T u = (x - b) / w;
    return T(1) - T(2) * u * u;
  }
  static T z_curve(T a, T b, T x) {
    if (!(a < b)) return x <= (a + b) / T(2) ? T(1) : T(0);
    return T(1) - s_curve(a, b, x);
  }
  static T gauss(T sigma, T center, T x) {
    const T u = (x - center) / sigma;
    return std::exp(-u * u / T(2));
  }

  T curved_membership(T x) const {
    const T* p = p_.data();
    switch (shape_) {
      case TermShape::kLinearS:
        if (!(p[0] < p[1])) return x >= p[0] ? T(1) : T(0);
        return x <= p[0] ? T(0) : (x >= p[1] ? T(1) : (x - p[0]) / (p[1] - p[0]));
      case TermShape::kLinearZ:
        if (!(p[0] < p[1])) return x <= p[0] ? T(1) : T(0);
        return x <= p[0] ? T(1) : (x >= p[1] ? T(0) : (p[1] - x) / (p[1] - p[0]));
      case TermShape::kGaussian: return gauss(p[0], p[1], x);
      case TermShape::kGaussian2:
        return (x <= p[1] ? gauss(p[0], p[1], x) : T(1)) * (x >= p[3] ? gauss(p[2], p[3], x) : T(1));
      case TermShape::kBell: {
        const T u = std::fabs((x - p[2]) / p[0]);
        return T(1) / (T(1) + std::pow(u, T(2) * p[1]));
      }
      case TermShape::kSigmoid: return logistic(p[0], p[1], x);
      case TermShape::kSigmoidDifference:
        return std::fabs(logistic(p[0], p[1], x) - logistic(p[2], p[3], x));
      case TermShape::kSigmoidProduct: return logistic(p[0], p[1], x) * logistic(p[2], p[3], x);
      case TermShape::kS: return s_curve(p[0], p[1], x);
      case TermShape::kZ: return z_curve(p[0], p[1], x);
      case TermShape::kPi: return s_curve(p[0], p[1], x) * z_curve(p[2], p[3], x);
      default: return T(0);
    }
  }

  Status validate_curved() const {
    for (std::size_t i = 0; i < parameter_count(shape_); ++i)
      if (!std::isfinite(p_[i]))
        return Status::error(StatusCode::kNotFinite, "term", "parameters must be finite");
    switch (shape_) {
      case TermShape::kGaussian:
        if (!(p_[0] > T(0))) return Status::error(StatusCode::kNotPositive, "term", "gaussmf sigma must be > 0");
        break;
      case TermShape::kGaussian2:
        if (!(p_[0] > T(0) && p_[2] > T(0)))
          return Status::error(StatusCode::kNotPositive, "term", "gauss2mf sigmas must be > 0");
        break;
      case TermShape::kBell:
        if (!(p_[0] != T(0))) return Status::error(StatusCode::kNotPositive, "term", "gbellmf a must be non-zero");
        if (!(p_[1] > T(0))) return Status::error(StatusCode::kNotPositive, "term", "gbellmf b must be > 0");
        break;
      case TermShape::kLinearS:
      case TermShape::kLinearZ:
        if (!(p_[0] <= p_[1])) return Status::error(StatusCode::kOrdering, "term", "linsmf/linzmf need a <= b");
        break;
      default: break;
    }
    return Status::ok();
  }

  constexpr Term(TermShape shape, T a, T b, T c, T d)
      : shape_(shape),
        a_(a),
        b_(b),
        c_(c),
        d_(d),
        rise_gain_(b > a ? T(1) / (b - a) : T(0)),
        fall_gain_(d > c ? T(1) / (d - c) : T(0)),
        rise_step_(b > a ? T(0) : T(1)),
        fall_step_(d > c ? T(0) : T(1)) {}

  TermShape shape_ = TermShape::kTriangle;
  T a_ = T(0);
  T b_ = T(0);
  T c_ = T(0);
  T d_ = T(0);
  T rise_gain_ = T(0);
  T fall_gain_ = T(0);
  T rise_step_ = T(0);  // 1 for a vertical rising edge
  T fall_step_ = T(0);  // 1 for a vertical falling edge
  std::array<T, 4> p_{};  // MATLAB parameters of the shapes other than trimf / trapmf
};

using Termd = Term<double>;
using Termf = Term<float>;

}  // namespace ehctl::control::fuzzy
