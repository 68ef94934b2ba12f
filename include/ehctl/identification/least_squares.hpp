#pragma once
/// @file
/// Small dense linear least squares for the identification fits:
/// `x = argmin ‖A·x − b‖²` by column-pivoting Householder QR.
///
/// QR rather than the normal equations `AᵀA·x = Aᵀb` because the latter square the
/// condition number, which costs float all of its digits on regressors such as
/// `[1, v, exp(−(v/v_s)²)]`. Columns are equilibrated to unit norm first, so that
/// the rank decision does not depend on the units of the regressors (N against m/s).
///
/// Setup-time code: allocates (dynamic Eigen matrices); not for the control loop.
///
/// @code
///   Eigen::MatrixXd a(n, 2);  a << ...;   // e.g. columns [1, |v|]
///   Eigen::VectorXd b(n);     b << ...;   // |F| [N]
///   const auto fit = ehctl::identification::solve_least_squares(a, b);
///   if (fit.status) use(fit.x(0), fit.x(1), fit.sse);
/// @endcode

#include <Eigen/Dense>
#include <cmath>
#include <type_traits>

#include "ehctl/core/status.hpp"

namespace ehctl::identification {

template <typename T>
using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
template <typename T>
using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;

template <typename T>
struct LeastSquaresSolution {
  Status status;  ///< ok, or why no unique solution exists
  Vector<T> x;    ///< minimiser (empty unless status is ok)
  T sse = T(0);   ///< ‖A·x − b‖², in the squared unit of b
};

/// Minimise ‖A·x − b‖². Needs rows >= cols >= 1, finite entries and full column rank.
template <typename DerivedA, typename DerivedB>
LeastSquaresSolution<typename DerivedA::Scalar> solve_least_squares(
    const Eigen::MatrixBase<DerivedA>& a, const Eigen::MatrixBase<DerivedB>& b) {
  using T = typename DerivedA::Scalar;
  static_assert(std::is_same<T, typename DerivedB::Scalar>::value, "A and b need one scalar");
  LeastSquaresSolution<T> out;
  if (a.cols() < 1) {
    out.status = Status::error(StatusCode::kInvalidInput, "A", "needs at least one column");
    return out;
  }
  if (b.cols() != 1 || b.rows() != a.rows()) {
    out.status = Status::error(StatusCode::kInvalidInput, "b", "must be a vector with A's rows");
    return out;
  }
  if (a.rows() < a.cols()) {
    out.status =
        Status::error(StatusCode::kInvalidInput, "A", "needs at least as many rows as columns");
    return out;
  }
  if (!a.allFinite()) {
    out.status = Status::error(StatusCode::kNotFinite, "A", "must be finite");
    return out;
  }
  if (!b.allFinite()) {
    out.status = Status::error(StatusCode::kNotFinite, "b", "must be finite");
    return out;
  }
  Vector<T> column_scale(a.cols());
  Matrix<T> scaled = a;
  for (Eigen::Index j = 0; j < a.cols(); ++j) {
    const T norm = scaled.col(j).norm();
    if (!(norm > T(0))) {
      out.status = Status::error(StatusCode::kInvalidInput, "A", "has an all-zero column");
      return out;
    }
    column_scale(j) = T(1) / norm;
    scaled.col(j) *= column_scale(j);
  }
  const Eigen::ColPivHouseholderQR<Matrix<T>> qr(scaled);
  if (qr.rank() < a.cols()) {
    out.status = Status::error(StatusCode::kInvalidInput, "A",
                               "columns are linearly dependent (too few distinct samples)");
    return out;
  }
  out.x = column_scale.cwiseProduct(qr.solve(b.derived().template cast<T>()).eval());
  out.sse = (a * out.x - b).squaredNorm();
  return out;
}

}  // namespace ehctl::identification
