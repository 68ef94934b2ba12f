#pragma once
/// @file
/// What the static (memoryless) friction models share: validated parameters, no
/// state, nothing to step. A model derives from it and adds `force()` and
/// `breakaway_force()`; the friction-model interface (friction_model.hpp) is then
/// complete.

#include "ehctl/core/status.hpp"
#include "ehctl/friction/friction_model.hpp"

namespace ehctl::friction {

/// @tparam P parameters with `Status validate() const`
template <typename T, typename P>
class StaticFrictionModel {
 public:
  using Scalar = T;
  using Params = P;
  using State = NoState;

  const Params& params() const { return params_; }
  Status status() const { return status_; }
  State initial_state() const { return {}; }
  void step(State& /*state*/, T /*v*/, T /*dt*/) const {}

 protected:
  explicit StaticFrictionModel(const Params& params)
      : params_(params), status_(params.validate()) {}

  Params params_;
  Status status_;
};

}  // namespace ehctl::friction
