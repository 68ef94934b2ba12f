#pragma once
/// @file
/// Paper A's four-line linearisation of Tustin friction (its Fig. 5).
///
/// Per direction, two straight lines in |v|, continuous at the minimum-friction point:
///   `0 < |v| <= v_min : |F| = f_zero + (f_min − f_zero)·|v|/v_min`
///   `|v| >  v_min     : |F| = f_min  + (f_max − f_min)·(|v| − v_min)/(v_max − v_min)`
/// (the second line is extrapolated beyond v_max); F has the sign of v, F(0) = 0.
/// Two directions × two lines = the four lines. Build one from Tustin parameters
/// (`from_tustin`), from two (intercept, slope) lines (`from_lines`), or fit it to
/// data (`ehctl/identification/four_line_fit.hpp`).

#include <cmath>

#include "ehctl/core/math.hpp"
#include "ehctl/core/fields.hpp"
#include "ehctl/core/status.hpp"
#include "ehctl/friction/friction_model.hpp"
#include "ehctl/friction/static_friction_model.hpp"
#include "ehctl/friction/tustin.hpp"

namespace ehctl::friction {

/// `|F| = intercept + slope·|v|`.
template <typename T>
struct Line {
  T intercept = T(0);  ///< [N or N·m]
  T slope = T(0);      ///< [N·s/m or N·m·s/rad]
  T at(T speed) const { return intercept + slope * speed; }
};

/// One direction: the points (0+, f_zero), (v_min, f_min), (v_max, f_max), all
/// magnitudes. Defaults: `from_tustin` of the exponential Tustin with paper B
/// Table 2 levels (F_c, F_s, v_s, σ2), up to 0.1 m/s (7 significant digits).
template <typename T>
struct FourLineBranch {
  T f_zero = T(456.037);   ///< friction at 0+ [N or N·m], >= 0
  T v_min = T(0.0408144);  ///< speed of minimum friction v_pm [m/s or rad/s], > 0
  T f_min = T(171.6273);   ///< friction at v_min [N or N·m], >= 0
  T v_max = T(0.1);        ///< speed of the last point v_pmax [m/s or rad/s], > v_min
  T f_max = T(180.6727);   ///< friction at v_max [N or N·m], >= 0

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    constexpr const char* kSource = "Tustin-derived, paper B Table 2";
    EHCTL_FIELD(v, self, f_zero, "friction at 0+ (= F_s)", "N or N*m", kSource);
    EHCTL_FIELD(v, self, v_min, "speed of minimum friction v_pm, > 0", "m/s or rad/s", kSource);
    EHCTL_FIELD(v, self, f_min, "friction at v_min", "N or N*m", kSource);
    EHCTL_FIELD(v, self, v_max, "speed of the last point v_pmax, > v_min", "m/s or rad/s",
                "chosen: 0.1 m/s");
    EHCTL_FIELD(v, self, f_max, "friction at v_max", "N or N*m", kSource);
  }

  Status validate(bool is_positive = true) const {
    EHCTL_RETURN_IF_ERROR(check::non_negative(f_zero, EHCTL_BRANCH_FIELD(is_positive, "f_zero")));
    EHCTL_RETURN_IF_ERROR(check::positive(v_min, EHCTL_BRANCH_FIELD(is_positive, "v_min")));
    EHCTL_RETURN_IF_ERROR(check::non_negative(f_min, EHCTL_BRANCH_FIELD(is_positive, "f_min")));
    EHCTL_RETURN_IF_ERROR(check::positive(v_max, EHCTL_BRANCH_FIELD(is_positive, "v_max")));
    if (!(v_max > v_min)) {
      return Status::error(StatusCode::kOrdering, EHCTL_BRANCH_FIELD(is_positive, "v_max"),
                           "must be > v_min");
    }
    return check::non_negative(f_max, EHCTL_BRANCH_FIELD(is_positive, "f_max"));
  }

  T magnitude(T speed) const {
    if (speed <= v_min) return f_zero + (f_min - f_zero) * (speed / v_min);
    return f_min + (f_max - f_min) * ((speed - v_min) / (v_max - v_min));
  }

  Line<T> low_line() const { return {f_zero, (f_min - f_zero) / v_min}; }
  Line<T> high_line() const {
    const T slope = (f_max - f_min) / (v_max - v_min);
    return {f_min - slope * v_min, slope};
  }
};

template <typename T>
struct FourLineParams {
  FourLineBranch<T> positive{};  ///< v > 0
  FourLineBranch<T> negative{T(372.657), T(0.0467356), T(202.9594), T(0.1),
                             T(209.3280)};  ///< v < 0

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    visit_branches(self, v);
  }

  Status validate() const { return validate_branches(*this); }
};

template <typename T>
class FourLine : public StaticFrictionModel<T, FourLineParams<T>> {
  using Base = StaticFrictionModel<T, FourLineParams<T>>;
  using Base::params_;

 public:
  using typename Base::Params;
  using typename Base::State;
  using Branch = FourLineBranch<T>;

  explicit FourLine(const Params& params = Params{}) : Base(params) {}

  T force(const State& /*state*/, T v) const {
    if (v > T(0)) return params_.positive.magnitude(v);
    if (v < T(0)) return -params_.negative.magnitude(-v);
    return T(0);
  }

  T breakaway_force(T direction) const {
    return direction >= T(0) ? params_.positive.f_zero : params_.negative.f_zero;
  }

  /// Speed of minimum friction of a Tustin branch on (0, v_max), or v_max/2 when the
  /// curve has no interior minimum there (f_v = 0: decreasing; large f_v: increasing).
  static T tustin_minimum_speed(const typename Tustin<T>::Branch& b, StribeckShape shape, T v_max) {
    const T delta = b.f_s - b.f_c;
    // d|F|/dv = f_v − delta·ds/dv; its root past the steepest descent is the minimum.
    auto slope = [&](T v) {
      if (shape == StribeckShape::kExponential) return b.f_v - delta / b.v_s * std::exp(-v / b.v_s);
      const T r = v / b.v_s;
      return b.f_v - delta * T(2) * v / (b.v_s * b.v_s) * std::exp(-r * r);
    };
    T lo = shape == StribeckShape::kGaussian ? b.v_s / std::sqrt(T(2)) : T(0);
    T hi = v_max;
    if (!(lo < hi) || !(slope(lo) < T(0)) || !(slope(hi) > T(0))) return v_max / T(2);
    for (int i = 0; i < 200 && hi - lo > T(1e-12) * v_max; ++i) {
      const T mid = (lo + hi) / T(2);
      (slope(mid) < T(0) ? lo : hi) = mid;
    }
    return (lo + hi) / T(2);
  }

  /// The linearisation of a Tustin model through its points at 0+, at the minimum and
  /// at `v_max_positive` / `v_max_negative` (speeds, > 0).
  static Params from_tustin(const typename Tustin<T>::Params& tustin, T v_max_positive,
                            T v_max_negative) {
    auto branch = [&](const typename Tustin<T>::Branch& b, T v_max) {
      Branch out;
      out.f_zero = b.f_s;  // |F(0+)| = f_c + (f_s − f_c)·1
      out.v_min = tustin_minimum_speed(b, tustin.shape, v_max);
      out.f_min = b.magnitude(out.v_min, tustin.shape);
      out.v_max = v_max;
      out.f_max = b.magnitude(v_max, tustin.shape);
      return out;
    };
    Params p;
    p.positive = branch(tustin.positive, v_max_positive);
    p.negative = branch(tustin.negative, v_max_negative);
    return p;
  }

  /// A branch from two lines `|F| = intercept + slope·|v|`: the break is where they
  /// cross, the last point is the high line at `v_max`. The lines must cross at a
  /// positive speed below v_max; `validate()` of the result tells if they do not.
  static Branch from_lines(const Line<T>& low, const Line<T>& high, T v_max) {
    Branch out;
    const T v_cross = (high.intercept - low.intercept) / (low.slope - high.slope);
    out.f_zero = low.intercept;
    out.v_min = v_cross;
    out.f_min = low.at(v_cross);
    out.v_max = v_max;
    out.f_max = high.at(v_max);
    return out;
  }
};

using FourLined = FourLine<double>;
using FourLinef = FourLine<float>;

}  // namespace ehctl::friction
