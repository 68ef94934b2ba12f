#pragma once
/// @file
/// The operating point a friction model may depend on besides velocity: where the
/// sliding part is (a ball screw's friction ripples with the nut position) and what
/// load presses the contacts together (a hydraulic seal's friction grows with the
/// pressure behind it). A model that uses it adds the overloads
/// `force(state, v, context)` and `step(state, v, dt, context)`; `force_in_context()`
/// and `step_in_context()` call those where they exist and the plain calls otherwise,
/// so a plant can pass its context to any model.
///
/// Units are the model's: position [m or rad], load in the unit its coefficients
/// expect (e.g. Pa for a pressure-loaded seal).

#include <type_traits>
#include <utility>

#include "ehctl/friction/friction_model.hpp"

namespace ehctl::friction {

template <typename T>
struct FrictionContext {
  T position = T(0);  ///< position of the sliding part [m or rad]
  T load = T(0);      ///< what loads the contacts (e.g. chamber pressure [Pa])
};

namespace internal {
template <typename M, typename = void>
struct TakesContext : std::false_type {};
template <typename M>
struct TakesContext<M, std::void_t<decltype(std::declval<const M&>().force(
                           std::declval<const typename M::State&>(), typename M::Scalar{},
                           std::declval<const FrictionContext<typename M::Scalar>&>()))>>
    : std::true_type {};

template <typename M, typename = void>
struct ReportsMemory : std::false_type {};
template <typename M>
struct ReportsMemory<M, std::void_t<decltype(std::declval<const M&>().memoryless())>>
    : std::true_type {};
}  // namespace internal

/// True when `M` reads a FrictionContext.
template <typename M>
inline constexpr bool takes_context_v = internal::TakesContext<M>::value;

template <typename M>
typename M::Scalar force_in_context(const M& model, const typename M::State& state,
                                    typename M::Scalar v,
                                    const FrictionContext<typename M::Scalar>& context) {
  if constexpr (takes_context_v<M>)
    return model.force(state, v, context);
  else
    return model.force(state, v);
}

template <typename M>
void step_in_context(const M& model, typename M::State& state, typename M::Scalar v,
                     typename M::Scalar dt, const FrictionContext<typename M::Scalar>& context) {
  if constexpr (takes_context_v<M>)
    model.step(state, v, dt, context);
  else
    model.step(state, v, dt);
}

/// True when the model has no internal state, so that a plant has to decide sticking
/// itself (Karnopp); a model chosen at run time answers `memoryless()`.
template <typename M>
bool memoryless(const M& model) {
  if constexpr (internal::ReportsMemory<M>::value)
    return model.memoryless();
  else
    return std::is_same<typename M::State, NoState>::value;
}

}  // namespace ehctl::friction
