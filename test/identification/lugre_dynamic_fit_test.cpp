// LuGre bristle fit (σ0, σ1) from constant-acceleration start-up runs (paper B §3.2):
// recovery from data made by an independent simulator (startup_data.hpp), how well
// σ1 is determined compared with σ0, and validation of the run structure.
#include "ehctl/identification/lugre_dynamic_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "startup_data.hpp"
#include "synthetic_data.hpp"

namespace {

using ehctl::StatusCode;
using ehctl::friction::LugreParams;
using ehctl::identification::fit_lugre_dynamic;
using ehctl_test::cast;
using ehctl_test::relative_error;
using ehctl_test::startup_runs;
using ehctl_test::StartupRuns;

template <typename T>
LugreParams<T> cast(const LugreParams<double>& p) {
  auto branch = [](const LugreParams<double>::Branch& b) {
    return typename LugreParams<T>::Branch{T(b.f_c),    T(b.f_s),    T(b.v_s),
                                           T(b.sigma0), T(b.sigma1), T(b.sigma2)};
  };
  LugreParams<T> out;
  out.positive = branch(p.positive);
  out.negative = branch(p.negative);
  return out;
}

// The steady part is handed over as known (Table 2), with deliberately wrong σ0, σ1
// so that nothing of the answer comes in through `steady`.
template <typename T>
LugreParams<T> steady_guess() {
  LugreParams<double> p;
  p.positive.sigma0 = p.negative.sigma0 = 1e4;
  p.positive.sigma1 = p.negative.sigma1 = 1.0;
  return cast<T>(p);
}

template <typename T>
class LugreDynamicFitTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(LugreDynamicFitTest, Scalars);

template <typename T>
ehctl::identification::LugreDynamicFit<T> fit(const StartupRuns& d) {
  const auto t = cast<T>(d.t), v = cast<T>(d.v), f = cast<T>(d.f);
  return fit_lugre_dynamic(t.data(), v.data(), f.data(), d.run.data(), t.size(), steady_guess<T>());
}

TYPED_TEST(LugreDynamicFitTest, RecoversSigma0AndSigma1FromNoisyStartupRuns) {
  using T = TypeParam;
  const LugreParams<double> truth;  // Table 2: σ0 2e6 / 6e5 N/m, σ1 1000 N·s/m
  // Accelerations 0.001…0.1 m/s² per direction, 0.4 s each at 1 ms, noise 0.5 N
  // (~0.1 % of F_s).
  const StartupRuns d = startup_runs(truth, 0.4, 0.5, 11);
  const auto result = fit<T>(d);
  ASSERT_TRUE(result.status) << result.status.field() << ": " << result.status.rule();
  // σ0 is the pre-sliding stiffness: over 20 seeds its error was <= 0.06 %; 5 % is the
  // issue's bound and holds for float too.
  EXPECT_LE(relative_error(result.params.positive.sigma0, 2e6), 0.05);
  EXPECT_LE(relative_error(result.params.negative.sigma0, 6e5), 0.05);
  // σ1 acts only through dz/dt, large only in the short pre-sliding phase (tens of ms
  // of a 0.1 m/s² run, a few mm/s): over 20 seeds at this noise its RMS error was
  // 2.8 % (positive) and 1.4 % (negative), max 5.7 %; at 1 % F_s noise it grows to
  // 26 % / 13 % while σ0 stays within 0.3 %. 15 % is ~5 standard deviations here.
  EXPECT_LE(relative_error(result.params.positive.sigma1, 1000), 0.15);
  EXPECT_LE(relative_error(result.params.negative.sigma1, 1000), 0.15);
  // The steady part is passed through untouched.
  EXPECT_EQ(result.params.positive.f_s, T(456.037));
  EXPECT_EQ(result.params.negative.sigma2, T(145.923));
  EXPECT_NEAR(result.rms_residual_positive, 0.5, 0.05);
  EXPECT_NEAR(result.rms_residual_negative, 0.5, 0.05);
}

TYPED_TEST(LugreDynamicFitTest, RecoversCloselyFromNoiseFreeRuns) {
  using T = TypeParam;
  const StartupRuns d = startup_runs(LugreParams<double>{}, 0.4, 0.0, 1);
  const auto result = fit<T>(d);
  ASSERT_TRUE(result.status) << result.status.field() << ": " << result.status.rule();
  // The generator ramps v within each sample (100 sub-steps); the fit holds the
  // interval's mean velocity, second-order accurate: σ1 came out 0.2 % (+) and
  // 0.002 % (−) off, σ0 1.5e-5. Holding v_k instead lags z by half a sample, worth
  // σ0·h/2 = 1000 N·s/m (+100 %) of σ1: the 1 % bound catches that. float: 7-digit
  // data; σ1 rests on a few-newton part of a ~400 N force.
  const double tol0 = 1e-4;
  const double tol1 = 1e-2;
  EXPECT_LE(relative_error(result.params.positive.sigma0, 2e6), tol0);
  EXPECT_LE(relative_error(result.params.negative.sigma0, 6e5), tol0);
  EXPECT_LE(relative_error(result.params.positive.sigma1, 1000), tol1);
  EXPECT_LE(relative_error(result.params.negative.sigma1, 1000), tol1);
}

TEST(LugreDynamicFitIdentifiability, Sigma1MovesTheForceFarLessThanSigma0) {
  // Why σ1 is the weak parameter: on the same runs, a 10 % change of σ1 changes the
  // simulated force (RMS over all rows) less than a 1 % change of σ0 does.
  const LugreParams<double> truth;
  const StartupRuns base = startup_runs(truth, 0.4, 0.0, 1);
  auto rms_change = [&](double sigma0_factor, double sigma1_factor) {
    LugreParams<double> p = truth;
    p.positive.sigma0 *= sigma0_factor;
    p.positive.sigma1 *= sigma1_factor;
    const StartupRuns moved = startup_runs(p, 0.4, 0.0, 1);
    double sum = 0;
    std::size_t rows = 0;
    for (std::size_t i = 0; i < base.f.size(); ++i) {
      if (base.v[i] < 0) continue;  // only the positive runs were changed
      sum += (moved.f[i] - base.f[i]) * (moved.f[i] - base.f[i]);
      ++rows;
    }
    return std::sqrt(sum / static_cast<double>(rows));
  };
  const double sigma1_10_percent = rms_change(1.0, 1.1);
  const double sigma0_1_percent = rms_change(1.01, 1.0);
  EXPECT_LT(sigma1_10_percent, sigma0_1_percent)
      << "σ1 +10 %: " << sigma1_10_percent << " N, σ0 +1 %: " << sigma0_1_percent << " N";
}

TEST(LugreDynamicFitValidation, RejectsBadRunsAndData) {
  const StartupRuns good = startup_runs(LugreParams<double>{}, 0.05, 0.0, 1, {0.01, 0.1});
  const LugreParams<double> steady;
  auto run_fit = [&](const StartupRuns& d, std::size_t n) {
    return fit_lugre_dynamic(d.t.data(), d.v.data(), d.f.data(), d.run.data(), n, steady);
  };
  ASSERT_TRUE(run_fit(good, good.t.size()).status);

  auto result = run_fit(good, 0);
  EXPECT_EQ(result.status.code(), StatusCode::kInvalidInput);
  EXPECT_STREQ(result.status.field(), "n");

  StartupRuns bad = good;
  bad.f[30] = std::nan("");
  result = run_fit(bad, bad.t.size());
  EXPECT_EQ(result.status.code(), StatusCode::kNotFinite);
  EXPECT_STREQ(result.status.field(), "F");

  bad = good;
  bad.t[20] = bad.t[19];  // time must advance within a run
  result = run_fit(bad, bad.t.size());
  EXPECT_EQ(result.status.code(), StatusCode::kInvalidInput);
  EXPECT_STREQ(result.status.field(), "t");

  bad = good;
  bad.run.back() = bad.run.front();  // run 0 reappears after the others
  result = run_fit(bad, bad.t.size());
  EXPECT_EQ(result.status.code(), StatusCode::kInvalidInput);
  EXPECT_STREQ(result.status.field(), "run");

  // Only the positive runs (the first half of the rows): no negative data.
  result = run_fit(good, good.t.size() / 2);
  EXPECT_EQ(result.status.code(), StatusCode::kInvalidInput);
  EXPECT_STREQ(result.status.field(), "negative.run");

  LugreParams<double> bad_steady;
  bad_steady.negative.v_s = 0;
  result = fit_lugre_dynamic(good.t.data(), good.v.data(), good.f.data(), good.run.data(),
                             good.t.size(), bad_steady);
  EXPECT_EQ(result.status.code(), StatusCode::kNotPositive);
  EXPECT_STREQ(result.status.field(), "negative.v_s");
}

}  // namespace
