#pragma once
/// @file
/// The interface every friction model in ehctl answers, so that any controller can
/// take any model as its compensator and any plant can carry any model as its
/// "true" friction.
///
/// A model `M` is a const object holding validated parameters; its state lives apart
/// (Drake style), so a run can be snapshotted and replayed:
///
/// | member                                   | meaning                                      |
/// |------------------------------------------|----------------------------------------------|
/// | `M::Scalar`, `M::Params`, `M::State`     | scalar type, parameters, internal state      |
/// | `State initial_state() const`            | the reset state (rest, no bristle deflection)|
/// | `Scalar force(const State&, Scalar v) const` | friction at velocity `v` with state `s` |
/// | `void step(State&, Scalar v, Scalar dt) const` | advance the state, `v` held over `dt` |
/// | `Scalar breakaway_force(Scalar direction) const` | largest static friction towards sgn(direction) |
/// | `const Params& params() const`, `Status status() const` | parameters and their validation |
///
/// Units are the caller's: force [N] with velocity [m/s] for a piston, or torque
/// [N·m] with angular velocity [rad/s] for a motor shaft. Friction opposes motion:
/// `force()` has the sign of `v` and is the force the surface exerts *against* it.
///
/// @code
///   ehctl::friction::Lugred model;            // paper B Table 2 defaults
///   auto state = model.initial_state();
///   for (double v : velocities) {
///     const double f = model.force(state, v);  // F(t_k) with z(t_k), v_k
///     model.step(state, v, 1e-3);              // z(t_k) -> z(t_k + 1 ms)
///   }
/// @endcode

#include <type_traits>
#include <utility>

#include "ehctl/core/fields.hpp"
#include "ehctl/core/status.hpp"

namespace ehctl::friction {

/// State of a static (memoryless) model.
struct NoState {};

/// Stribeck curve shape: `exp(-|v|/v_s)` (paper A's Tustin) or `exp(-(v/v_s)^2)`
/// (paper B's LuGre g(v)).
enum class StribeckShape { kExponential, kGaussian };

inline constexpr const char* kStribeckShapeNames[] = {"exponential", "gaussian"};
constexpr EnumNames enum_names(StribeckShape) { return {kStribeckShapeNames, 2}; }

/// The two direction branches of a friction parameter set, as field-list sections.
template <class Self, class Visitor>
void visit_branches(Self& self, Visitor& v) {
  v.section("positive", "used for v > 0", self.positive);
  v.section("negative", "used for v < 0 (magnitudes: the force is negative)", self.negative);
}

/// Both branches' validate(); the negative one's field names say so.
template <class P>
Status validate_branches(const P& p) {
  EHCTL_RETURN_IF_ERROR(p.positive.validate(true));
  return p.negative.validate(false);
}

namespace internal {
template <typename M, typename = void>
struct IsFrictionModel : std::false_type {};

template <typename M>
struct IsFrictionModel<
    M, std::void_t<typename M::Scalar, typename M::Params, typename M::State,
                   decltype(std::declval<const M&>().initial_state()),
                   decltype(std::declval<const M&>().force(
                       std::declval<const typename M::State&>(), typename M::Scalar{})),
                   decltype(std::declval<const M&>().step(std::declval<typename M::State&>(),
                                                          typename M::Scalar{},
                                                          typename M::Scalar{})),
                   decltype(std::declval<const M&>().breakaway_force(typename M::Scalar{})),
                   decltype(std::declval<const M&>().params()),
                   decltype(std::declval<const M&>().status())>>
    : std::is_same<decltype(std::declval<const M&>().force(
                       std::declval<const typename M::State&>(), typename M::Scalar{})),
                   typename M::Scalar> {};
}  // namespace internal

/// True when `M` answers the friction-model interface above.
template <typename M>
inline constexpr bool is_friction_model_v = internal::IsFrictionModel<M>::value;

}  // namespace ehctl::friction
