#pragma once
/// @file
/// Steady-state LuGre friction (paper B eq. 6): the force LuGre settles to at a
/// constant velocity, `F_ss(v) = sgn(v)·g(v) + σ2·v`, with the branch of sgn(v) and
/// the same `LugreParams` as the dynamic model (σ0, σ1 unused). F_ss(0) = 0.

#include "ehctl/core/math.hpp"
#include "ehctl/friction/friction_model.hpp"
#include "ehctl/friction/lugre.hpp"

namespace ehctl::friction {

template <typename T>
class LugreSteady {
 public:
  using Scalar = T;
  using Params = LugreParams<T>;
  using State = NoState;

  explicit LugreSteady(const Params& params = Params{})
      : params_(params), status_(params.validate()) {}

  const Params& params() const { return params_; }
  Status status() const { return status_; }
  State initial_state() const { return {}; }

  T force(const State& /*state*/, T v) const {
    if (v > T(0)) return params_.positive.g(v) + params_.positive.sigma2 * v;
    if (v < T(0)) return -params_.negative.g(v) + params_.negative.sigma2 * v;
    return T(0);
  }

  void step(State& /*state*/, T /*v*/, T /*dt*/) const {}

  T breakaway_force(T direction) const {
    return direction >= T(0) ? params_.positive.f_s : params_.negative.f_s;
  }

 private:
  Params params_;
  Status status_;
};

using LugreSteadyd = LugreSteady<double>;
using LugreSteadyf = LugreSteady<float>;

}  // namespace ehctl::friction
