#pragma once
/// @file
/// Coulomb + viscous friction, separate branches for v > 0 and v < 0:
/// `F(v) = sgn(v)·f_c + f_v·v`, with (f_c, f_v) of the branch of sgn(v); F(0) = 0.

#include "ehctl/core/math.hpp"
#include "ehctl/core/fields.hpp"
#include "ehctl/core/status.hpp"
#include "ehctl/friction/friction_model.hpp"
#include "ehctl/friction/static_friction_model.hpp"

namespace ehctl::friction {

template <typename T>
struct CoulombViscousBranch {
  T f_c =
      T(163.152);  ///< Coulomb level [N or N·m], magnitude >= 0 (default: paper B Table 2, v > 0)
  T f_v = T(175.202);  ///< viscous coefficient [N·s/m or N·m·s/rad], >= 0 (paper B σ2, v > 0)

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    EHCTL_FIELD(v, self, f_c, "Coulomb friction", "N or N*m", "paper B Table 2 (F_c)");
    EHCTL_FIELD(v, self, f_v, "viscous coefficient", "N*s/m or N*m*s/rad", "paper B Table 2 (sigma2)");
  }

  /// @param is_positive names the fields "positive.*" or "negative.*"
  Status validate(bool is_positive = true) const {
    EHCTL_RETURN_IF_ERROR(check::non_negative(f_c, EHCTL_BRANCH_FIELD(is_positive, "f_c")));
    return check::non_negative(f_v, EHCTL_BRANCH_FIELD(is_positive, "f_v"));
  }
};

template <typename T>
struct CoulombViscousParams {
  CoulombViscousBranch<T> positive{};                        ///< used for v > 0
  CoulombViscousBranch<T> negative{T(194.730), T(145.923)};  ///< used for v < 0 (paper B Table 2)

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    visit_branches(self, v);
  }

  Status validate() const { return validate_branches(*this); }
};

template <typename T>
class CoulombViscous : public StaticFrictionModel<T, CoulombViscousParams<T>> {
  using Base = StaticFrictionModel<T, CoulombViscousParams<T>>;
  using Base::params_;

 public:
  using typename Base::Params;
  using typename Base::State;
  using Branch = CoulombViscousBranch<T>;

  explicit CoulombViscous(const Params& params = Params{}) : Base(params) {}

  T force(const State& /*state*/, T v) const {
    const Branch& b = v >= T(0) ? params_.positive : params_.negative;
    return sgn(v) * b.f_c + b.f_v * v;
  }

  T breakaway_force(T direction) const {
    return direction >= T(0) ? params_.positive.f_c : params_.negative.f_c;
  }
};

using CoulombViscousd = CoulombViscous<double>;
using CoulombViscousf = CoulombViscous<float>;

}  // namespace ehctl::friction
