#pragma once
/// @file
/// One of two friction models, chosen when the object is built: lets a plant carry
/// either model as its true friction without a second plant type (e.g. the EHB's
/// pure Tustin for an ablation beside its richer default). Both models are held by
/// value and both states are kept, so nothing allocates; the calls go to the chosen
/// one, with the context where it takes one. `memoryless()` tells a plant whether
/// the chosen model needs its stick test.

#include "ehctl/core/status.hpp"
#include "ehctl/friction/friction_context.hpp"
#include "ehctl/friction/friction_model.hpp"

namespace ehctl::friction {

template <typename First, typename Second>
class EitherFriction {
  static_assert(is_friction_model_v<First> && is_friction_model_v<Second>,
                "EitherFriction needs two friction models");

 public:
  using Scalar = typename First::Scalar;
  using Context = FrictionContext<Scalar>;
  struct Params {
    bool use_second = false;
    typename First::Params first{};
    typename Second::Params second{};
    Status validate() const { return use_second ? second.validate() : first.validate(); }
  };
  struct State {
    typename First::State first{};
    typename Second::State second{};
  };

  explicit EitherFriction(const Params& params = Params{})
      : first_(params.first), second_(params.second), use_second_(params.use_second),
        params_(params) {}

  const Params& params() const { return params_; }
  Status status() const { return use_second_ ? second_.status() : first_.status(); }
  bool uses_second() const { return use_second_; }
  const First& first() const { return first_; }
  const Second& second() const { return second_; }
  bool memoryless() const {
    return use_second_ ? friction::memoryless(second_) : friction::memoryless(first_);
  }

  State initial_state() const { return {first_.initial_state(), second_.initial_state()}; }

  Scalar force(const State& s, Scalar v, const Context& c) const {
    return use_second_ ? force_in_context(second_, s.second, v, c)
                       : force_in_context(first_, s.first, v, c);
  }
  Scalar force(const State& s, Scalar v) const { return force(s, v, Context{}); }

  void step(State& s, Scalar v, Scalar dt, const Context& c) const {
    if (use_second_)
      step_in_context(second_, s.second, v, dt, c);
    else
      step_in_context(first_, s.first, v, dt, c);
  }
  void step(State& s, Scalar v, Scalar dt) const { step(s, v, dt, Context{}); }

  Scalar breakaway_force(Scalar direction) const {
    return use_second_ ? second_.breakaway_force(direction) : first_.breakaway_force(direction);
  }

 private:
  First first_;
  Second second_;
  bool use_second_;
  Params params_{};
};

}  // namespace ehctl::friction
