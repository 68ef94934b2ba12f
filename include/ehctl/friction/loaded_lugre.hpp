#pragma once
/// @file
/// LuGre friction whose sliding level depends on where the part is and what presses
/// it: the friction of a ball-screw actuator pushing a hydraulic piston.
///
///   `g(v, x, p) = f_c + c_load·p + a_r·sin(2π·x/L_r + φ_r) + (f_s − f_c)·exp(−(v/v_s)²)`
///   `dz/dt = v − σ0·|v|·z/g`,  `F = σ0·z + σ1·dz/dt + σ2·v`
///
/// with the LuGre branches of lugre.hpp (branch by sgn v, bristle force continuous
/// across a branch change), `p` = FrictionContext::load (>= 0 counts; a negative load
/// adds nothing), `x` = FrictionContext::position, `c_load` per branch. What it adds
/// to paper A's picture: pre-sliding (the bristle state: no velocity threshold, a
/// motion-history-dependent breakaway), friction that grows with the load (seal lips
/// pressed by the chamber pressure; a screw back-driven under load) and friction that
/// ripples with the nut's position (preload-torque variation of the screw). A static
/// curve of velocity, such as paper A's four lines, cannot represent the last two at
/// all and the first only in steady sliding.
///
/// Integration: z is advanced by the exact solution with v, x and p held over the step
/// (exponential_step), as in lugre.hpp. No allocation; `force()` and `step()` without
/// a context use x = 0, p = 0.

#include <cmath>

#include "ehctl/core/fields.hpp"
#include "ehctl/core/integrators.hpp"
#include "ehctl/core/math.hpp"
#include "ehctl/core/status.hpp"
#include "ehctl/friction/friction_context.hpp"
#include "ehctl/friction/lugre.hpp"

namespace ehctl::friction {

template <typename T>
struct LoadedLugreParams {
  LugreParams<T> lugre{};                   ///< levels at zero load, mid-ripple
  T load_coefficient_positive = T(0);       ///< c_load for v > 0 [force per load unit]
  T load_coefficient_negative = T(0);       ///< c_load for v < 0 [force per load unit]
  T ripple_amplitude = T(0);                ///< a_r [N or N·m], < f_c of both branches
  T ripple_period = T(1);                   ///< L_r [m or rad], > 0
  T ripple_phase = T(0);                    ///< φ_r [rad]

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.section("", "", self.lugre);
    EHCTL_FIELD_AS(v, self, load_coefficient_positive, "load.positive",
                   "friction added per unit load, v > 0", "force/load", "");
    EHCTL_FIELD_AS(v, self, load_coefficient_negative, "load.negative",
                   "friction added per unit load, v < 0", "force/load", "");
    EHCTL_FIELD_AS(v, self, ripple_amplitude, "ripple.amplitude",
                   "position ripple of the sliding level", "N or N*m", "");
    EHCTL_FIELD_AS(v, self, ripple_period, "ripple.period", "position ripple period",
                   "m or rad", "");
    EHCTL_FIELD_AS(v, self, ripple_phase, "ripple.phase", "position ripple phase", "rad", "");
  }

  Status validate() const {
    EHCTL_RETURN_IF_ERROR(lugre.validate());
    EHCTL_RETURN_IF_ERROR(check::non_negative(load_coefficient_positive, "load.positive"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(load_coefficient_negative, "load.negative"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(ripple_amplitude, "ripple.amplitude"));
    EHCTL_RETURN_IF_ERROR(check::positive(ripple_period, "ripple.period"));
    if (!std::isfinite(ripple_phase))
      return Status::error(StatusCode::kNotFinite, "ripple.phase", "must be finite");
    // g must stay positive at every position: the ripple below the Coulomb level.
    if (!(ripple_amplitude < lugre.positive.f_c && ripple_amplitude < lugre.negative.f_c))
      return Status::error(StatusCode::kOrdering, "ripple.amplitude",
                           "must be < f_c of both branches (g > 0 at every position)");
    return Status::ok();
  }
};

template <typename T>
class LoadedLugre {
 public:
  using Scalar = T;
  using Params = LoadedLugreParams<T>;
  using State = typename Lugre<T>::State;
  using Context = FrictionContext<T>;

  explicit LoadedLugre(const Params& params = Params{})
      : params_(params), base_(params.lugre), status_(params.validate()) {}

  const Params& params() const { return params_; }
  Status status() const { return status_; }
  State initial_state() const { return {}; }

  /// Sliding level g(v, x, p) [N or N·m] of the branch that `v` selects.
  T level(const State& state, T v, const Context& c) const {
    const bool positive = Lugre<T>::positive_branch(state, v);
    const auto& b = positive ? params_.lugre.positive : params_.lugre.negative;
    const T load = c.load > T(0) ? c.load : T(0);
    const T c_load =
        positive ? params_.load_coefficient_positive : params_.load_coefficient_negative;
    const T ripple = params_.ripple_amplitude *
                     std::sin(T(2) * kPi * c.position / params_.ripple_period +
                              params_.ripple_phase);
    return b.g(v) + c_load * load + ripple;
  }

  T force(const State& state, T v, const Context& c) const {
    const auto& b = base_.branch(state, v);
    const T z = base_.deflection(state, v);
    const T z_dot = v - b.sigma0 * std::abs(v) * z / level(state, v, c);
    return b.sigma0 * z + b.sigma1 * z_dot + b.sigma2 * v;
  }
  T force(const State& state, T v) const { return force(state, v, Context{}); }

  void step(State& state, T v, T dt, const Context& c) const {
    const auto& b = base_.branch(state, v);
    const T z = base_.deflection(state, v);
    const T rate = b.sigma0 * std::abs(v) / level(state, v, c);
    state.positive_branch = Lugre<T>::positive_branch(state, v);
    state.z = exponential_step(z, v, rate, dt);
  }
  void step(State& state, T v, T dt) const { step(state, v, dt, Context{}); }

  /// Zero-load stiction (the plant's stick test does not apply: the model has a state).
  T breakaway_force(T direction) const { return base_.breakaway_force(direction); }

 private:
  static constexpr T kPi = T(3.14159265358979323846);
  Params params_;
  Lugre<T> base_;
  Status status_;
};

using LoadedLugred = LoadedLugre<double>;
using LoadedLugref = LoadedLugre<float>;

}  // namespace ehctl::friction
