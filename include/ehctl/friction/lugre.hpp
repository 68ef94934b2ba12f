#pragma once
/// @file
/// LuGre dynamic friction (paper B, eqs. 1–4), with separate parameter sets for
/// positive and negative velocity (paper B Table 2 by default):
///
///   `dz/dt = v − σ0·|v|·z / g(v)`,  `g(v) = f_c + (f_s − f_c)·exp(−(v/v_s)²)`,
///   `F = σ0·z + σ1·dz/dt + σ2·v`.
///
/// The branch is chosen by sgn(v); at v = 0 the last branch is kept. `z` is the mean
/// bristle deflection [m or rad], held with the branch it was built under: when the
/// branch changes, z is rescaled so that the bristle force σ0·z is continuous
/// (z ← z·σ0_old/σ0_new). Without that, a reversal with σ0 = 2e6 / 6e5 N/m (Table 2)
/// would jump the force by a factor 3.3 — e.g. −1242 N at v = +0.1 mm/s right after
/// negative sliding, three times the breakaway force.
///
/// Integration: with σ0 = 2e6 N/m the bristle ODE has the rate
/// `b = σ0·|v|/g(v)` — about 2.4e6 1/s at 0.2 m/s — so forward Euler at 1 ms
/// (b·h ≈ 2400) diverges. Over a step the velocity is held, which makes the ODE
/// linear, `dz/dt = v − b·z`, and `step()` uses its exact solution: stable for any
/// step and exact for sample-and-hold velocity.

#include <cmath>

#include "ehctl/core/integrators.hpp"
#include "ehctl/core/math.hpp"
#include "ehctl/core/fields.hpp"
#include "ehctl/core/status.hpp"
#include "ehctl/friction/friction_model.hpp"
#include "ehctl/friction/stribeck.hpp"

namespace ehctl::friction {

template <typename T>
struct LugreParams {
  /// One direction; all magnitudes. Defaults: paper B Table 2, positive motion.
  struct Branch {
    T f_c = T(163.152);   ///< Coulomb friction F_c [N or N·m], > 0, >= f_s/1000
    T f_s = T(456.037);   ///< stiction F_s [N or N·m], >= f_c, > 0
    T v_s = T(0.00756);   ///< Stribeck velocity [m/s or rad/s], > 0
    T sigma0 = T(2e6);    ///< bristle stiffness σ0 [N/m or N·m/rad], > 0
    T sigma1 = T(1000);   ///< bristle damping σ1 [N·s/m or N·m·s/rad], >= 0
    T sigma2 = T(175.202);  ///< viscous coefficient σ2 [N·s/m or N·m·s/rad], >= 0

    template <class Self, class Visitor>
    static void visit_fields(Self& self, Visitor& v) {
      EHCTL_FIELD(v, self, f_c, "Coulomb friction F_c, > 0, >= f_s/1000", "N or N*m",
                  "paper B Table 2");
      EHCTL_FIELD(v, self, f_s, "static friction F_s, >= f_c", "N or N*m", "paper B Table 2");
      EHCTL_FIELD(v, self, v_s, "Stribeck velocity, > 0", "m/s or rad/s", "paper B Table 2");
      EHCTL_FIELD(v, self, sigma0, "bristle stiffness, > 0", "N/m or N*m/rad", "paper B Table 2");
      EHCTL_FIELD(v, self, sigma1, "bristle damping", "N*s/m or N*m*s/rad", "paper B Table 2");
      EHCTL_FIELD(v, self, sigma2, "viscous coefficient", "N*s/m or N*m*s/rad",
                  "paper B Table 2");
    }

    /// Largest stiction-to-Coulomb ratio f_s/f_c accepted [-]. g(v) falls from f_s to
    /// f_c within a few v_s, and the bristle rate σ0·|v|/g(v) (and the force transient
    /// σ1·dz/dt after a speed change) grows with f_s/g; at f_c = 0, g underflows and the
    /// force runs to 1e76 N, inf, NaN. Measured seals and bearings have f_s/f_c of
    /// 1.1–3 (paper B Table 2: 2.8 and 1.9), so 1000 rejects only degenerate sets.
    static constexpr T kMaxStictionRatio = T(1000);

    Status validate(bool is_positive = true) const {
      // g(v) >= f_c for every v (f_s >= f_c, the decay is in [0, 1]): f_c > 0 keeps it
      // positive, so the bristle rate σ0·|v|/g(v) stays finite.
      EHCTL_RETURN_IF_ERROR(check::positive(f_c, EHCTL_BRANCH_FIELD(is_positive, "f_c")));
      EHCTL_RETURN_IF_ERROR(check::positive(f_s, EHCTL_BRANCH_FIELD(is_positive, "f_s")));
      if (f_s < f_c) {
        return Status::error(StatusCode::kOrdering, EHCTL_BRANCH_FIELD(is_positive, "f_s"),
                             "must be >= f_c (static friction below Coulomb friction)");
      }
      if (f_s > kMaxStictionRatio * f_c) {
        return Status::error(StatusCode::kOutOfRange, EHCTL_BRANCH_FIELD(is_positive, "f_c"),
                             "must be >= f_s/1000 (the Stribeck curve g(v) would fall "
                             "near 0 and the bristle rate sigma0*|v|/g(v) blow up)");
      }
      EHCTL_RETURN_IF_ERROR(check::positive(v_s, EHCTL_BRANCH_FIELD(is_positive, "v_s")));
      EHCTL_RETURN_IF_ERROR(check::positive(sigma0, EHCTL_BRANCH_FIELD(is_positive, "sigma0")));
      EHCTL_RETURN_IF_ERROR(check::non_negative(sigma1, EHCTL_BRANCH_FIELD(is_positive, "sigma1")));
      return check::non_negative(sigma2, EHCTL_BRANCH_FIELD(is_positive, "sigma2"));
    }

    /// Stribeck curve g(v) > 0 [N or N·m].
    T g(T v) const { return f_c + (f_s - f_c) * stribeck_decay(v, v_s, StribeckShape::kGaussian); }
  };

  Branch positive{};  ///< v > 0 (and v = 0 after positive motion)
  Branch negative{T(194.730), T(372.657), T(0.00966), T(6e5), T(1000), T(145.923)};  ///< v < 0

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    visit_branches(self, v);
  }

  Status validate() const { return validate_branches(*this); }
};

template <typename T>
class Lugre {
 public:
  using Scalar = T;
  using Params = LugreParams<T>;
  using Branch = typename Params::Branch;

  struct State {
    T z = T(0);            ///< mean bristle deflection [m or rad] under `positive_branch`
    bool positive_branch = true;  ///< branch whose σ0 z was built under
  };

  explicit Lugre(const Params& params = Params{}) : params_(params), status_(params.validate()) {}

  const Params& params() const { return params_; }
  Status status() const { return status_; }
  State initial_state() const { return {}; }

  /// True when velocity `v` uses the positive branch (v = 0 keeps the state's).
  static bool positive_branch(const State& state, T v) {
    return v > T(0) ? true : (v < T(0) ? false : state.positive_branch);
  }
  const Branch& branch(const State& state, T v) const {
    return positive_branch(state, v) ? params_.positive : params_.negative;
  }

  /// Deflection under the branch of `v`, with the bristle force σ0·z continuous.
  T deflection(const State& state, T v) const {
    const bool positive = positive_branch(state, v);
    if (positive == state.positive_branch) return state.z;
    const Branch& from = state.positive_branch ? params_.positive : params_.negative;
    const Branch& to = positive ? params_.positive : params_.negative;
    return state.z * (from.sigma0 / to.sigma0);
  }

  /// dz/dt at (z, v) [m/s or rad/s].
  T bristle_rate(const State& state, T v) const {
    const Branch& b = branch(state, v);
    return v - b.sigma0 * std::abs(v) * deflection(state, v) / b.g(v);
  }

  T force(const State& state, T v) const {
    const Branch& b = branch(state, v);
    const T z = deflection(state, v);
    const T z_dot = v - b.sigma0 * std::abs(v) * z / b.g(v);
    return b.sigma0 * z + b.sigma1 * z_dot + b.sigma2 * v;
  }

  /// Exact update of z over `dt` with `v` held (see the file comment).
  void step(State& state, T v, T dt) const {
    const Branch& b = branch(state, v);
    const T z = deflection(state, v);
    state.positive_branch = positive_branch(state, v);
    state.z = exponential_step(z, v, b.sigma0 * std::abs(v) / b.g(v), dt);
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
