#pragma once
/// @file
/// Fit of the LuGre bristle parameters σ0 [N/m or N·m/rad] and σ1 [N·s/m or
/// N·m·s/rad] per direction from constant-acceleration start-up runs (paper B §3.2),
/// with the steady-state part (f_c, f_s, v_s, σ2) already known:
///
///   `dz/dt = v − σ0·|v|·z/g(v)`,  `F = σ0·z + σ1·dz/dt + σ2·v`.
///
/// Data: rows (t [s], v [m/s or rad/s], F [N or N·m], run id). Each run is a block of
/// contiguous rows with strictly increasing t, starting at rest with z = 0; its
/// direction is the sign of the sum of its velocities, and it informs that
/// direction's σ0, σ1 only. Along each run `friction::Lugre<T>` is simulated as its
/// `step()` defines: F at t_k from z(t_k) and v_k, then z stepped over t_{k+1} − t_k
/// with the velocity held at (v_k + v_{k+1})/2, the interval's midpoint value of a
/// smooth velocity (holding v_k would lag z by half a sample, see `simulate`). (Samples of the opposite sign inside a run use the other branch
/// from `steady`.)
///
/// Method. z does not depend on σ1 and F is linear in it, so for each σ0 the best
/// σ1 >= 0 is a one-line projection; a log scan of σ0 over 1e2…1e10 with that
/// projection gives a global start, and Levenberg–Marquardt on (ln σ0, σ1), with
/// exact sensitivities ∂z/∂σ0 carried along the simulation, refines it to the
/// least-squares optimum. When the optimum wants σ1 < 0, σ1 is fixed at 0 and
/// ln σ0 alone is refined (the bound is then active).
///
/// What the data can tell: σ0 is the pre-sliding stiffness and is well determined;
/// σ1 only acts through dz/dt, which is large only in the short pre-sliding phase at
/// low speed, so σ1 is far less certain (see the tests for numbers).
///
/// Setup-time code: allocates (std::vector, dynamic Eigen); not for the control loop.
///
/// @code
///   const auto steady = ehctl::identification::fit_lugre_steady(v_ss, f_ss, n_ss);
///   const auto fit = ehctl::identification::fit_lugre_dynamic(t, v, f, run, n, steady.params);
///   if (fit.status) { const ehctl::friction::Lugred model(fit.params); }
/// @endcode

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "ehctl/core/status.hpp"
#include "ehctl/friction/lugre.hpp"
#include "ehctl/identification/internal/levenberg_marquardt.hpp"
#include "ehctl/identification/least_squares.hpp"

namespace ehctl::identification {

template <typename T>
struct LugreDynamicFit {
  Status status;                    ///< ok, or the field and rule that failed
  friction::LugreParams<T> params;  ///< steady part from `steady`; sigma0, sigma1 fitted
  T rms_residual_positive = T(0);   ///< RMS of simulated − measured F, positive runs [N or N·m]
  T rms_residual_negative = T(0);   ///< same for negative runs
};

namespace internal {

struct RunRange {
  std::size_t begin, end;  // rows [begin, end)
};

template <typename T>
struct StartupData {
  const T* t;
  const T* v;
  const T* f;
  std::vector<RunRange> runs;  // of one direction
  std::size_t rows = 0;
};

/// Simulated force along every run, with ∂F/∂σ0 and ∂F/∂σ1 of the fitted branch.
template <typename T>
struct StartupSimulation {
  const StartupData<T>& data;
  friction::LugreParams<T> params;  // the fitted branch's σ0, σ1 are overwritten per call
  bool positive;

  typename friction::LugreParams<T>::Branch& fitted() {
    return positive ? params.positive : params.negative;
  }

  /// Residuals r = F_sim − F and, if asked, columns d r/d ln σ0 and d r/d σ1.
  bool simulate(T sigma0, T sigma1, Vector<T>& r, Vector<T>* d_log_sigma0, Vector<T>* d_sigma1) {
    fitted().sigma0 = sigma0;
    fitted().sigma1 = sigma1;
    const friction::Lugre<T> model(params);
    if (!model.status()) return false;
    const auto* fitted_branch = positive ? &model.params().positive : &model.params().negative;
    const auto rows = static_cast<Eigen::Index>(data.rows);
    r.resize(rows);
    if (d_log_sigma0) d_log_sigma0->resize(rows);
    if (d_sigma1) d_sigma1->resize(rows);
    Eigen::Index row = 0;
    for (const RunRange& run : data.runs) {
      auto state = model.initial_state();
      T dz_dsigma0 = T(0);
      for (std::size_t k = run.begin; k < run.end; ++k, ++row) {
        const T v = data.v[k];
        const auto& b = model.branch(state, v);
        const bool is_fitted = &b == fitted_branch;
        const T rate = b.sigma0 * std::abs(v) / b.g(v);  // b in dz/dt = v − rate·z
        const T z_dot = v - rate * state.z;
        r(row) = model.force(state, v) - data.f[k];
        if (d_log_sigma0) {
          // F = σ0·z + σ1·(v − rate·z) + σ2·v, rate ∝ σ0.
          T dforce = b.sigma0 * dz_dsigma0 - b.sigma1 * rate * dz_dsigma0;
          if (is_fitted) dforce += state.z - b.sigma1 * rate / b.sigma0 * state.z;
          (*d_log_sigma0)(row) = sigma0 * dforce;
        }
        if (d_sigma1) (*d_sigma1)(row) = is_fitted ? z_dot : T(0);
        if (k + 1 < run.end) {
          const T h = data.t[k + 1] - data.t[k];
          // Over the interval the velocity is held at the mean of its end samples (the
          // midpoint value of a smooth v(t)); holding v_k instead lags z by h/2, which
          // costs σ0·h/2 of σ1 (1000 N·s/m at 2e6 N/m and 1 ms).
          const T v_hold = (v + data.v[k + 1]) / T(2);
          const auto& bh = model.branch(state, v_hold);
          const T rate_hold = bh.sigma0 * std::abs(v_hold) / bh.g(v_hold);
          // Sensitivity of z_{k+1} = z_inf + (z − z_inf)·e^{−rate·h}, z_inf = v/rate.
          if (d_log_sigma0 && v_hold != T(0)) {
            const T decay = std::exp(-rate_hold * h);
            T next = dz_dsigma0 * decay;
            if (&bh == fitted_branch) {
              const T z_inf = v_hold / rate_hold;
              next += -(z_inf / bh.sigma0) * (T(1) - decay) -
                      (state.z - z_inf) * decay * h * rate_hold / bh.sigma0;
            }
            dz_dsigma0 = next;
          }
          model.step(state, v_hold, h);
        }
      }
    }
    return r.allFinite();
  }

  /// Best σ1 >= 0 for a given σ0 (F is linear in σ1), and the SSE there.
  bool project_sigma1(T sigma0, T& sigma1, T& sse) {
    Vector<T> r0, z_dot;
    if (!simulate(sigma0, T(0), r0, nullptr, &z_dot)) return false;
    const T zz = z_dot.squaredNorm();
    sigma1 = zz > T(0) ? std::max(T(0), -z_dot.dot(r0) / zz) : T(0);
    sse = (r0 + sigma1 * z_dot).squaredNorm();
    return std::isfinite(sse);
  }
};

template <typename T>
Status fit_lugre_dynamic_branch(const StartupData<T>& data, bool is_positive,
                                const friction::LugreParams<T>& steady,
                                typename friction::LugreParams<T>::Branch& branch, T& rms) {
  if (data.runs.empty()) {
    return Status::error(StatusCode::kInvalidInput, EHCTL_BRANCH_FIELD(is_positive, "run"),
                         "needs at least one start-up run in this direction");
  }
  StartupSimulation<T> sim{data, steady, is_positive};

  constexpr int kScanPoints = 41;  // 1e2 … 1e10, five points per decade
  T best_log_sigma0 = T(0), best_sigma1 = T(0), best_sse = std::numeric_limits<T>::infinity();
  for (int i = 0; i < kScanPoints; ++i) {
    const T log_sigma0 =
        std::log(T(1e2)) + (std::log(T(1e10)) - std::log(T(1e2))) * T(i) / T(kScanPoints - 1);
    T sigma1 = T(0), sse = T(0);
    if (sim.project_sigma1(std::exp(log_sigma0), sigma1, sse) && sse < best_sse) {
      best_log_sigma0 = log_sigma0, best_sigma1 = sigma1, best_sse = sse;
    }
  }
  if (!std::isfinite(best_sse)) {
    return Status::error(StatusCode::kNotConverged, EHCTL_BRANCH_FIELD(is_positive, "sigma0"),
                         "simulation is non-finite for every sigma0 tried");
  }

  auto both = [&](const Vector<T>& p, Vector<T>& r, Matrix<T>& jac) {
    Vector<T> d0, d1;
    if (!sim.simulate(std::exp(p(0)), p(1), r, &d0, &d1)) return false;
    jac.resize(r.size(), 2);
    jac.col(0) = d0;
    jac.col(1) = d1;
    return true;
  };
  auto stiffness_only = [&](const Vector<T>& p, Vector<T>& r, Matrix<T>& jac) {
    Vector<T> d0;
    if (!sim.simulate(std::exp(p(0)), T(0), r, &d0, nullptr)) return false;
    jac = d0;
    return true;
  };

  // The scan's clamped σ1 can be 0 at a grid σ0 even when the optimum has σ1 > 0, so
  // the free problem is always solved first; only an optimum below the bound makes
  // the bound active.
  Vector<T> start(2);
  start << best_log_sigma0, best_sigma1;
  LmResult<T> result = levenberg_marquardt<T>(both, start);
  // A free problem that does not converge (its start on the σ1 = 0 bound of the scan)
  // is solved on that bound too.
  if (!result.converged || result.parameters(1) < T(0)) {
    Vector<T> stiffness_start(1);
    stiffness_start << (result.converged ? result.parameters(0) : best_log_sigma0);
    result = levenberg_marquardt<T>(stiffness_only, stiffness_start);
    if (!result.converged) {
      // With σ1 on its bound the SSE in log σ0 can have kinks (branch switches of the
      // simulated bristle state) that stop Levenberg–Marquardt; a one-dimensional
      // golden-section search over ±1 decade of its start needs no derivative.
      const T golden = T(0.6180339887498949);
      T lo = stiffness_start(0) - std::log(T(10)), hi = stiffness_start(0) + std::log(T(10));
      Vector<T> r;
      auto sse_at = [&](T log_sigma0) {
        return sim.simulate(std::exp(log_sigma0), T(0), r, nullptr, nullptr)
                   ? r.squaredNorm()
                   : std::numeric_limits<T>::infinity();
      };
      T a = hi - golden * (hi - lo), b = lo + golden * (hi - lo);
      T fa = sse_at(a), fb = sse_at(b);
      for (int i = 0; i < 60; ++i) {
        if (fa < fb) {
          hi = b, b = a, fb = fa, a = hi - golden * (hi - lo), fa = sse_at(a);
        } else {
          lo = a, a = b, fa = fb, b = lo + golden * (hi - lo), fb = sse_at(b);
        }
      }
      const T best = fa < fb ? a : b;
      const T best_sse_1d = std::min(fa, fb);
      if (std::isfinite(best_sse_1d)) {
        result.converged = true;
        result.parameters = Vector<T>::Constant(1, best);
        result.sse = best_sse_1d;
      }
    }
    if (result.converged) {
      result.parameters.conservativeResize(2);
      result.parameters(1) = T(0);
    }
  }
  if (!result.converged) {
    return Status::error(StatusCode::kNotConverged, EHCTL_BRANCH_FIELD(is_positive, "sigma0"),
                         "Levenberg-Marquardt did not converge");
  }
  branch.sigma0 = std::exp(result.parameters(0));
  branch.sigma1 = result.parameters(1);
  rms = std::sqrt(result.sse / static_cast<T>(data.rows));
  return branch.validate(is_positive);
}

}  // namespace internal

/// Fit σ0, σ1 of both directions; see the file comment. Arrays of n rows: `t` [s],
/// `v` [m/s or rad/s], `f` [N or N·m], `run` ids.
template <typename T>
LugreDynamicFit<T> fit_lugre_dynamic(const T* t, const T* v, const T* f, const int* run,
                                     std::size_t n, const friction::LugreParams<T>& steady) {
  LugreDynamicFit<T> out;
  out.params = steady;
  out.status = steady.validate();
  if (!out.status) return out;
  auto fail = [&](StatusCode code, const char* field, const char* rule) {
    out.status = Status::error(code, field, rule);
    return out;
  };
  if (n == 0) return fail(StatusCode::kInvalidInput, "n", "must be > 0 (no samples)");
  if (!t || !v || !f || !run)
    return fail(StatusCode::kInvalidInput, "data", "pointers must not be null");

  internal::StartupData<T> positive{t, v, f, {}, 0}, negative{t, v, f, {}, 0};
  std::vector<int> seen_runs;
  std::size_t begin = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(t[i])) return fail(StatusCode::kNotFinite, "t", "must be finite");
    if (!std::isfinite(v[i])) return fail(StatusCode::kNotFinite, "v", "must be finite");
    if (!std::isfinite(f[i])) return fail(StatusCode::kNotFinite, "F", "must be finite");
    const bool run_ends = i + 1 == n || run[i + 1] != run[i];
    if (!run_ends && !(t[i + 1] > t[i])) {
      return fail(StatusCode::kInvalidInput, "t", "must increase strictly within a run");
    }
    if (!run_ends) continue;
    seen_runs.push_back(run[i]);
    if (i + 1 - begin < 2)
      return fail(StatusCode::kInvalidInput, "run", "each run needs >= 2 rows");
    T velocity_sum = T(0);
    for (std::size_t k = begin; k <= i; ++k) velocity_sum += v[k];
    if (velocity_sum == T(0)) return fail(StatusCode::kInvalidInput, "v", "a run has no motion");
    auto& direction = velocity_sum > T(0) ? positive : negative;
    direction.runs.push_back({begin, i + 1});
    direction.rows += i + 1 - begin;
    begin = i + 1;
  }
  // A run id seen at two run ends: its rows are split (sorted, n log n in the runs).
  std::sort(seen_runs.begin(), seen_runs.end());
  if (std::adjacent_find(seen_runs.begin(), seen_runs.end()) != seen_runs.end())
    return fail(StatusCode::kInvalidInput, "run", "rows of a run must be contiguous");
  out.status = internal::fit_lugre_dynamic_branch(positive, true, steady, out.params.positive,
                                                  out.rms_residual_positive);
  if (!out.status) return out;
  out.status = internal::fit_lugre_dynamic_branch(negative, false, steady, out.params.negative,
                                                  out.rms_residual_negative);
  return out;
}

}  // namespace ehctl::identification
