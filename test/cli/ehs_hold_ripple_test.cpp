// The hold-ripple and reversal figures of `ehctl reproduce ehs` against traces whose
// answer is known by hand.
#include "sim/ehs_hold_ripple.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kArea = 1e-3;  // m²: 1 Pa of p1 − p2 is 1 mN

// A square of 300 N / 3000 N (pressure force), level changing every 3 s, 12 s at 1 kHz,
// plus a sine of amplitude `ripple_n` at `hz`.
ehctl::sim::EhsTrace square_trace(double ripple_n, double hz) {
  ehctl::sim::EhsTrace tr;
  for (int k = 0; k <= 12000; ++k) {
    const double t = k * 1e-3;  // as the scenario stamps its samples
    const bool high = (k / 3000) % 2 == 1;
    const double force = (high ? 3000.0 : 300.0) + ripple_n * std::sin(2 * kPi * hz * t);
    tr.t_s.push_back(t);
    tr.p1_pa.push_back(force / kArea);
    tr.p2_pa.push_back(0);
  }
  return tr;
}

// No ripple: every sample of a hold equals its window's mean. The steps themselves must
// not count (a centred window reaching across the next step did, 12 N rms on paper B's
// 2700 N square).
TEST(EhsHoldRipple, APureSquareHasNone) {
  EXPECT_NEAR(ehctl::sim::ehs_hold_ripple_n(square_trace(0, 0), kArea, 3.0), 0.0, 1e-9);
}

// A 250 Hz sine (4 samples a period) passes the 21-sample mean's high-pass almost
// whole: the mean of 21 samples of it is the sine times sin(21·π/4)/(21·sin(π/4)) at the
// centre sample, so the residual's rms is A·(1 − that)/√2.
TEST(EhsHoldRipple, ASineRippleByHand) {
  const double a = 5.0;
  const double leak = std::sin(21 * kPi / 4) / (21 * std::sin(kPi / 4));  // −1/21
  const double expected = a * (1 - leak) / std::sqrt(2.0);
  EXPECT_NEAR(ehctl::sim::ehs_hold_ripple_n(square_trace(a, 250), kArea, 3.0), expected,
              1e-3 * expected);
}

TEST(EhsHoldRipple, NoQualifyingSampleIsNaN) {
  EXPECT_TRUE(std::isnan(ehctl::sim::ehs_hold_ripple_n(square_trace(0, 0), kArea, 3.0, 3.5)));
}

// Over a whole run the steps count: each of those at 3, 6 and 9 s leaves 10 samples
// before and 10 after it whose window straddles it, with a residual of the 2700 N step
// times the window's share beyond it (j/21, j = 1..10, on both sides); the last window
// (centred 10 samples before the end) reaches the 12 s sample, low again: 1/21 of it.
TEST(EhsForceRipple, AWholeRunScoresTheSteps) {
  const auto tr = square_trace(0, 0);
  double per_step = 0;
  for (int j = 1; j <= 10; ++j) per_step += 2 * std::pow(2700.0 * j / 21, 2);
  const double sum = 3 * per_step + std::pow(2700.0 / 21, 2);
  const double samples = 12001 - 1000 - 10;  // from 1 s to the last full window
  EXPECT_NEAR(ehctl::sim::ehs_force_ripple_n(tr, kArea), std::sqrt(sum / samples), 1e-6);
}

TEST(EhsValveAtLimit, ShareOfSaturatedTicksAfterTheSettle) {
  ehctl::sim::EhsTrace tr;
  tr.t_s = {0.0, 1.0, 1.001, 1.002, 1.003};
  tr.valve_command = {1.0, 1.0, -1.0, 0.5, -0.999};  // the first is before the settle
  EXPECT_DOUBLE_EQ(ehctl::sim::ehs_valve_at_limit_share(tr), 0.5);
}

TEST(EhsVelocityReversals, CountsSwingsBeyondTheThreshold) {
  ehctl::sim::EhsTrace tr;
  // +, dither inside ±1 mm/s, +, −, −, dither, + : two reversals
  tr.velocity_m_s = {2e-3, 0.5e-3, -0.5e-3, 3e-3, -2e-3, -4e-3, 0.2e-3, 1.5e-3};
  EXPECT_EQ(ehctl::sim::ehs_velocity_reversals(tr), 2);
}

}  // namespace
