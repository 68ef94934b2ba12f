#pragma once
/// @file
/// Discrete linear Kalman filter, fixed-size (paper A §4.1, eq. 31–37):
///
///   model        `x_{k+1} = F·x_k + B·u_k + w_k`,  `y_k = H·x_k + v_k`,
///                `w ~ N(0, Q)`, `v ~ N(0, R)`, mutually independent;
///   predict      `x⁻ = F·x + B·u`,  `P⁻ = F·P·Fᵀ + Q`;
///   update       `S = H·P⁻·Hᵀ + R`,  `K = P⁻·Hᵀ·S⁻¹`,  `x = x⁻ + K·(y − H·x⁻)`,
///                `P = (I − K·H)·P⁻·(I − K·H)ᵀ + K·R·Kᵀ`  (Joseph form).
///
/// The Joseph form costs a few more flops than `(I − K·H)·P⁻` but keeps P symmetric
/// positive semi-definite under rounding, which matters for `float` on an ECU where
/// the short form drifts indefinite over long runs. P is also re-symmetrised after
/// every predict and update.
///
/// Units are the user's (SI in ehctl): `x` in its state units, `Q` in x-units²,
/// `R` in y-units². Everything is a fixed-size Eigen type: `predict()`, `update()`
/// and `step()` never allocate. Robustness: a non-finite measurement (sensor fault,
/// NaN from a decoder) skips the update and `update()` returns false, so the state
/// stays the prediction and never becomes NaN; a non-finite input is replaced by
/// 0 in `predict()` (the acceleration becomes pure process noise), which returns
/// false.
///
/// @code
///   using KF = ehctl::estimation::KalmanFilter<double, 2, 1, 1>;
///   KF::Params p;  // fill F, B, H, Q, R, x0, P0
///   const KF kf(p);
///   if (!kf.status()) { /* kf.status().field() names the bad matrix */ }
///   auto s = kf.initial_state();
///   const bool used = kf.step(s, KF::InputVector(0.0), KF::OutputVector(y));
/// @endcode

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "ehctl/core/status.hpp"
#include "ehctl/estimation/internal/matrix_checks.hpp"

namespace ehctl::estimation {

template <typename T, int Nx, int Nu, int Ny>
struct KalmanFilterParams {
  static_assert(Nx > 0 && Nu > 0 && Ny > 0,
                "sizes must be > 0 (a system without input: Nu = 1 with B = 0)");

  using StateVector = Eigen::Matrix<T, Nx, 1>;
  using InputVector = Eigen::Matrix<T, Nu, 1>;
  using OutputVector = Eigen::Matrix<T, Ny, 1>;
  using StateMatrix = Eigen::Matrix<T, Nx, Nx>;
  using InputMatrix = Eigen::Matrix<T, Nx, Nu>;
  using OutputMatrix = Eigen::Matrix<T, Ny, Nx>;
  using OutputCovariance = Eigen::Matrix<T, Ny, Ny>;
  using GainMatrix = Eigen::Matrix<T, Nx, Ny>;

  StateMatrix F = StateMatrix::Identity();    ///< transition [x-units / x-units], finite
  InputMatrix B = InputMatrix::Zero();        ///< input matrix [x-units / u-units], finite
  OutputMatrix H = OutputMatrix::Identity();  ///< measurement [y-units / x-units], finite
  StateMatrix Q = StateMatrix::Identity();    ///< process noise covariance [x-units²], sym. PSD
  OutputCovariance R = OutputCovariance::Identity();  ///< measurement noise [y-units²], sym. PD
  StateVector x0 = StateVector::Zero();               ///< initial estimate [x-units], finite
  StateMatrix P0 = StateMatrix::Identity();           ///< initial covariance [x-units²], sym. PSD

  Status validate() const {
    EHCTL_RETURN_IF_ERROR(internal::finite_matrix(F, "F"));
    EHCTL_RETURN_IF_ERROR(internal::finite_matrix(B, "B"));
    EHCTL_RETURN_IF_ERROR(internal::finite_matrix(H, "H"));
    EHCTL_RETURN_IF_ERROR(internal::covariance(Q, "Q"));
    EHCTL_RETURN_IF_ERROR(internal::finite_matrix(R, "R"));
    if (!internal::is_symmetric(R)) {
      return Status::error(StatusCode::kInvalidInput, "R", "must be symmetric");
    }
    // S = H·P·Hᵀ + R must be invertible whatever P is: R positive definite.
    if (!internal::is_positive_definite(R)) {
      return Status::error(StatusCode::kNotPositive, "R", "must be positive definite");
    }
    EHCTL_RETURN_IF_ERROR(internal::finite_matrix(x0, "x0"));
    return internal::covariance(P0, "P0");
  }

  /// The same parameters in another scalar (design in double, run in float).
  template <typename U>
  KalmanFilterParams<U, Nx, Nu, Ny> cast() const {
    KalmanFilterParams<U, Nx, Nu, Ny> out;
    out.F = F.template cast<U>();
    out.B = B.template cast<U>();
    out.H = H.template cast<U>();
    out.Q = Q.template cast<U>();
    out.R = R.template cast<U>();
    out.x0 = x0.template cast<U>();
    out.P0 = P0.template cast<U>();
    return out;
  }
};

/// Time-varying Kalman filter; a const object, its State lives with the caller.
template <typename T, int Nx, int Nu, int Ny>
class KalmanFilter {
 public:
  using Scalar = T;
  using Params = KalmanFilterParams<T, Nx, Nu, Ny>;
  using StateVector = typename Params::StateVector;
  using InputVector = typename Params::InputVector;
  using OutputVector = typename Params::OutputVector;
  using StateMatrix = typename Params::StateMatrix;
  using OutputCovariance = typename Params::OutputCovariance;
  using GainMatrix = typename Params::GainMatrix;
  static constexpr int kStates = Nx;
  static constexpr int kInputs = Nu;
  static constexpr int kOutputs = Ny;

  struct State {
    StateVector x = StateVector::Zero();  ///< estimate [x-units]
    StateMatrix P = StateMatrix::Zero();  ///< its error covariance [x-units²]
  };

  explicit KalmanFilter(const Params& params = Params{})
      : params_(params), status_(params.validate()) {}

  const Params& params() const { return params_; }
  Status status() const { return status_; }
  State initial_state() const { return State{params_.x0, params_.P0}; }

  /// Time update. Returns false (and uses u = 0) when `u` is not finite.
  bool predict(State& state, const InputVector& u) const {
    const bool input_ok = u.allFinite();
    if (input_ok) {
      state.x = params_.F * state.x + params_.B * u;
    } else {
      state.x = params_.F * state.x;
    }
    state.P = params_.F * state.P * params_.F.transpose() + params_.Q;
    internal::symmetrize(state.P);
    return input_ok;
  }

  /// Gain `K = P⁻·Hᵀ·S⁻¹` for a predicted state. `ok` (optional) is false when S is
  /// not positive definite (only possible with a non-finite or broken P); K is then 0.
  GainMatrix gain(const State& predicted, bool* ok = nullptr) const {
    const OutputCovariance S = params_.H * predicted.P * params_.H.transpose() + params_.R;
    const Eigen::LLT<OutputCovariance> llt(S);
    const bool good = llt.info() == Eigen::Success;
    if (ok != nullptr) *ok = good;
    if (!good) return GainMatrix::Zero();
    // K = P·Hᵀ·S⁻¹ = (S⁻¹·H·P)ᵀ with S and P symmetric: one Cholesky solve, no inverse.
    return llt.solve(params_.H * predicted.P).transpose();
  }

  /// Measurement update. Returns false and leaves `state` untouched when `y` is not
  /// finite or the result would not be.
  bool update(State& state, const OutputVector& y) const {
    if (!y.allFinite()) return false;
    bool ok = false;
    const GainMatrix K = gain(state, &ok);
    if (!ok) return false;
    const StateVector x = state.x + K * (y - params_.H * state.x);
    const StateMatrix I_KH = StateMatrix::Identity() - K * params_.H;
    StateMatrix P = I_KH * state.P * I_KH.transpose() + K * params_.R * K.transpose();
    if (!x.allFinite() || !P.allFinite()) return false;
    internal::symmetrize(P);
    state.x = x;
    state.P = P;
    return true;
  }

  /// One sample: predict with `u`, then update with `y`. Returns true when the
  /// measurement was used (false: prediction only, see update()).
  bool step(State& state, const InputVector& u, const OutputVector& y) const {
    predict(state, u);
    return update(state, y);
  }

 private:
  Params params_;
  Status status_;
};

}  // namespace ehctl::estimation
