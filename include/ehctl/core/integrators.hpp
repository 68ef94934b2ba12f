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
///
/// @code
///   auto f = [](double t, double x) { return -x; };
///   double x = 1.0;
///   x = ehctl::rk4_step(f, 0.0, x, 1e-3);
/// @endcode

#include <cmath>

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

}  // namespace ehctl
