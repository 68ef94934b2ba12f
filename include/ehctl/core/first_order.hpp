#pragma once
/// @file
/// One step of a first-order lag `τ·ẏ + y = u`, discretised by backward Euler:
/// `y_k = (τ·y_{k−1} + dt·u_k)/(τ + dt)`. Unconditionally stable, and with τ = 0 it
/// passes the input through. The controllers use it to smooth an encoder speed and to
/// take filtered differences (a rate estimate from position or error samples), where
/// `dt·u_k` is the sample difference `x_k − x_{k−1}` itself, so the quotient Δx/dt is
/// never formed.

namespace ehctl {

/// Low-pass `u` [any unit] with time constant `tau` [s] over `dt` [s]; tau + dt > 0.
template <typename T>
constexpr T low_pass_step(T previous, T input, T tau, T dt) {
  return (tau * previous + dt * input) / (tau + dt);
}

/// Rate of a sampled signal through the same lag: `increment` is x_k − x_{k−1}
/// (already scaled, if the caller wants a gain), the result is in [x]/s.
template <typename T>
constexpr T filtered_rate_step(T previous, T increment, T tau, T dt) {
  return (tau * previous + increment) / (tau + dt);
}

/// The rate of a sampled signal (an encoder position, say) kept in a caller's State:
/// filtered_rate_step on x_k − x_{k−1}, at rest on the first sample.
template <typename T>
struct FilteredDifference {
  T last = T(0);         ///< x_{k−1} [x]
  T rate = T(0);         ///< filtered rate [x]/s
  bool started = false;  ///< a first sample has been taken

  /// Take x_k [x]; returns the rate [x]/s. tau [s] >= 0, dt [s] > 0.
  constexpr T step(T x, T tau, T dt) {
    if (!started) {
      last = x;
      rate = T(0);
      started = true;
    }
    rate = filtered_rate_step(rate, x - last, tau, dt);
    last = x;
    return rate;
  }
};

}  // namespace ehctl
