#pragma once
/// @file
/// Setup-time matrix checks shared by the estimation Params::validate() bodies.
/// Fixed-size Eigen types only, so nothing here allocates.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "ehctl/core/status.hpp"

namespace ehctl::estimation::internal {

// Tolerances are relative to the matrix's own magnitude: covariances in SI units
// range from ~1e-12 (m² of a pedal stroke) to ~1e6, so an absolute tolerance would
// accept garbage for one and reject good data for the other. 1000·eps leaves room
// for the rounding of a user's G·Gᵀ·σ² without letting a typo through.
template <typename T>
constexpr T relative_tolerance() {
  return T(1000) * std::numeric_limits<T>::epsilon();
}

template <typename Derived>
typename Derived::Scalar max_abs(const Eigen::MatrixBase<Derived>& m) {
  return m.cwiseAbs().maxCoeff();
}

template <typename Derived>
bool is_symmetric(const Eigen::MatrixBase<Derived>& m) {
  using T = typename Derived::Scalar;
  const T scale = max_abs(m);
  return max_abs(m - m.transpose()) <= relative_tolerance<T>() * scale;
}

/// Smallest eigenvalue >= −tol·(largest |eigenvalue|). Requires a symmetric `m`.
/// 2×2 and 3×3 take Eigen's closed-form eigenvalues (accurate to a few eps of the
/// largest, far inside the tolerance): the iterative solver costs seconds of compile
/// time in every translation unit that builds a filter.
template <typename Derived>
bool is_positive_semidefinite(const Eigen::MatrixBase<Derived>& m) {
  using Matrix = typename Derived::PlainObject;
  using T = typename Derived::Scalar;
  constexpr int kSize = Matrix::RowsAtCompileTime;
  Eigen::SelfAdjointEigenSolver<Matrix> solver;
  if constexpr (kSize == 2 || kSize == 3) {
    solver.computeDirect(m.eval(), Eigen::EigenvaluesOnly);
  } else {
    solver.compute(m.eval(), Eigen::EigenvaluesOnly);
  }
  if (solver.info() != Eigen::Success) return false;
  const auto& eig = solver.eigenvalues();
  const T scale = eig.cwiseAbs().maxCoeff();
  return eig.minCoeff() >= -relative_tolerance<T>() * scale;
}

template <typename Derived>
bool is_positive_definite(const Eigen::MatrixBase<Derived>& m) {
  using Matrix = typename Derived::PlainObject;
  const Eigen::LLT<Matrix> llt(m.eval());
  return llt.info() == Eigen::Success;
}

template <typename Derived>
Status finite_matrix(const Eigen::MatrixBase<Derived>& m, const char* field) {
  return m.allFinite() ? Status::ok()
                       : Status::error(StatusCode::kNotFinite, field, "every entry must be finite");
}

/// Finite, symmetric and positive semi-definite (a covariance).
template <typename Derived>
Status covariance(const Eigen::MatrixBase<Derived>& m, const char* field) {
  EHCTL_RETURN_IF_ERROR(finite_matrix(m, field));
  if (!is_symmetric(m)) return Status::error(StatusCode::kInvalidInput, field, "must be symmetric");
  if (!is_positive_semidefinite(m)) {
    return Status::error(StatusCode::kOutOfRange, field, "must be positive semi-definite");
  }
  return Status::ok();
}

/// Force exact symmetry; rounding in F·P·Fᵀ otherwise lets P drift asymmetric over
/// thousands of steps.
template <typename Matrix>
void symmetrize(Matrix& m) {
  using T = typename Matrix::Scalar;
  m = (T(0.5) * (m + m.transpose())).eval();
}

}  // namespace ehctl::estimation::internal
