#pragma once
/// @file
/// LuGre dynamic friction (paper B, eqs. 1–4), with separate parameter sets for
/// positive and negative velocity (paper B Table 2 by default):
///
///   `dz/dt = v − σ0·|v|·z / g(v)`,  `g(v) = f_c + (f_s − f_c)·exp(−(v/v_s)²)`,
///   `F = σ0·z + σ1·dz/dt + σ2·v`.
///
/// The branch is chosen by sgn(v); at v = 0 by sgn(z) (the bristles remember the last
/// direction). `z` is the mean bristle deflection [m or rad].
///
/// Integration: with σ0 = 2e6 N/m the bristle ODE has the rate
/// `b = σ0·|v|/g(v)` — about 2.4e6 1/s at 0.2 m/s — so forward Euler at 1 ms
/// (b·h ≈ 2400) diverges. Over a step the velocity is held, which makes the ODE
/// linear, `dz/dt = v − b·z`, and `step()` uses its exact solution: stable for any
/// step and exact for sample-and-hold velocity.

#include <cmath>

#include "ehctl/core/integrators.hpp"
#include "ehctl/core/math.hpp"
#include "ehctl/core/status.hpp"
#include "ehctl/friction/friction_model.hpp"
#include "ehctl/friction/stribeck.hpp"

namespace ehctl::friction {

template <typename T>
struct LugreParams {
  /// One direction; all magnitudes. Defaults: paper B Table 2, positive motion.
  struct Branch {
    T f_c = T(163.152);   ///< Coulomb friction F_c [N or N·m], >= 0
    T f_s = T(456.037);   ///< stiction F_s [N or N·m], >= f_c, > 0
    T v_s = T(0.00756);   ///< Stribeck velocity [m/s or rad/s], > 0
    T sigma0 = T(2e6);    ///< bristle stiffness σ0 [N/m or N·m/rad], > 0
    T sigma1 = T(1000);   ///< bristle damping σ1 [N·s/m or N·m·s/rad], >= 0
    T sigma2 = T(175.202);  ///< viscous coefficient σ2 [N·s/m or N·m·s/rad], >= 0

    Status validate(bool is_positive = true) const {
      EHCTL_RETURN_IF_ERROR(check::non_negative(f_c, EHCTL_BRANCH_FIELD(is_positive, "f_c")));
      EHCTL_RETURN_IF_ERROR(check::positive(f_s, EHCTL_BRANCH_FIELD(is_positive, "f_s")));
      if (f_s < f_c) {
        return Status::error(StatusCode::kOrdering, EHCTL_BRANCH_FIELD(is_positive, "f_s"),
                             "must be >= f_c (static friction below Coulomb friction)");
      }
      EHCTL_RETURN_IF_ERROR(check::positive(v_s, EHCTL_BRANCH_FIELD(is_positive, "v_s")));
      EHCTL_RETURN_IF_ERROR(check::positive(sigma0, EHCTL_BRANCH_FIELD(is_positive, "sigma0")));
      EHCTL_RETURN_IF_ERROR(check::non_negative(sigma1, EHCTL_BRANCH_FIELD(is_positive, "sigma1")));
      return check::non_negative(sigma2, EHCTL_BRANCH_FIELD(is_positive, "sigma2"));
    }

    /// Stribeck curve g(v) > 0 [N or N·m].
    T g(T v) const { return f_c + (f_s - f_c) * stribeck_decay(v, v_s, StribeckShape::kGaussian); }
  };

  Branch positive{};  ///< v > 0 (and v = 0 with z >= 0)
  Branch negative{T(194.730), T(372.657), T(0.00966), T(6e5), T(1000), T(145.923)};  ///< v < 0

  Status validate() const {
    EHCTL_RETURN_IF_ERROR(positive.validate(true));
    return negative.validate(false);
  }
};

template <typename T>
class Lugre {
 public:
  using Scalar = T;
  using Params = LugreParams<T>;
  using Branch = typename Params::Branch;

  struct State {
    T z = T(0);  ///< mean bristle deflection [m or rad]
  };

  explicit Lugre(const Params& params = Params{}) : params_(params), status_(params.validate()) {}

  const Params& params() const { return params_; }
  Status status() const { return status_; }
  State initial_state() const { return {}; }

  const Branch& branch(const State& state, T v) const {
    if (v > T(0)) return params_.positive;
    if (v < T(0)) return params_.negative;
    return state.z >= T(0) ? params_.positive : params_.negative;
  }

  /// dz/dt at (z, v) [m/s or rad/s].
  T bristle_rate(const State& state, T v) const {
    const Branch& b = branch(state, v);
    return v - b.sigma0 * std::abs(v) * state.z / b.g(v);
  }

  T force(const State& state, T v) const {
    const Branch& b = branch(state, v);
    const T z_dot = v - b.sigma0 * std::abs(v) * state.z / b.g(v);
    return b.sigma0 * state.z + b.sigma1 * z_dot + b.sigma2 * v;
  }

  /// Exact update of z over `dt` with `v` held (see the file comment).
  void step(State& state, T v, T dt) const {
    const Branch& b = branch(state, v);
    state.z = exponential_step(state.z, v, b.sigma0 * std::abs(v) / b.g(v), dt);
  }

  T breakaway_force(T direction) const {
    return direction >= T(0) ? params_.positive.f_s : params_.negative.f_s;
  }

 private:
  Params params_;
  Status status_;
};

using Lugred = Lugre<double>;
using Lugref = Lugre<float>;

}  // namespace ehctl::friction
