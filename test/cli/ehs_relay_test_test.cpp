// The Ziegler–Nichols design of the EHS PID: relay analysis and gains against hand
// computation.
#include "sim/ehs_relay_test.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;

// A 50 Hz oscillation of 2 N amplitude around 1650 N, sampled at 1 kHz for 0.2 s.
TEST(EhsRelayTest, AnalysesAKnownOscillation) {
  std::vector<double> t, e;
  for (int k = 0; k < 200; ++k) {
    t.push_back(k * 1e-3);
    e.push_back(1650 + 2 * std::sin(2 * kPi * 50 * k * 1e-3 + 0.3));
  }
  const auto r = ehctl::sim::analyse_relay_oscillation(t, e, 0.1);
  EXPECT_GE(r.cycles, 8);
  EXPECT_NEAR(r.ultimate_period_s, 0.02, 1e-12);  // crossings exactly 20 samples apart
  EXPECT_NEAR(r.amplitude_n, 2.0, 2 * (1 - std::cos(2 * kPi * 50 * 0.5e-3)));  // sampling
  // K_u = 4·0.1/(π·2) = 0.063662 1/N
  EXPECT_NEAR(r.ultimate_gain, 0.4 / (2 * kPi), 0.002);
}

TEST(EhsRelayTest, ZieglerNicholsGainsByHand) {
  ehctl::sim::RelayTestResult r;
  r.ultimate_gain = 8e-4;      // 1/N
  r.ultimate_period_s = 0.02;  // s
  ehctl::control::Pid<double>::Params base;
  base.output_min = -1;
  base.output_max = 1;
  const auto p = ehctl::sim::ziegler_nichols_from_relay(r, base);
  EXPECT_DOUBLE_EQ(p.kp, 4.8e-4);            // 0.6 · 8e-4
  EXPECT_DOUBLE_EQ(p.ki, 4.8e-4 * 2 / 0.02);  // kp / (T_u/2) = 0.048
  EXPECT_DOUBLE_EQ(p.kd, 4.8e-4 * 0.02 / 8);  // kp · T_u/8 = 1.2e-6
  EXPECT_EQ(p.output_min, -1);                // the base's limits stay
  EXPECT_EQ(p.output_max, 1);
}

TEST(EhsRelayTest, TooFewCrossingsGiveNoCycles) {
  const auto r = ehctl::sim::analyse_relay_oscillation({0, 1e-3, 2e-3}, {1, 2, 3}, 0.1);
  EXPECT_EQ(r.cycles, 0);
  EXPECT_EQ(r.ultimate_gain, 0);
}

}  // namespace
