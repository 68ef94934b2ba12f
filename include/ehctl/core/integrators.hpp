#pragma once
/// @file
/// Fixed-step integrators for `dx/dt = f(t, x)`.
///
/// `X` is a scalar or a fixed-size Eigen vector; with fixed sizes nothing here
/// allocates. Where each is safe (h = step, λ = eigenvalue of the Jacobian):
/// - `euler_step`: first order; stable only for |1 + hλ| < 1 (real λ < 0:
///   h < 2/|λ|). Use for non-stiff, slowly varying states or for tests.
/// - `rk4_step`: fourth order; real-axis stability h·|λ| < 2.785. The default for
///   mechanical and hydraulic states with a sub-step well inside that bound.
/// - `exponential_step`: exact for `dx/dt = a − b·x` with a, b held over the step;
///   unconditionally stable for any b >= 0. Use for stiff first-order states such
///   as a LuGre bristle (b up to ~1e7 1/s) or a spool lag.
/// - `rosenbrock_step`: second order, linearly implicit in a block of "stiff" states
///   (see there); L-stable on the modes that block carries, explicit on the rest.
///   For a vector state whose fast modes (pressures of small oil volumes) would hold
///   an explicit method to sub-steps far below the time scale of interest.
/// - `rosenbrock_held_step`: the same ROS2 step with a full Jacobian the caller holds
///   over several steps (`HeldJacobian`, `hold_jacobian`): for a plant whose stiff
///   states are driven by many others, so that every coupling is implicit.
/// - `integration_step`: the one entry point a plant calls, RK4 or Rosenbrock as its
///   `IntegrationParams` say.
///
/// @code
///   auto f = [](double t, double x) { return -x; };
///   double x = 1.0;
///   x = ehctl::rk4_step(f, 0.0, x, 1e-3);
/// @endcode

#include <Eigen/Core>
#include <Eigen/LU>  // PartialPivLU, inverse()
#include <cmath>
#include <limits>
#include <type_traits>

#include "ehctl/core/fields.hpp"
#include "ehctl/core/status.hpp"

namespace ehctl {

template <typename F, typename T, typename X>
X euler_step(F&& f, T t, const X& x, T h) {
  return x + h * f(t, x);
}

template <typename F, typename T, typename X>
X rk4_step(F&& f, T t, const X& x, T h) {
  const T half = h / T(2);
  const X k1 = f(t, x);
  const X k2 = f(t + half, X(x + half * k1));
  const X k3 = f(t + half, X(x + half * k2));
  const X k4 = f(t + h, X(x + h * k3));
  return x + (h / T(6)) * (k1 + T(2) * k2 + T(2) * k3 + k4);
}

/// Exact step of `dx/dt = a − b·x` over `h` with a, b constant, b >= 0:
/// `x(h) = x_inf + (x − x_inf)·e^{−b·h}`, `x_inf = a/b`; for b·h tiny it falls back
/// to the series `x + h·(a − b·x)·(1 − b·h/2)` to avoid cancellation in a/b.
template <typename T>
T exponential_step(T x, T a, T b, T h) {
  const T bh = b * h;
  if (bh < T(1e-6)) return x + h * (a - b * x) * (T(1) - bh / T(2));
  const T x_inf = a / b;
  // Two forms of the same solution, each free of cancellation in its range: for
  // small b·h, -expm1 keeps (1 − e^{−bh}) exact; for large b·h the state is
  // essentially x_inf and must not be computed as x − (x − x_inf).
  if (bh < T(0.5)) return x + (x_inf - x) * (-std::expm1(-bh));
  return x_inf + (x - x_inf) * std::exp(-bh);
}

/// The contiguous block of states a `rosenbrock_step` treats implicitly:
/// x(first) .. x(first + count − 1).
struct StiffBlock {
  int first = 0;
  int count = 0;
};

namespace integrators_detail {

// rosenbrock_step for a stiff block of M states, all sizes fixed at compile time.
// rosenbrock_step for a stiff block of M >= 1 states, all sizes fixed at compile time.
template <int M, typename F, typename T, typename X>
X rosenbrock_linearised(F& f, T t, const X& x, T h, int first) {
  constexpr int kN = X::RowsAtCompileTime;
  using Columns = Eigen::Matrix<T, kN, M>;
  using Square = Eigen::Matrix<T, M, M>;
  const T gamma = T(1) + T(1) / std::sqrt(T(2));
  const X f0 = f(t, x);
  // Forward differences with a step scaled to the state and to its change over h.
  const T root_eps = std::sqrt(std::numeric_limits<T>::epsilon());
  Columns jac;
  for (int c = 0; c < M; ++c) {
    const int j = first + c;
    T delta = root_eps * std::max(std::abs(x(j)), std::abs(h * f0(j)));
    if (!(delta > T(0))) delta = root_eps;
    X shifted = x;
    shifted(j) += delta;
    delta = shifted(j) - x(j);  // the step actually taken in floating point
    jac.col(c) = (f(t, shifted) - f0) / delta;
  }
  const Square w =
      Square::Identity() - gamma * h * jac.template middleRows<M>(first);
  // Up to 4×4 Eigen inverts in closed form (cofactors), cheaper than an LU here; W is
  // close to I for the sub-steps plants use (γh·|λ| of order 1..100).
  using Solver = std::conditional_t<(M <= 4), Square, Eigen::PartialPivLU<Square>>;
  Solver solver;
  if constexpr (M <= 4) solver = w.inverse();
  else solver.compute(w);
  const auto solve = [&](const X& r) -> X {
    const Eigen::Matrix<T, M, 1> rs = r.template segment<M>(first);
    if constexpr (M <= 4) return r + gamma * h * (jac * (solver * rs));
    else return r + gamma * h * (jac * solver.solve(rs));
  };
  const X k1 = solve(f0);
  const X k2 = solve(X(f(t + h, X(x + h * k1)) - T(2) * k1));
  return x + h * (T(1.5) * k1 + T(0.5) * k2);
}

template <int M, typename F, typename T, typename X>
X rosenbrock_block(F& f, T t, const X& x, T h, int first) {
  if constexpr (M == 0) {  // no implicit block: ROS2 reduces to Heun's method
    (void)first;
    const X f0 = f(t, x);
    return x + (h / T(2)) * (f0 + f(t + h, X(x + h * f0)));
  } else {
    return rosenbrock_linearised<M>(f, t, x, h, first);
  }
}

template <int M, typename F, typename T, typename X>
X rosenbrock_dispatch(F& f, T t, const X& x, T h, StiffBlock stiff) {
  if constexpr (M <= 0) {
    (void)stiff;
    return rosenbrock_block<0>(f, t, x, h, 0);
  } else {
    if (stiff.count == M) return rosenbrock_block<M>(f, t, x, h, stiff.first);
    return rosenbrock_dispatch<M - 1>(f, t, x, h, stiff);
  }
}

}  // namespace integrators_detail

/// One step of ROS2 (Verwer, Spee, Blom & Hundsdorfer 1999, SIAM J. Sci. Comput.
/// 20(4)), a two-stage Rosenbrock-W method with γ = 1 + 1/√2:
///   `W·k1 = f(t, x)`,  `W·k2 = f(t + h, x + h·k1) − 2·k1`,
///   `x(t + h) = x + h·(3/2·k1 + 1/2·k2)`,  `W = I − γ·h·J`.
/// It is second order for ANY matrix J (a W-method), so J may be an approximation:
/// here it holds only the columns of the stiff block, ∂f/∂x(j) by forward
/// differences, the other columns zero. The stiff block's modes are then taken
/// implicitly (L-stable for an exact J: a mode with h·|λ| ≫ 1 is damped, not
/// amplified), the remaining states explicitly (as a two-stage explicit method: keep
/// h·|λ| ≲ 1 for their modes). With only `count` nonzero columns, W is inverted by
/// the Woodbury identity on a count×count system:
///   `W⁻¹·r = r + γh·J_s·(I − γh·J_ss)⁻¹·r_s`  (J_s: the block's columns, J_ss their
///   block rows, r_s = the block of r).
/// Cost: count + 2 evaluations of f and one count×count inverse; nothing allocates (X is a
/// fixed-size Eigen vector; `stiff` must lie inside it, count 0 gives an explicit
/// two-stage step).
/// Largest stiff block `rosenbrock_step` takes (one specialisation per size is
/// compiled, so the bound keeps the code of a 14-state plant small). A larger block
/// is a precondition violation: the step then falls back to the explicit two-stage
/// method (count 0).
inline constexpr int kMaxStiffBlock = 6;

template <typename F, typename T, typename X>
X rosenbrock_step(F&& f, T t, const X& x, T h, StiffBlock stiff) {
  constexpr int kN = X::RowsAtCompileTime;
  static_assert(kN > 0, "rosenbrock_step needs a fixed-size vector state");
  constexpr int kTop = kN < kMaxStiffBlock ? kN : kMaxStiffBlock;
  return integrators_detail::rosenbrock_dispatch<kTop>(f, t, x, h, stiff);
}

/// A stiff block known at compile time: x(First) .. x(First + Count − 1).
template <int First, int Count>
struct FixedStiffBlock {};

/// `rosenbrock_step` for a block fixed at compile time: the same arithmetic as the
/// StiffBlock{First, Count} call, but only this block size's step is compiled, not one
/// per size up to kMaxStiffBlock (each is a few seconds of compile time per plant
/// and scalar).
template <typename F, typename T, typename X, int First, int Count>
X rosenbrock_step(F&& f, T t, const X& x, T h, FixedStiffBlock<First, Count>) {
  static_assert(X::RowsAtCompileTime > 0, "rosenbrock_step needs a fixed-size vector state");
  static_assert(First >= 0 && Count >= 0 && First + Count <= X::RowsAtCompileTime,
                "the stiff block must lie inside the state");
  static_assert(Count <= kMaxStiffBlock, "stiff block larger than kMaxStiffBlock");
  return integrators_detail::rosenbrock_block<Count>(f, t, x, h, First);
}

/// A Jacobian held over several `rosenbrock_held_step`s, with `W = I − γ·h·J`
/// factored for the step it was last used with. ROS2 is a W-method, so any J keeps it
/// second order and one J may serve many steps; what J must carry is every coupling
/// into the stiff states. A stiff state driven by a state whose column J lacks (a
/// piston pulled by the nut, a pressure fed by a moving piston) is otherwise taken as
/// implicit in itself but explicit in its input, and its lag behind that input comes
/// out wrong by a factor that grows with h·|λ| (1.33 at h·λ = 0.7, 3.6 at 4).
template <typename T, int N>
struct HeldJacobian {
  using Matrix = Eigen::Matrix<T, N, N>;
  Matrix jac = Matrix::Zero();
  Eigen::PartialPivLU<Matrix> lu;
  T factored_h = T(0);  ///< the step W is factored for; 0 = not factored
};

/// Columns 0 .. count−1 of ∂f/∂x at (t, x) by forward differences (f0 = f(t, x)), the
/// others zero, into `held` (its factorisation is then stale).
template <typename F, typename T, typename X, int N>
void hold_jacobian(F& f, T t, const X& x, const X& f0, T h, int count, HeldJacobian<T, N>& held) {
  const T root_eps = std::sqrt(std::numeric_limits<T>::epsilon());
  held.jac.setZero();
  for (int j = 0; j < count; ++j) {
    T delta = root_eps * std::max(std::abs(x(j)), std::abs(h * f0(j)));
    if (!(delta > T(0))) delta = root_eps;
    X shifted = x;
    shifted(j) += delta;
    delta = shifted(j) - x(j);  // the step actually taken in floating point
    held.jac.col(j) = (f(t, shifted) - f0) / delta;
  }
  held.factored_h = T(0);
}

/// One ROS2 step (see rosenbrock_step) with the held Jacobian; f0 = f(t, x). Costs
/// one more evaluation of f and, when h changed, one N×N LU factorisation.
template <typename F, typename T, typename X, int N>
X rosenbrock_held_step(F& f, T t, const X& x, const X& f0, T h, HeldJacobian<T, N>& held) {
  const T gamma = T(1) + T(1) / std::sqrt(T(2));
  if (held.factored_h != h) {
    held.lu.compute(HeldJacobian<T, N>::Matrix::Identity() - gamma * h * held.jac);
    held.factored_h = h;
  }
  const X k1 = held.lu.solve(f0);
  const X k2 = held.lu.solve(X(f(t + h, X(x + h * k1)) - T(2) * k1));
  return x + h * (T(1.5) * k1 + T(0.5) * k2);
}

/// How a plant advances its state between ticks.
enum class IntegrationMethod : int {
  kRk4 = 0,         ///< classical RK4 with the plant's `substeps` per tick: the reference
  kRosenbrock = 1,  ///< `rosenbrock_step`, stiff hydraulic block implicit, fewer sub-steps
};
inline constexpr const char* kIntegrationMethodNames[] = {"rk4", "rosenbrock"};
constexpr EnumNames enum_names(IntegrationMethod) { return {kIntegrationMethodNames, 2}; }

/// The integration choice of a plant: the method and the Rosenbrock sub-step count
/// (RK4 keeps the plant's own `substeps`, whose value each plant derives from its
/// fastest mode).
struct IntegrationParams {
  IntegrationMethod method = IntegrationMethod::kRk4;
  /// Rosenbrock sub-steps per tick [-]; the plant sets its default.
  int rosenbrock_substeps = 1;

  /// Sub-steps per tick for the chosen method, given the plant's RK4 count.
  int substeps(int rk4_substeps) const {
    return method == IntegrationMethod::kRk4 ? rk4_substeps : rosenbrock_substeps;
  }

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    EHCTL_FIELD(v, self, method, "plant integrator: rk4 (reference) or rosenbrock", "-",
                "integrators.hpp");
    EHCTL_FIELD(v, self, rosenbrock_substeps, "Rosenbrock sub-steps per tick", "-",
                "accuracy against rk4 (docs/integration.md)");
  }

  Status validate() const {
    if (static_cast<int>(method) < 0 || static_cast<int>(method) > 1)
      return Status::error(StatusCode::kOutOfRange, "method", "must be rk4 or rosenbrock");
    if (rosenbrock_substeps < 1 || rosenbrock_substeps > 100000)  // a tick's work stays finite
      return Status::error(StatusCode::kOutOfRange, "rosenbrock_substeps",
                           "must be in [1, 100000]");
    return Status::ok();
  }
};

/// One sub-step of `dx/dt = f(t, x)` by the method of `params`; `stiff` is the block
/// a Rosenbrock step takes implicitly (RK4 ignores it): a `StiffBlock` (a braced
/// `{first, count}` is one) or a `FixedStiffBlock`.
template <typename F, typename T, typename X, typename Block = StiffBlock>
X integration_step(const IntegrationParams& params, F&& f, T t, const X& x, T h, Block stiff) {
  if (params.method == IntegrationMethod::kRosenbrock) return rosenbrock_step(f, t, x, h, stiff);
  return rk4_step(f, t, x, h);
}

}  // namespace ehctl
