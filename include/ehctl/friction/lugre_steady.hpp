#pragma once
/// @file
/// Steady-state LuGre friction (paper B eq. 6): the force LuGre settles to at a
/// constant velocity, `F_ss(v) = sgn(v)·g(v) + σ2·v`, with the branch of sgn(v) and
/// the same `LugreParams` as the dynamic model (σ0, σ1 unused). F_ss(0) = 0.

#include "ehctl/core/math.hpp"
#include "ehctl/friction/friction_model.hpp"
#include "ehctl/friction/lugre.hpp"
#include "ehctl/friction/static_friction_model.hpp"

namespace ehctl::friction {

template <typename T>
class LugreSteady : public StaticFrictionModel<T, LugreParams<T>> {
  using Base = StaticFrictionModel<T, LugreParams<T>>;
  using Base::params_;

 public:
  using typename Base::Params;
  using typename Base::State;

  explicit LugreSteady(const Params& params = Params{}) : Base(params) {}

  T force(const State& /*state*/, T v) const {
    if (v > T(0)) return params_.positive.g(v) + params_.positive.sigma2 * v;
    if (v < T(0)) return -params_.negative.g(v) + params_.negative.sigma2 * v;
    return T(0);
  }

  T breakaway_force(T direction) const {
    return direction >= T(0) ? params_.positive.f_s : params_.negative.f_s;
  }
};

using LugreSteadyd = LugreSteady<double>;
using LugreSteadyf = LugreSteady<float>;

}  // namespace ehctl::friction
