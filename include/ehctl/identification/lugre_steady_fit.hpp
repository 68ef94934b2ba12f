#pragma once
/// @file
/// Nonlinear least-squares fit of the steady-state LuGre curve (paper B §3.2, eq. 6)
/// to constant-velocity (v, F) samples, per direction:
///
///   `|F| = f_c + (f_s − f_c)·exp(−(|v|/v_s)²) + σ2·|v|`
///
/// f_c, f_s [N or N·m], v_s [m/s or rad/s], σ2 [N·s/m or N·m·s/rad]; |F| is taken
/// as sgn(v)·F; samples with v = 0 are ignored.
///
/// Method. For a fixed v_s the model is linear in (f_c, f_s − f_c, σ2), so a scan of
/// v_s over a log grid spanning the measured speeds, with QR least squares inside
/// (variable projection), gives a start near the global optimum whatever the truth;
/// the `initial` parameters are tried as a second start. Levenberg–Marquardt then
/// refines (f_c, f_s − f_c, ln v_s, σ2) — the log keeps v_s > 0 and makes its steps
/// relative — until the gradient or the step is at rounding level, so the result is
/// the least-squares optimum itself. The lower-SSE start wins.
///
/// Errors: too few distinct speeds, non-finite data, no convergence, or a
/// non-physical optimum (f_s < f_c: the data show no Stribeck drop; negative f_c or
/// σ2; v_s outside the measured speeds, where the data cannot resolve it). σ0, σ1
/// are copied from `initial` (steady-state data say nothing about them).
///
/// Setup-time code: allocates (std::vector, dynamic Eigen); not for the control loop.
///
/// @code
///   const auto fit = ehctl::identification::fit_lugre_steady(v.data(), f.data(), v.size());
///   if (!fit.status) { report(fit.status.field(), fit.status.rule()); return; }
///   const ehctl::friction::LugreSteadyd model(fit.params);
/// @endcode

#include <Eigen/Dense>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "ehctl/core/status.hpp"
#include "ehctl/friction/lugre.hpp"
#include "ehctl/identification/internal/direction_samples.hpp"
#include "ehctl/identification/internal/levenberg_marquardt.hpp"
#include "ehctl/identification/least_squares.hpp"

namespace ehctl::identification {

template <typename T>
struct LugreSteadyFit {
  Status status;                    ///< ok, or the field and rule that failed
  friction::LugreParams<T> params;  ///< f_c, f_s, v_s, sigma2 fitted; sigma0, sigma1 from `initial`
  T rms_residual_positive = T(0);   ///< RMS of fit − data for v > 0 [N or N·m]
  T rms_residual_negative = T(0);   ///< same for v < 0
  int iterations_positive = 0;      ///< accepted LM steps from the winning start
  int iterations_negative = 0;
};

/// Fewest distinct speeds per direction: one more than the four parameters.
inline constexpr std::size_t kLugreSteadyMinDistinctSpeeds = 5;

namespace internal {

/// Parameters as LM sees them: (f_c, f_s − f_c, ln v_s, σ2).
template <typename T>
struct SteadyCurve {
  const DirectionSamples<T>& data;

  bool operator()(const Vector<T>& p, Vector<T>& r, Matrix<T>& jac) const {
    const auto n = static_cast<Eigen::Index>(data.size());
    r.resize(n);
    jac.resize(n, 4);
    const T v_s = std::exp(p(2));
    if (!(v_s > T(0)) || !std::isfinite(v_s)) return false;
    for (Eigen::Index i = 0; i < n; ++i) {
      const T s = data.speed[static_cast<std::size_t>(i)];
      const T ratio = s / v_s;
      const T decay = std::exp(-ratio * ratio);
      r(i) = p(0) + p(1) * decay + p(3) * s - data.magnitude[static_cast<std::size_t>(i)];
      jac(i, 0) = T(1);
      jac(i, 1) = decay;
      jac(i, 2) = p(1) * decay * T(2) * ratio * ratio;  // d/d(ln v_s)
      jac(i, 3) = s;
    }
    return r.allFinite() && jac.allFinite();
  }
};

/// Linear least squares for (f_c, f_s − f_c, σ2) at a fixed v_s; false if degenerate.
template <typename T>
bool steady_linear_fit(const DirectionSamples<T>& d, T v_s, Vector<T>& p, T& sse) {
  const auto n = static_cast<Eigen::Index>(d.size());
  Matrix<T> a(n, 3);
  Vector<T> b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const T s = d.speed[static_cast<std::size_t>(i)];
    const T ratio = s / v_s;
    a(i, 0) = T(1);
    a(i, 1) = std::exp(-ratio * ratio);
    a(i, 2) = s;
    b(i) = d.magnitude[static_cast<std::size_t>(i)];
  }
  const auto fit = solve_least_squares(a, b);
  if (!fit.status) return false;
  p.resize(4);
  p << fit.x(0), fit.x(1), std::log(v_s), fit.x(2);
  sse = fit.sse;
  return true;
}

template <typename T>
Status fit_lugre_steady_branch(const DirectionSamples<T>& d, bool is_positive,
                               typename friction::LugreParams<T>::Branch& branch, T& rms,
                               int& iterations) {
  if (d.distinct_speeds() < kLugreSteadyMinDistinctSpeeds) {
    return Status::error(StatusCode::kInvalidInput, EHCTL_BRANCH_FIELD(is_positive, "v"),
                         "needs samples at >= 5 distinct speeds in this direction");
  }
  const T s_min = d.speed.front();
  const T s_max = d.speed.back();
  // v_s below s_min/3 puts every sample past exp(−9) of the drop; above s_max the drop
  // is an unresolved curvature. Outside this range the data cannot place v_s.
  const T v_s_low = s_min / T(3);
  const T v_s_high = s_max;

  std::vector<Vector<T>> starts;
  {
    constexpr int kScanPoints = 48;
    Vector<T> best, p;
    T best_sse = std::numeric_limits<T>::infinity(), sse = T(0);
    const T log_low = std::log(v_s_low), log_high = std::log(v_s_high);
    for (int i = 0; i < kScanPoints; ++i) {
      const T v_s = std::exp(log_low + (log_high - log_low) * T(i) / T(kScanPoints - 1));
      if (steady_linear_fit(d, v_s, p, sse) && sse < best_sse) best = p, best_sse = sse;
    }
    if (best.size() == 4) starts.push_back(best);
  }
  if (std::isfinite(branch.f_c) && std::isfinite(branch.f_s) && branch.v_s > T(0) &&
      std::isfinite(branch.v_s) && std::isfinite(branch.sigma2)) {
    Vector<T> p(4);
    p << branch.f_c, branch.f_s - branch.f_c, std::log(branch.v_s), branch.sigma2;
    starts.push_back(p);
  }

  LmResult<T> best;
  for (const Vector<T>& start : starts) {
    const LmResult<T> result = levenberg_marquardt<T>(SteadyCurve<T>{d}, start);
    if (result.converged && result.sse < best.sse) best = result;
  }
  if (!best.converged) {
    return Status::error(StatusCode::kNotConverged, EHCTL_BRANCH_FIELD(is_positive, "v_s"),
                         "Levenberg-Marquardt did not converge from any start");
  }
  branch.f_c = best.parameters(0);
  branch.f_s = best.parameters(0) + best.parameters(1);
  branch.v_s = std::exp(best.parameters(2));
  branch.sigma2 = best.parameters(3);
  rms = std::sqrt(best.sse / static_cast<T>(d.size()));
  iterations = best.iterations;
  if (best.parameters(1) < T(0)) {
    return Status::error(StatusCode::kOrdering, EHCTL_BRANCH_FIELD(is_positive, "f_s"),
                         "fitted f_s < f_c: the data show no Stribeck drop");
  }
  if (!(branch.v_s >= v_s_low && branch.v_s <= v_s_high)) {
    return Status::error(StatusCode::kOutOfRange, EHCTL_BRANCH_FIELD(is_positive, "v_s"),
                         "fitted v_s outside [min speed/3, max speed]: the data do not resolve it");
  }
  return branch.validate(is_positive);
}

}  // namespace internal

/// Fit both directions; see the file comment. `v` [m/s or rad/s], `f` [N or N·m],
/// n rows; `initial` is an extra LM start and the source of sigma0, sigma1.
template <typename T>
LugreSteadyFit<T> fit_lugre_steady(
    const T* v, const T* f, std::size_t n,
    const friction::LugreParams<T>& initial = friction::LugreParams<T>{}) {
  LugreSteadyFit<T> out;
  out.params = initial;
  internal::DirectionSamples<T> positive, negative;
  out.status = internal::split_by_direction(v, f, n, positive, negative);
  if (!out.status) return out;
  out.status = internal::fit_lugre_steady_branch(
      positive, true, out.params.positive, out.rms_residual_positive, out.iterations_positive);
  if (!out.status) return out;
  out.status = internal::fit_lugre_steady_branch(
      negative, false, out.params.negative, out.rms_residual_negative, out.iterations_negative);
  return out;
}

}  // namespace ehctl::identification
