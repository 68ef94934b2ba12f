#pragma once
/// @file
/// A small Levenberg–Marquardt solver for the nonlinear friction fits. Not public API.
///
/// Marquardt's scaling (D = largest column norms of J seen so far, as in MINPACK)
/// makes the iteration invariant to the units of the parameters; each step solves
/// the damped problem `min ‖J·δ + r‖² + λ‖D·δ‖²` by QR of the stacked matrix
/// `[J; √λ·D]`, not by the normal equations, so float keeps its digits.
///
/// Converged means at the least-squares optimum to working precision, not "close":
/// the gradient test is MINPACK's scale-free cosine between r and each column of J,
/// and a step is only small enough when it is at the rounding level of the
/// parameters. A run that stalls before either is reported as not converged.

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "ehctl/identification/least_squares.hpp"

namespace ehctl::identification::internal {

template <typename T>
struct LmResult {
  bool converged = false;
  Vector<T> parameters;
  T sse = std::numeric_limits<T>::infinity();
  int iterations = 0;  ///< accepted steps
};

template <typename T>
struct LmTolerances {
  // Cosine |J_jᵀr|/(‖J_j‖·‖r‖): at the optimum it sits at the rounding floor,
  // ~eps·sqrt(n)·cond; 1e4·eps leaves that room in float and double alike.
  T gradient = T(1e4) * std::numeric_limits<T>::epsilon();
  // Relative scaled step: a few hundred ulps of the parameters.
  T step = T(1e3) * std::numeric_limits<T>::epsilon();
  int max_iterations = 200;
};

/// `model(p, r, J)` fills residuals r (n) and Jacobian J (n×m) at p and returns false
/// when p is outside its domain (e.g. non-finite output); such a step is rejected.
template <typename T, typename Model>
LmResult<T> levenberg_marquardt(Model&& model, Vector<T> p, const LmTolerances<T>& tol = {}) {
  LmResult<T> out;
  const Eigen::Index m = p.size();
  Vector<T> r;
  Matrix<T> jac;
  if (!model(p, r, jac)) return out;
  const Eigen::Index n = r.size();
  T sse = r.squaredNorm();
  Vector<T> scale = Vector<T>::Zero(m);
  T lambda = T(1e-3);
  int rejected_in_row = 0;
  Vector<T> r_trial;
  Matrix<T> jac_trial;
  Matrix<T> stacked(n + m, m);
  Vector<T> rhs = Vector<T>::Zero(n + m);
  auto finish = [&](bool converged) {
    out.converged = converged;
    out.parameters = p;
    out.sse = sse;
    return out;
  };
  while (out.iterations < tol.max_iterations) {
    if (sse == T(0)) return finish(true);
    const T r_norm = std::sqrt(sse);
    T cosine = T(0);
    for (Eigen::Index j = 0; j < m; ++j) {
      const T col_norm = jac.col(j).norm();
      scale(j) = std::max(scale(j), col_norm);
      if (col_norm > T(0))
        cosine = std::max(cosine, std::abs(jac.col(j).dot(r)) / (col_norm * r_norm));
    }
    if (cosine <= tol.gradient) return finish(true);
    for (Eigen::Index j = 0; j < m; ++j) {
      if (!(scale(j) > T(0))) scale(j) = T(1);  // a parameter the data do not see yet
    }

    stacked.topRows(n) = jac;
    stacked.bottomRows(m) = (std::sqrt(lambda) * scale).asDiagonal();
    rhs.head(n) = -r;
    const Vector<T> step = Eigen::HouseholderQR<Matrix<T>>(stacked).solve(rhs);
    const Vector<T> p_trial = p + step;
    const T step_size = scale.cwiseProduct(step).norm();
    const T p_size = scale.cwiseProduct(p).norm();
    const bool valid = step.allFinite() && model(p_trial, r_trial, jac_trial);
    const T sse_trial = valid ? r_trial.squaredNorm() : std::numeric_limits<T>::infinity();

    if (sse_trial <= sse) {
      p = p_trial;
      r.swap(r_trial);
      jac.swap(jac_trial);
      const T decrease = sse - sse_trial;
      sse = sse_trial;
      ++out.iterations;
      rejected_in_row = 0;
      lambda = std::max(lambda / T(5), std::numeric_limits<T>::min());
      // A step at the rounding level of p, or one that no longer changes the SSE,
      // ends the search: a further step could not be told from rounding noise.
      if (step_size <= tol.step * (p_size + tol.step)) return finish(true);
      if (decrease <= std::numeric_limits<T>::epsilon() * sse &&
          step_size <= std::sqrt(tol.step) * p_size)
        return finish(true);
    } else {
      lambda *= T(4);
      // With λ this large the step is a vanishing gradient step; failing to descend
      // along it means the SSE is flat to rounding: optimum if the gradient agrees.
      if (++rejected_in_row > 60 || !(lambda < std::numeric_limits<T>::max() / T(16)))
        return finish(cosine <= std::sqrt(tol.gradient));
    }
  }
  return finish(false);
}

}  // namespace ehctl::identification::internal
