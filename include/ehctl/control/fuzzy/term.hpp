#pragma once
/// @file
/// Membership functions (terms) of a fuzzy variable: triangle and trapezoid.
///
/// A term is stored as the trapezoid `a <= b <= c <= d` (a triangle has `b == c`):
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

#include <cmath>
#include <cstdint>

#include "ehctl/core/status.hpp"

namespace ehctl::control::fuzzy {

enum class TermShape : std::uint8_t { kTriangle, kTrapezoid };

template <typename T>
class Term {
 public:
  using Scalar = T;

  /// An invalid term (a = d = 0); validate() rejects it. Exists so that fixed-capacity
  /// arrays of terms can be default-constructed.
  constexpr Term() = default;

  /// Triangle with feet a, c and peak b (MATLAB trimf [a b c]).
  static Term triangle(T a, T b, T c) { return Term(TermShape::kTriangle, a, b, b, c); }
  /// Trapezoid with feet a, d and plateau [b, c] (MATLAB trapmf [a b c d]).
  static Term trapezoid(T a, T b, T c, T d) { return Term(TermShape::kTrapezoid, a, b, c, d); }

  TermShape shape() const { return shape_; }
  T a() const { return a_; }  ///< left foot
  T b() const { return b_; }  ///< left end of the plateau (triangle: the peak)
  T c() const { return c_; }  ///< right end of the plateau (triangle: the peak)
  T d() const { return d_; }  ///< right foot
  /// 1/(b − a), or 0 for a vertical rising edge (never used there).
  T rise_gain() const { return rise_gain_; }
  /// 1/(d − c), or 0 for a vertical falling edge.
  T fall_gain() const { return fall_gain_; }

  T membership(T x) const {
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
    if (!(std::isfinite(a_) && std::isfinite(b_) && std::isfinite(c_) && std::isfinite(d_)))
      return Status::error(StatusCode::kNotFinite, "term", "corners must be finite");
    if (!(a_ <= b_ && b_ <= c_ && c_ <= d_))
      return Status::error(StatusCode::kOrdering, "term", "corners must satisfy a <= b <= c <= d");
    if (!(a_ < d_)) return Status::error(StatusCode::kOrdering, "term", "must have a < d");
    return Status::ok();
  }

 private:
  Term(TermShape shape, T a, T b, T c, T d)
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
};

using Termd = Term<double>;
using Termf = Term<float>;

}  // namespace ehctl::control::fuzzy
