#include "ehctl/core/first_order.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

// Backward Euler on τ·ẏ + y = u with a unit step: y_k = 1 − a^k, a = τ/(τ + dt).
template <typename T>
void expect_closed_form_step_response() {
  const T tau = T(0.02), dt = T(1e-3);
  const double a = 0.02 / 0.021;
  T y = T(0);
  for (int k = 1; k <= 200; ++k) {
    y = ehctl::low_pass_step(y, T(1), tau, dt);
    EXPECT_NEAR(double(y), 1.0 - std::pow(a, k), 1e-5) << k;
  }
}

// A ramp x = v·t: the filtered rate obeys r_k = (τ·r_{k−1} + v·dt)/(τ + dt), so
// r_k = v·(1 − a^k) with a = τ/(τ + dt), converging to the slope v.
template <typename T>
void expect_ramp_rate_approaches_its_slope() {
  const T tau = T(5e-3), dt = T(1e-3), v = T(0.25);
  const double a = 5e-3 / 6e-3;
  T r = T(0);
  for (int k = 1; k <= 100; ++k) {
    r = ehctl::filtered_rate_step(r, v * dt, tau, dt);
    EXPECT_NEAR(double(r), 0.25 * (1.0 - std::pow(a, k)), 1e-6) << k;
  }
}

TEST(FirstOrder, LowPassStepResponseIsTheClosedForm) {
  expect_closed_form_step_response<double>();
  expect_closed_form_step_response<float>();
}

TEST(FirstOrder, FilteredRateOfARampApproachesItsSlope) {
  expect_ramp_rate_approaches_its_slope<double>();
  expect_ramp_rate_approaches_its_slope<float>();
}

TEST(FirstOrder, ZeroTimeConstantPassesTheInputThrough) {
  EXPECT_EQ(ehctl::low_pass_step(5.0, -3.0, 0.0, 1e-3), -3.0);
  EXPECT_EQ(ehctl::low_pass_step(5.0f, -3.0f, 0.0f, 1e-3f), -3.0f);
  // x_k − x_{k−1} = 2e-3 over dt = 1e-3: the plain difference quotient, 2 (to rounding)
  EXPECT_NEAR(ehctl::filtered_rate_step(7.0, 2e-3, 0.0, 1e-3), 2.0, 1e-12);
}

// A position that starts far from zero and then moves as a ramp: the first sample sets
// the origin (rate 0, not x_0/dt), then the rate follows r_k = v·(1 − a^(k−1)).
TEST(FirstOrder, FilteredDifferenceStartsAtRestOnItsFirstSample) {
  const double tau = 5e-3, dt = 1e-3, v = 0.25, x0 = 3.0, a = 5e-3 / 6e-3;
  ehctl::FilteredDifference<double> d;
  EXPECT_EQ(d.step(x0, tau, dt), 0.0);
  EXPECT_EQ(d.last, x0);
  for (int k = 1; k <= 50; ++k) {
    const double r = d.step(x0 + v * k * dt, tau, dt);
    EXPECT_NEAR(r, v * (1.0 - std::pow(a, k)), 1e-9) << k;
    EXPECT_EQ(r, d.rate);
  }
}
}  // namespace
