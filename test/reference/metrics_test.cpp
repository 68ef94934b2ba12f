// Metrics against analytic responses: first order (rise τ·ln 9, 2 % band τ·ln 50, no
// overshoot), second order underdamped (overshoot e^{−ζπ/√(1−ζ²)}, peak at π/ω_d),
// RMSE of a sine error (A/√2), staircase bookkeeping as docs/interfaces.md defines it.
// (Lives in test/reference/: the test CMake globs no test/metrics/ folder.)
#include "ehctl/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "ehctl/reference/staircase.hpp"
#include "malloc_counter.hpp"

namespace {

using namespace ehctl::metrics;

template <typename T>
class MetricsTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(MetricsTest, Scalars);

constexpr double kDt = 1e-3;

TYPED_TEST(MetricsTest, FirstOrderResponse) {
  using T = TypeParam;
  const double A = 10e6, tau = 0.05, t0 = 0.2;  // 10 MPa, τ = 50 ms, step at 0.2 s
  StepResponseMetrics<T> m({T(t0), T(0), T(A), T(t0 + 1.0)});
  ASSERT_TRUE(m.status());
  for (int k = 0; k < 1400; ++k) {
    const double t = k * kDt;
    const double y = t < t0 ? 0.0 : A * (1.0 - std::exp(-(t - t0) / tau));
    m.add(T(t), T(y));  // samples before t0 and after t_end are ignored
  }
  EXPECT_EQ(m.samples(), 1000u);
  ASSERT_TRUE(m.reached_target());
  // Linear interpolation between 1 ms samples: error ~ τ·(Δt/τ)²/8 < 1e-5 s.
  const double ttol = std::is_same<T, float>::value ? 2e-5 : 1e-5;
  EXPECT_NEAR(double(m.rise_time_10_90()), tau * std::log(9.0), ttol);
  EXPECT_NEAR(double(m.time_to_target()), tau * std::log(50.0), ttol);
  EXPECT_NEAR(double(m.settling_time()), tau * std::log(50.0), ttol);
  EXPECT_EQ(m.overshoot(), T(0));
  // Last 20 % of the hold: t − t0 in [0.8, 1.0): |e| = A·e^{−t/τ} ~ 1e-1 Pa — tiny.
  EXPECT_LT(double(m.steady_state_error()), 1.0);
  // Settled RMS: from τ·ln 50 on, |e| <= 2 % of A, decaying: rms well below 0.02·A.
  EXPECT_LT(double(m.settled_rms().value()), 0.02 * A * 0.3);
  EXPECT_GT(double(m.settled_rms().value()), 0.0);
}

TYPED_TEST(MetricsTest, SecondOrderUnderdampedOvershoot) {
  using T = TypeParam;
  const double zeta = 0.3, wn = 40.0, A = 1e6;  // 1 MPa step
  const double wd = wn * std::sqrt(1 - zeta * zeta), phi = std::acos(zeta);
  StepResponseMetrics<T> m({T(0), T(0), T(A), T(2.0)});
  for (int k = 0; k < 2000; ++k) {
    const double t = k * kDt;
    const double y =
        A * (1.0 - std::exp(-zeta * wn * t) * std::sin(wd * t + phi) / std::sqrt(1 - zeta * zeta));
    m.add(T(t), T(y));
  }
  const double mp = std::exp(-zeta * M_PI / std::sqrt(1 - zeta * zeta));  // 0.3723
  // Sampled peak within (Δt/2)²·|y''|/2 ≈ 1e-4·A of the true peak.
  EXPECT_NEAR(double(m.overshoot_fraction()), mp, 2e-4);
  EXPECT_NEAR(double(m.overshoot()), mp * A, 2e-4 * A);
  EXPECT_NEAR(double(m.peak_time()), M_PI / wd, kDt);
  // Enters the 2 % band on the first rise (well before settling) …
  ASSERT_TRUE(m.reached_target());
  EXPECT_LT(double(m.time_to_target()), M_PI / wd);
  // … and settles (envelope e^{−ζω_n t}/√(1−ζ²) < 0.02) only later.
  const double settle_bound = -std::log(0.02 * std::sqrt(1 - zeta * zeta)) / (zeta * wn);
  EXPECT_GT(double(m.settling_time()), M_PI / wd);
  EXPECT_LT(double(m.settling_time()), settle_bound);
}

TYPED_TEST(MetricsTest, DownwardStepAndSteadyStateError) {
  using T = TypeParam;
  // 3 → 2 MPa at t = 1 s, hold to 2 s; the response lands 0.05 MPa short (2.05).
  StepResponseMetrics<T> m({T(1), T(3e6), T(2e6), T(2)});
  for (int k = 0; k < 2500; ++k) {
    const double t = k * kDt;
    const double y = t < 1 ? 3e6 : 2.05e6 + 0.95e6 * std::exp(-(t - 1) / 0.02);
    m.add(T(t), T(y));
  }
  // 2.05 is outside the 2 % band (0.02 MPa): never reached, figures say so.
  EXPECT_FALSE(m.reached_target());
  EXPECT_TRUE(std::isnan(m.time_to_target()));
  EXPECT_TRUE(std::isnan(m.settling_time()));
  EXPECT_NEAR(double(m.steady_state_error()), 0.05e6, 1.0);
  EXPECT_EQ(m.overshoot(), T(0));  // it stays above 2 MPa: no overshoot downwards
  // Rise 10 → 90 % of the 1 MPa step: progress u = 0.95·(1 − e^{−t/τ})/1 →
  // ln(0.95/0.85)…ln(0.95/0.05)
  EXPECT_NEAR(double(m.rise_time_10_90()), 0.02 * (std::log(0.95 / 0.05) - std::log(0.95 / 0.85)),
              2e-5);
}

TYPED_TEST(MetricsTest, RmseOfASineErrorIsAmplitudeOverRootTwo) {
  using T = TypeParam;
  ErrorStatistics<T> stats;
  const double amp = 0.3e6;
  for (int k = 0; k < 10000; ++k) {  // 10 s, 2 Hz: whole periods
    const double t = k * kDt;
    const double ref = 5e6 + 2e6 * std::sin(t);
    stats.add(T(t), T(ref), T(ref + amp * std::sin(2 * M_PI * 2 * t)));
  }
  const double r = std::is_same<T, float>::value ? 1e-5 : 1e-9;
  EXPECT_NEAR(double(stats.rmse()), amp / std::sqrt(2.0), 1e3 * r * amp + 0.5);
  EXPECT_NEAR(double(stats.max_abs_error()), amp, 1e-6 * amp + 1.0);
  EXPECT_NEAR(double(stats.mean_abs_error()), amp * 2 / M_PI, 1e-4 * amp);
  EXPECT_EQ(stats.count(), 10000u);
  // Empty accumulators are undefined, not zero.
  EXPECT_TRUE(std::isnan(ErrorStatistics<T>{}.rmse()));
  EXPECT_TRUE(std::isnan(RmsError<T>{}.value()));
}

TEST(MetricsTest, RmsErrorMergePoolsSamples) {
  RmsError<double> a, b, all;
  for (double e : {1.0, 2.0}) {
    a.add_error(e);
    all.add_error(e);
  }
  for (double e : {3.0, 4.0, 5.0}) {
    b.add(10.0, 10.0 + e);
    all.add_error(e);
  }
  a.merge(b);
  EXPECT_EQ(a.count(), 5u);
  EXPECT_DOUBLE_EQ(a.value(), std::sqrt(55.0 / 5.0));
  EXPECT_DOUBLE_EQ(a.value(), all.value());
  EXPECT_TRUE(std::isnan([] {
    ErrorStatistics<double> s;
    s.add(0.0, 0.0, std::nan(""));
    return s.max_abs_error();
  }()));  // a NaN sample is reported, not skipped
}

TEST(MetricsTest, StaircaseSummaryFollowsDesignSection8) {
  // 1 MPa staircase, 2 up 2 down, 1 s holds from t = 0.5; the plant follows each
  // step as a first-order lag τ = 20 ms (time to target τ·ln 50 = 78.2 ms) and sits
  // 0.01 MPa high at steady state (inside the 0.02 MPa band).
  const ehctl::reference::Staircase<double> stairs{0.5, 0.0, 1e6, 2, 1.0};
  StepSequenceMetrics<double, 8> m;
  ASSERT_TRUE(add_staircase_steps(m, stairs, 5.0));
  EXPECT_EQ(m.step_count(), 4u);
  const double tau = 0.02, bias = 0.01e6;
  double y = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const double t = k * kDt;
    const double ref = stairs.value(t);
    const double goal = ref + (ref > 0 ? bias : 0.0);
    y = goal + (y - goal) * std::exp(-kDt / tau);  // exact first-order lag per sample
    m.add(t, ref, y);
  }
  const auto s = m.summary();
  EXPECT_TRUE(s.all_reached);
  EXPECT_EQ(s.steps, 4u);
  // Upward steps arrive from below and see the bias as help (0.98 reached with 0.03
  // of the 1 MPa left: τ·ln(1/0.03) = 70 ms); the first downward one (2.01 → 1.01)
  // must come within 0.02 MPa of 1 MPa, 0.01 MPa of travel left: τ·ln 100 = 92.1 ms,
  // less the one sample the lag has already moved at the step instant.
  EXPECT_NEAR(s.time_to_target, tau * std::log(100.0) - kDt, 3e-4);
  EXPECT_NEAR(m.step(0).time_to_target(), tau * std::log(1.01 / 0.03) - kDt, 3e-4);
  // Steady state: |e| = bias on the holds at 1 and 2 MPa, 0 on the final base hold.
  EXPECT_NEAR(s.steady_state_error, bias, 1.0);
  // Overshoot: the upward steps settle `bias` beyond their target; downward ones none.
  EXPECT_NEAR(s.overshoot, bias, 1.0);
  EXPECT_EQ(m.step(2).overshoot(), 0.0);
  // Settled RMSE is dominated by the bias; total RMSE includes transients and is larger.
  EXPECT_GT(s.rmse_settled, 0.8 * bias);
  EXPECT_LT(s.rmse_settled, 1.2 * bias);
  EXPECT_GT(s.rmse_total, 2 * s.rmse_settled);
  EXPECT_NEAR(s.max_abs_error, 1e6 * std::exp(-kDt / tau) + bias, 0.05e6);
  // Errors name the field.
  StepSequenceMetrics<double, 1> one;
  EXPECT_TRUE(one.add_step({0.0, 0.0, 1.0, 1.0}));
  EXPECT_EQ(std::string(one.add_step({1.0, 0.0, 1.0, 2.0}).field()), "steps");
  EXPECT_EQ(std::string(one.add_step({1.0, 1.0, 1.0, 2.0}).field()), "target");
  EXPECT_EQ(std::string(one.add_step({1.0, 0.0, 1.0, 0.5}).field()), "t_end");
}

// A HIL run scores only the ticks whose command arrived: when none arrived in a hold's
// last 20 %, its steady-state error is undefined (flagged), not a NaN of divergence,
// and the other holds' figures stand.
TEST(MetricsTest, EmptySteadyWindowIsFlaggedNotPropagated) {
  // Two holds, [0, 1) and [1, 2); their steady windows are [0.8, 1) and [1.8, 2).
  // The output sits 0.01 above the reference (inside the 2 % band), so |e| = 0.01.
  auto run = [](double skip_from, double skip_to) {
    StepSequenceMetrics<double, 2> m;
    EXPECT_TRUE(m.add_step({0.0, 0.0, 1.0, 1.0}));
    EXPECT_TRUE(m.add_step({1.0, 1.0, 0.0, 2.0}));
    for (int k = 0; k < 2000; ++k) {
      const double t = k * kDt;
      if (t >= skip_from && t < skip_to) continue;  // ticks not scored
      const double ref = t < 1.0 ? 1.0 : 0.0;
      m.add(t, ref, ref + 0.01);
    }
    return m;
  };
  const auto all = run(0.0, 0.0);
  EXPECT_TRUE(all.summary().all_steady_scored);
  EXPECT_NEAR(all.summary().steady_state_error, 0.01, 1e-12);

  const auto gap = run(1.7, 2.0);  // the second hold's end is never scored
  EXPECT_TRUE(gap.step(0).steady_state_scored());
  EXPECT_NEAR(gap.step(0).steady_state_error(), 0.01, 1e-12);
  EXPECT_FALSE(gap.step(1).steady_state_scored());
  const auto s = gap.summary();
  EXPECT_FALSE(s.all_steady_scored);
  EXPECT_TRUE(std::isnan(s.steady_state_error));
  EXPECT_TRUE(s.all_reached);  // the other figures stand
  EXPECT_NEAR(s.rmse_total, 0.01, 1e-12);
}

TYPED_TEST(MetricsTest, AddAllocatesNothing) {
  using T = TypeParam;
  StepSequenceMetrics<T, 6> m;
  ASSERT_TRUE(
      add_staircase_steps(m, ehctl::reference::Staircase<T>{T(0.5), T(0), T(1e6), 3, T(1)}, T(7)));
  ehctl::test::AllocationCounter counter;
  for (int k = 0; k < 10000; ++k) {
    const T t = T(k) * T(1e-3);
    m.add(t, T(1e6), T(1e6) + T(1e4) * std::sin(t));
  }
  const auto s = m.summary();
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(s.steps, 6u);
}

}  // namespace
