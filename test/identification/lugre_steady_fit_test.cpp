// LuGre steady-state fit (paper B §3.2): recovery of Table 2 from noisy
// constant-velocity data, proof that LM reaches the least-squares optimum (against a
// variable-projection scan written here and a finite-difference gradient through the
// library's LugreSteady model), far starts, exact recovery, and validation.
#include "ehctl/identification/lugre_steady_fit.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <vector>

#include "ehctl/friction/lugre_steady.hpp"
#include "synthetic_data.hpp"

namespace {

using ehctl::StatusCode;
using ehctl::friction::LugreParams;
using ehctl::friction::LugreSteady;
using ehctl::identification::fit_lugre_steady;
using ehctl_test::cast;
using ehctl_test::relative_error;
using ehctl_test::Samples;
using ehctl_test::SeededNoise;

// Experiment design (the one design of issue 2's lugre-steady acceptance; the CLI test
// test/cli/test_identify.py uses the same): per direction 20 speeds log-spaced
// 0.5–20 mm/s (the Stribeck region: f_s, v_s) plus 20 speeds linearly spaced
// 25–200 mm/s (the viscous slope σ2 against f_c), each visited in both directions,
// 64 repetitions, Gaussian noise of 1 % of that direction's F_s. 5120 samples.
// Standard errors from the Jacobian at the truth, sqrt(diag((JᵀJ)⁻¹)·σ²), relative
// [%], positive / negative: f_c 0.15 / 0.11, f_s 0.04 / 0.04, v_s 0.16 / 0.22,
// σ2 1.17 / 1.23, so 5 % is ≥ 4 standard errors for every parameter (σ2, seen only
// through σ2·v ≤ 35 N against 4.6 N of noise, sets N = 64; the former 30 log-spaced
// levels × 5 repetitions left σ2 at 5.6 / 5.8 % and passed by seed luck). Checked on
// 200 seeds: none outside 5 %, worst σ2 3.8 %, worst of the others 0.6 %.
constexpr int kStribeckLevels = 20;  // log-spaced 0.5…20 mm/s
constexpr int kViscousLevels = 20;   // linear 25…200 mm/s
constexpr int kRepetitions = 64;

std::vector<double> design_speeds() {
  std::vector<double> speeds;
  for (int i = 0; i < kStribeckLevels; ++i) {
    speeds.push_back(0.0005 * std::pow(0.02 / 0.0005, i / double(kStribeckLevels - 1)));
  }
  for (int i = 0; i < kViscousLevels; ++i) {
    speeds.push_back(0.025 + (0.2 - 0.025) * i / double(kViscousLevels - 1));
  }
  return speeds;
}

Samples constant_velocity_data(const LugreParams<double>& truth, double noise_fraction,
                               std::uint32_t seed = 2017, int repetitions = kRepetitions) {
  const LugreSteady<double> model(truth);
  SeededNoise noise(seed);
  const std::vector<double> speeds = design_speeds();
  Samples s;
  for (int rep = 0; rep < repetitions; ++rep) {
    for (double speed : speeds) {
      for (double v : {speed, -speed}) {
        const double f_s = v > 0 ? truth.positive.f_s : truth.negative.f_s;
        s.v.push_back(v);
        s.f.push_back(model.force({}, v) + noise.gaussian(noise_fraction * f_s));
      }
    }
  }
  return s;
}

using Branch = LugreParams<double>::Branch;

// SSE of the steady model over one direction, computed through the library's model.
double sse_of(const Samples& s, bool positive, const Branch& b) {
  LugreParams<double> p;
  (positive ? p.positive : p.negative) = b;
  const LugreSteady<double> model(p);
  double sse = 0;
  for (std::size_t i = 0; i < s.v.size(); ++i) {
    if ((s.v[i] > 0) != positive) continue;
    const double e = model.force({}, s.v[i]) - s.f[i];
    sse += e * e;
  }
  return sse;
}

// Independent global optimum by variable projection: for fixed v_s the model is
// linear in (f_c, f_s − f_c, σ2); solve that by SVD, scan v_s densely on a log grid,
// then narrow the best bracket by golden section.
struct ProjectedOptimum {
  Branch branch;
  double sse;
};
ProjectedOptimum variable_projection(const Samples& s, bool positive) {
  std::vector<double> speed, y;
  for (std::size_t i = 0; i < s.v.size(); ++i) {
    if ((s.v[i] > 0) == positive) speed.push_back(std::abs(s.v[i])), y.push_back(std::abs(s.f[i]));
  }
  auto solve = [&](double v_s, Branch* out) {
    Eigen::MatrixXd a(speed.size(), 3);
    Eigen::VectorXd b(speed.size());
    for (std::size_t i = 0; i < speed.size(); ++i) {
      a.row(i) << 1.0, std::exp(-(speed[i] / v_s) * (speed[i] / v_s)), speed[i];
      b(i) = y[i];
    }
    const Eigen::VectorXd x = a.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(b);
    if (out) *out = Branch{x(0), x(0) + x(1), v_s, 2e6, 1000, x(2)};
    return (a * x - b).squaredNorm();
  };
  constexpr int kScan = 4000;
  const double lo = std::log(1e-4), hi = std::log(0.2);
  int best = 0;
  double best_sse = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kScan; ++i) {
    const double sse = solve(std::exp(lo + (hi - lo) * i / (kScan - 1)), nullptr);
    if (sse < best_sse) best_sse = sse, best = i;
  }
  double a = lo + (hi - lo) * std::max(best - 1, 0) / (kScan - 1);
  double b = lo + (hi - lo) * std::min(best + 1, kScan - 1) / (kScan - 1);
  const double golden = (std::sqrt(5.0) - 1) / 2;
  for (int it = 0; it < 100; ++it) {
    const double c = b - golden * (b - a), d = a + golden * (b - a);
    if (solve(std::exp(c), nullptr) < solve(std::exp(d), nullptr)) {
      b = d;
    } else {
      a = c;
    }
  }
  ProjectedOptimum out;
  out.sse = solve(std::exp((a + b) / 2), &out.branch);
  return out;
}

template <typename T>
class LugreSteadyFitTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(LugreSteadyFitTest, Scalars);

template <typename B>
void expect_steady_near(const B& fit, const Branch& truth, double tol, const char* side) {
  EXPECT_LE(relative_error(fit.f_c, truth.f_c), tol) << side << " f_c " << fit.f_c;
  EXPECT_LE(relative_error(fit.f_s, truth.f_s), tol) << side << " f_s " << fit.f_s;
  EXPECT_LE(relative_error(fit.v_s, truth.v_s), tol) << side << " v_s " << fit.v_s;
  EXPECT_LE(relative_error(fit.sigma2, truth.sigma2), tol) << side << " sigma2 " << fit.sigma2;
}

Branch as_double(const LugreParams<float>::Branch& b) {
  return {b.f_c, b.f_s, b.v_s, b.sigma0, b.sigma1, b.sigma2};
}
const Branch& as_double(const Branch& b) { return b; }

TYPED_TEST(LugreSteadyFitTest, RecoversTable2WithinFivePercentFromNoisyData) {
  using T = TypeParam;
  const LugreParams<double> truth;  // paper B Table 2
  // Ten seeds, every one within 5 %: a design that passed only for a lucky seed fails.
  for (std::uint32_t seed = 2017; seed < 2027; ++seed) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    const Samples s = constant_velocity_data(truth, 0.01, seed);
    const auto v = cast<T>(s.v), f = cast<T>(s.f);
    const auto fit = fit_lugre_steady(v.data(), f.data(), v.size());
    ASSERT_TRUE(fit.status) << fit.status.field() << ": " << fit.status.rule();
    // Noise, not arithmetic, limits this: the same 5 % for float.
    expect_steady_near(fit.params.positive, truth.positive, 0.05, "positive");
    expect_steady_near(fit.params.negative, truth.negative, 0.05, "negative");
    EXPECT_EQ(fit.params.positive.sigma0, T(2e6));  // copied from `initial`
    EXPECT_NEAR(fit.rms_residual_positive, 0.01 * truth.positive.f_s,
                0.2 * 0.01 * truth.positive.f_s);
  }
}

TYPED_TEST(LugreSteadyFitTest, ReachesTheLeastSquaresOptimumNotANearbyPoint) {
  using T = TypeParam;
  const LugreParams<double> truth;
  // Optimality is about the solver, not the experiment: 5 repetitions of the design
  // (400 samples) keep the 4000-point scan below fast and float's rounding of the
  // sums within the tolerances stated here.
  const Samples s = constant_velocity_data(truth, 0.01, 99, 5);
  const auto v = cast<T>(s.v), f = cast<T>(s.f);
  const auto fit = fit_lugre_steady(v.data(), f.data(), v.size());
  ASSERT_TRUE(fit.status);
  // float: the SSE is judged in double at the float parameters, on the float-rounded
  // data's optimum; 7 digits of parameters leave ~1e-6 of SSE excess.
  const Samples rounded{std::vector<double>(v.begin(), v.end()),
                        std::vector<double>(f.begin(), f.end())};
  const double sse_tol = ehctl_test::is_float_v<T> ? 1e-5 : 1e-9;
  const double param_tol = ehctl_test::is_float_v<T> ? 2e-4 : 1e-6;
  for (bool positive : {true, false}) {
    const Branch fitted = as_double(positive ? fit.params.positive : fit.params.negative);
    const ProjectedOptimum best = variable_projection(rounded, positive);
    const double fit_sse = sse_of(rounded, positive, fitted);
    EXPECT_LE(fit_sse, best.sse * (1 + sse_tol)) << (positive ? "positive" : "negative");
    expect_steady_near(fitted, best.branch, param_tol, positive ? "positive" : "negative");
    if (!ehctl_test::is_float_v<T>) {
      // Relative gradient p·∂SSE/∂p / SSE by central differences: ~0 at the optimum
      // (a point 1e-3 off in any parameter gives O(1) here).
      double* fields[] = {nullptr, nullptr, nullptr, nullptr};
      Branch probe = fitted;
      fields[0] = &probe.f_c, fields[1] = &probe.f_s, fields[2] = &probe.v_s,
      fields[3] = &probe.sigma2;
      for (double* field : fields) {
        const double x = *field, h = 1e-6 * x;
        *field = x + h;
        const double up = sse_of(rounded, positive, probe);
        *field = x - h;
        const double down = sse_of(rounded, positive, probe);
        *field = x;
        EXPECT_LE(std::abs((up - down) / (2 * h) * x / fit_sse), 1e-5);
      }
    }
  }
}

TYPED_TEST(LugreSteadyFitTest, StartFarFromTruthAndTruthFarFromTable2) {
  using T = TypeParam;
  LugreParams<double> truth;
  truth.positive = {40.0, 95.0, 0.05, 2e6, 1000, 600.0};       // slow, shallow Stribeck drop
  truth.negative = {900.0, 1500.0, 0.001, 6e5, 1000, 2500.0};  // fast drop, strong viscosity
  // Standard errors of the design above at this truth: ≤ 0.4 % for every parameter
  // (200 seeds: worst 1.5 %), so 5 % holds whatever the seed (the former design left
  // f_c+ at 1.9 %, only 2.6 standard errors).
  const Samples s = constant_velocity_data(truth, 0.01, 5);
  const auto v = cast<T>(s.v), f = cast<T>(s.f);
  LugreParams<T> far;
  far.positive = {T(1), T(5000), T(1.0), T(2e6), T(1000), T(0)};
  far.negative = {T(5000), T(5001), T(1e-5), T(6e5), T(1000), T(1e4)};
  const auto fit = fit_lugre_steady(v.data(), f.data(), v.size(), far);
  ASSERT_TRUE(fit.status) << fit.status.field() << ": " << fit.status.rule();
  expect_steady_near(fit.params.positive, truth.positive, 0.05, "positive");
  expect_steady_near(fit.params.negative, truth.negative, 0.05, "negative");
}

TYPED_TEST(LugreSteadyFitTest, RecoversExactlyFromNoiseFreeData) {
  using T = TypeParam;
  const LugreParams<double> truth;
  const Samples s = constant_velocity_data(truth, 0.0);
  const auto v = cast<T>(s.v), f = cast<T>(s.f);
  const auto fit = fit_lugre_steady(v.data(), f.data(), v.size());
  ASSERT_TRUE(fit.status) << fit.status.field() << ": " << fit.status.rule();
  // float: 7-digit data and arithmetic; σ2 and f_c trade off through the high speeds.
  const double tol = ehctl_test::is_float_v<T> ? 2e-3 : 1e-8;
  expect_steady_near(fit.params.positive, truth.positive, tol, "positive");
  expect_steady_near(fit.params.negative, truth.negative, tol, "negative");
}

TEST(LugreSteadyFitValidation, RejectsBadDataAndNonPhysicalOptima) {
  const Samples s = constant_velocity_data(LugreParams<double>{}, 0.01);
  auto fit = fit_lugre_steady(s.v.data(), s.f.data(), 0);
  EXPECT_EQ(fit.status.code(), StatusCode::kInvalidInput);
  EXPECT_STREQ(fit.status.field(), "n");

  Samples bad = s;
  bad.f[17] = std::nan("");
  fit = fit_lugre_steady(bad.v.data(), bad.f.data(), bad.v.size());
  EXPECT_EQ(fit.status.code(), StatusCode::kNotFinite);
  EXPECT_STREQ(fit.status.field(), "F");

  // Four speeds cannot determine four parameters with any residual left.
  const double v4[] = {0.001, 0.01, 0.05, 0.1, -0.001, -0.01, -0.05, -0.1, -0.2};
  const double f4[] = {400, 200, 170, 180, -350, -220, -200, -210, -220};
  fit = fit_lugre_steady(v4, f4, 9);
  EXPECT_EQ(fit.status.code(), StatusCode::kInvalidInput);
  EXPECT_STREQ(fit.status.field(), "positive.v");

  // Friction that rises towards rest less than it does at speed: f_s < f_c at the
  // optimum (negative direction) is reported, not returned as a model.
  LugreParams<double> rising;
  rising.negative.f_c = 300;
  rising.negative.f_s = 150;  // not a valid LugreParams, just a data generator
  Samples up;
  const double speeds[] = {0.0005, 0.001, 0.002, 0.004, 0.008, 0.016, 0.03, 0.06, 0.1, 0.2};
  for (double sp : speeds) {
    const auto& n = rising.negative;
    up.v.push_back(-sp);
    up.f.push_back(
        -(n.f_c + (n.f_s - n.f_c) * std::exp(-(sp / n.v_s) * (sp / n.v_s)) + n.sigma2 * sp));
    up.v.push_back(sp);
    up.f.push_back(LugreSteady<double>{}.force({}, sp));
  }
  fit = fit_lugre_steady(up.v.data(), up.f.data(), up.v.size());
  EXPECT_EQ(fit.status.code(), StatusCode::kOrdering);
  EXPECT_STREQ(fit.status.field(), "negative.f_s");
}

}  // namespace
