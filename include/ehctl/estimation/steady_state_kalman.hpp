#pragma once
/// @file
/// Steady-state (constant-gain) Kalman filter and its gain from the discrete
/// algebraic Riccati equation (paper A §4.1: "the values of P_k and K_k converge to
/// constants"):
///
///   `P⁻ = F·(P⁻ − P⁻·Hᵀ·(H·P⁻·Hᵀ + R)⁻¹·H·P⁻)·Fᵀ + Q`,  `K = P⁻·Hᵀ·(H·P⁻·Hᵀ + R)⁻¹`,
///
/// solved by iterating the filter's own covariance recursion (Joseph form) from P0.
/// The filter then runs `x⁻ = F·x + B·u`, `x = x⁻ + K·(y − H·x⁻)`: a fixed linear
/// update, a few multiply-adds per sample, no covariance.
///
/// Convergence test: the change of P between iterations, each entry scaled by
/// sqrt(P_ii·P_jj) so that states in different units (m and m/s) weigh alike, and
/// extrapolated by the observed contraction ratio r (remaining error ≈ change·r/(1−r))
/// so that a slowly converging iteration is not declared done early. Requires
/// (F, H) detectable and (F, Q^½) stabilisable; otherwise P diverges or stalls and
/// the status says kNotConverged.
///
/// @code
///   const auto sol = ehctl::estimation::steady_state_gain(params);  // setup time
///   if (!sol.status) { /* sol.status.rule() */ }
///   const ehctl::estimation::SteadyStateKalmanFilter<float, 2, 1, 1> kf(params.cast<float>());
///   auto s = kf.initial_state();
///   kf.step(s, u, y);
/// @endcode

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "ehctl/core/status.hpp"
#include "ehctl/estimation/internal/matrix_checks.hpp"
#include "ehctl/estimation/kalman_filter.hpp"

namespace ehctl::estimation {

/// Result of steady_state_gain().
template <typename T, int Nx, int Ny>
struct SteadyStateSolution {
  Status status;  ///< ok, invalid params, or kNotConverged
  Eigen::Matrix<T, Nx, Ny> K = Eigen::Matrix<T, Nx, Ny>::Zero();            ///< steady gain
  Eigen::Matrix<T, Nx, Nx> P_prior = Eigen::Matrix<T, Nx, Nx>::Zero();      ///< P⁻ (DARE solution)
  Eigen::Matrix<T, Nx, Nx> P_posterior = Eigen::Matrix<T, Nx, Nx>::Zero();  ///< (I − K·H)·P⁻
  int iterations = 0;        ///< Riccati iterations used
  T estimated_error = T(0);  ///< extrapolated scaled distance to the fixed point
};

/// Default tolerance on the scaled, extrapolated change of P: a few hundred ulps,
/// which double reaches in ~100 iterations for the pedal filter, and float's
/// rounding floor (~1e-6) stays below.
template <typename T>
constexpr T default_riccati_tolerance() {
  return T(1000) * std::numeric_limits<T>::epsilon();
}

/// Steady-state Kalman gain by Riccati iteration. Setup time: iterates, never
/// allocates. `max_iterations` > 0, `tolerance` > 0 (scaled, see the file comment).
template <typename T, int Nx, int Nu, int Ny>
SteadyStateSolution<T, Nx, Ny> steady_state_gain(const KalmanFilterParams<T, Nx, Nu, Ny>& params,
                                                 int max_iterations = 100000,
                                                 T tolerance = default_riccati_tolerance<T>()) {
  using StateMatrix = Eigen::Matrix<T, Nx, Nx>;
  using GainMatrix = Eigen::Matrix<T, Nx, Ny>;
  using OutputCovariance = Eigen::Matrix<T, Ny, Ny>;
  SteadyStateSolution<T, Nx, Ny> sol;
  sol.status = params.validate();
  if (!sol.status) return sol;
  if (max_iterations <= 0) {
    sol.status = Status::error(StatusCode::kNotPositive, "max_iterations", "must be > 0");
    return sol;
  }
  if (!(tolerance > T(0)) || !std::isfinite(tolerance)) {
    sol.status = Status::error(StatusCode::kNotPositive, "tolerance", "must be finite and > 0");
    return sol;
  }

  const auto& F = params.F;
  const auto& H = params.H;
  const auto& R = params.R;
  StateMatrix P = F * params.P0 * F.transpose() + params.Q;  // first prediction
  internal::symmetrize(P);
  T previous_change = std::numeric_limits<T>::infinity();
  // Two consecutive small estimates: with complex closed-loop poles the change of
  // one iteration can dip near zero while P is still far from the fixed point.
  int small_in_a_row = 0;
  for (int k = 1; k <= max_iterations; ++k) {
    const OutputCovariance S = H * P * H.transpose() + R;
    const Eigen::LLT<OutputCovariance> llt(S);
    if (llt.info() != Eigen::Success) break;
    const GainMatrix K = llt.solve(H * P).transpose();
    const StateMatrix I_KH = StateMatrix::Identity() - K * H;
    StateMatrix P_post = I_KH * P * I_KH.transpose() + K * R * K.transpose();
    internal::symmetrize(P_post);
    StateMatrix P_next = F * P_post * F.transpose() + params.Q;
    internal::symmetrize(P_next);
    if (!P_next.allFinite()) break;

    T change = T(0);
    for (int i = 0; i < Nx; ++i) {
      for (int j = 0; j < Nx; ++j) {
        // Product of roots, not root of the product: P_ii·P_jj overflows long
        // before P does, and an infinite scale would read as "no change".
        const T scale = std::sqrt(std::abs(P_next(i, i))) * std::sqrt(std::abs(P_next(j, j)));
        const T d = std::abs(P_next(i, j) - P(i, j));
        const T scaled = scale > std::numeric_limits<T>::min() ? d / scale : d;
        if (scaled > change) change = scaled;
      }
    }
    const T ratio = change / previous_change;
    const T estimate = (ratio > T(0) && ratio < T(1)) ? change * ratio / (T(1) - ratio) : change;
    previous_change = change;
    P = P_next;
    sol.iterations = k;
    sol.estimated_error = estimate > change ? estimate : change;
    small_in_a_row = sol.estimated_error <= tolerance ? small_in_a_row + 1 : 0;
    if (small_in_a_row >= 2) {
      const OutputCovariance S_final = H * P * H.transpose() + R;
      const Eigen::LLT<OutputCovariance> llt_final(S_final);
      sol.K = llt_final.solve(H * P).transpose();
      sol.P_prior = P;
      const StateMatrix I_KH_final = StateMatrix::Identity() - sol.K * H;
      sol.P_posterior = I_KH_final * P * I_KH_final.transpose() + sol.K * R * sol.K.transpose();
      internal::symmetrize(sol.P_posterior);
      sol.status = Status::ok();
      return sol;
    }
  }
  sol.P_prior = P;
  sol.status = Status::error(StatusCode::kNotConverged, "P",
                             "Riccati iteration did not converge (is (F, H) detectable and "
                             "(F, Q) stabilisable? raise max_iterations or tolerance)");
  return sol;
}

/// Constant-gain Kalman filter. The gain is computed at construction in double
/// (design data stays double, docs/architecture.md) and cast to T, so a float filter gets the
/// double-accurate gain; or it is given explicitly (e.g. a gain from a rig).
template <typename T, int Nx, int Nu, int Ny>
class SteadyStateKalmanFilter {
 public:
  using Scalar = T;
  using Params = KalmanFilterParams<T, Nx, Nu, Ny>;
  using StateVector = typename Params::StateVector;
  using InputVector = typename Params::InputVector;
  using OutputVector = typename Params::OutputVector;
  using StateMatrix = typename Params::StateMatrix;
  using GainMatrix = typename Params::GainMatrix;

  struct State {
    StateVector x = StateVector::Zero();  ///< estimate [x-units]
  };

  explicit SteadyStateKalmanFilter(const Params& params = Params{}) : params_(params) {
    const auto sol = steady_state_gain(params.template cast<double>());
    status_ = sol.status;
    K_ = sol.K.template cast<T>();
    P_prior_ = sol.P_prior.template cast<T>();
  }

  /// With an explicit gain [x-units / y-units]; P_prior() is then left zero.
  SteadyStateKalmanFilter(const Params& params, const GainMatrix& gain)
      : params_(params), status_(params.validate()), K_(gain) {
    if (status_ && !gain.allFinite()) {
      status_ = Status::error(StatusCode::kNotFinite, "K", "every entry must be finite");
    }
  }

  /// Tag: the caller has established that the matrices are valid by construction
  /// (e.g. Q = σ²·G·Gᵀ and R = σ_y² from positive scalars), so only the gain is
  /// checked. The matrix checks need Eigen's eigenvalue solver, code (and, through its
  /// blocked paths, references to malloc) an ECU image built from a calibration need
  /// not carry.
  struct MatricesValid {};

  SteadyStateKalmanFilter(const Params& params, const GainMatrix& gain, MatricesValid)
      : params_(params), K_(gain) {
    if (!gain.allFinite())
      status_ = Status::error(StatusCode::kNotFinite, "K", "every entry must be finite");
  }

  const Params& params() const { return params_; }
  Status status() const { return status_; }
  const GainMatrix& gain() const { return K_; }
  /// Steady predicted covariance P⁻ [x-units²] (from the Riccati solution).
  const StateMatrix& P_prior() const { return P_prior_; }
  State initial_state() const { return State{params_.x0}; }

  /// `x ← F·x + B·u`; a non-finite `u` is replaced by 0 and false returned.
  bool predict(State& state, const InputVector& u) const {
    const bool input_ok = u.allFinite();
    if (input_ok) {
      state.x = params_.F * state.x + params_.B * u;
    } else {
      state.x = params_.F * state.x;
    }
    return input_ok;
  }

  /// `x ← x + K·(y − H·x)`; skipped (false) when `y` is not finite.
  bool update(State& state, const OutputVector& y) const {
    if (!y.allFinite()) return false;
    const StateVector x = state.x + K_ * (y - params_.H * state.x);
    if (!x.allFinite()) return false;
    state.x = x;
    return true;
  }

  /// Predict then update; true when the measurement was used.
  bool step(State& state, const InputVector& u, const OutputVector& y) const {
    predict(state, u);
    return update(state, y);
  }

 private:
  Params params_;
  Status status_;
  GainMatrix K_ = GainMatrix::Zero();
  StateMatrix P_prior_ = StateMatrix::Zero();
};

}  // namespace ehctl::estimation
