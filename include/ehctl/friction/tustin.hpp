#pragma once
/// @file
/// Tustin (static Stribeck) friction, separate branches for v > 0 and v < 0:
///
///   `F(v) = sgn(v)·[f_c + (f_s − f_c)·s(v)] + f_v·v`,
///   `s(v) = exp(−|v|/v_s)` (exponential, paper A) or `exp(−(v/v_s)²)` (Gaussian, paper B).
///
/// F(0) = 0: a static model cannot tell stiction from rest; a plant decides sticking
/// with `breakaway_force()` (= f_s of the branch).

#include "ehctl/core/math.hpp"
#include "ehctl/core/fields.hpp"
#include "ehctl/core/status.hpp"
#include "ehctl/friction/friction_model.hpp"
#include "ehctl/friction/static_friction_model.hpp"
#include "ehctl/friction/stribeck.hpp"

namespace ehctl::friction {

/// One direction's parameters; all magnitudes (the branch gives the sign).
/// Defaults: paper B Table 2, v > 0 (F_c, F_s, v_s, σ2).
template <typename T>
struct TustinBranch {
  T f_c = T(163.152);  ///< Coulomb level [N or N·m], >= 0
  T f_s = T(456.037);  ///< static (breakaway) level [N or N·m], >= f_c
  T v_s = T(0.00756);  ///< Stribeck velocity [m/s or rad/s], > 0
  T f_v = T(175.202);  ///< viscous coefficient [N·s/m or N·m·s/rad], >= 0

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    // The source of the values is the owner's (paper B Table 2 by default, the EHB
    // plant's in its parameter set): its section comment says it.
    EHCTL_FIELD(v, self, f_c, "Coulomb friction F_c", "N or N*m", "");
    EHCTL_FIELD(v, self, f_s, "static (breakaway) friction F_s, >= f_c", "N or N*m", "");
    EHCTL_FIELD(v, self, v_s, "Stribeck velocity, > 0", "m/s or rad/s", "");
    EHCTL_FIELD(v, self, f_v, "viscous coefficient sigma2", "N*s/m or N*m*s/rad", "");
  }

  Status validate(bool is_positive = true) const {
    EHCTL_RETURN_IF_ERROR(check::non_negative(f_c, EHCTL_BRANCH_FIELD(is_positive, "f_c")));
    EHCTL_RETURN_IF_ERROR(check::non_negative(f_s, EHCTL_BRANCH_FIELD(is_positive, "f_s")));
    if (f_s < f_c) {
      return Status::error(StatusCode::kOrdering, EHCTL_BRANCH_FIELD(is_positive, "f_s"),
                           "must be >= f_c (static friction below Coulomb friction)");
    }
    EHCTL_RETURN_IF_ERROR(check::positive(v_s, EHCTL_BRANCH_FIELD(is_positive, "v_s")));
    return check::non_negative(f_v, EHCTL_BRANCH_FIELD(is_positive, "f_v"));
  }

  /// Friction magnitude on this branch at speed |v|.
  T magnitude(T speed, StribeckShape shape) const {
    return f_c + (f_s - f_c) * stribeck_decay(speed, v_s, shape) + f_v * speed;
  }
};

template <typename T>
struct TustinParams {
  StribeckShape shape = StribeckShape::kExponential;
  TustinBranch<T> positive{};                                                ///< used for v > 0
  TustinBranch<T> negative{T(194.730), T(372.657), T(0.00966), T(145.923)};  ///< v < 0, Table 2

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    EHCTL_FIELD(v, self, shape, "Stribeck shape s(v): exponential exp(-|v|/v_s) (paper A) | "
                "gaussian exp(-(v/v_s)^2)", "-", "");
    visit_branches(self, v);
  }

  Status validate() const { return validate_branches(*this); }
};

template <typename T>
class Tustin : public StaticFrictionModel<T, TustinParams<T>> {
  using Base = StaticFrictionModel<T, TustinParams<T>>;
  using Base::params_;

 public:
  using typename Base::Params;
  using typename Base::State;
  using Branch = TustinBranch<T>;

  explicit Tustin(const Params& params = Params{}) : Base(params) {}

  T force(const State& /*state*/, T v) const {
    if (v > T(0)) return params_.positive.magnitude(v, params_.shape);
    if (v < T(0)) return -params_.negative.magnitude(-v, params_.shape);
    return T(0);
  }

  T breakaway_force(T direction) const {
    return direction >= T(0) ? params_.positive.f_s : params_.negative.f_s;
  }
};

using Tustind = Tustin<double>;
using Tustinf = Tustin<float>;

}  // namespace ehctl::friction
