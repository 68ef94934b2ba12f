// Four-line fit (paper A §5.2): recovery of known lines from noisy and noise-free
// samples on paper A's 5 mm/s velocity grid, optimality against a brute-force knot
// scan written here, and input validation.
#include "ehctl/identification/four_line_fit.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <vector>

#include "synthetic_data.hpp"

namespace {

using ehctl::StatusCode;
using ehctl::friction::FourLine;
using ehctl::identification::fit_four_line;
using ehctl_test::cast;
using ehctl_test::relative_error;
using ehctl_test::Samples;
using ehctl_test::SeededNoise;

// Truth: the default four lines (paper B Table 2 levels through from_tustin); knots
// at 0.0408 and 0.0467 m/s fall between grid speeds, so the fit must place the knot,
// not snap it to a sample.
const FourLine<double>::Params kTruth{};

// 41 velocities −0.1…0.1 m/s every 5 mm/s (paper A's grid; v = 0 is ignored by the
// fit), `repetitions` passes, Gaussian noise of `sigma` [N] from a fixed seed.
Samples paper_grid(int repetitions, double sigma, std::uint32_t seed = 20170401) {
  const FourLine<double> truth(kTruth);
  SeededNoise noise(seed);
  Samples s;
  for (int rep = 0; rep < repetitions; ++rep) {
    for (int i = -20; i <= 20; ++i) {
      const double v = 0.005 * i;
      s.v.push_back(v);
      s.f.push_back(truth.force({}, v) + noise.gaussian(sigma));
    }
  }
  return s;
}

template <typename T>
class FourLineFitTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(FourLineFitTest, Scalars);

template <typename Branch>
void expect_branch_near(const Branch& fit, const FourLine<double>::Branch& truth, double tol,
                        const char* side) {
  EXPECT_LE(relative_error(fit.f_zero, truth.f_zero), tol) << side << " f_zero " << fit.f_zero;
  EXPECT_LE(relative_error(fit.v_min, truth.v_min), tol) << side << " v_min " << fit.v_min;
  EXPECT_LE(relative_error(fit.f_min, truth.f_min), tol) << side << " f_min " << fit.f_min;
  EXPECT_LE(relative_error(fit.v_max, truth.v_max), tol) << side << " v_max " << fit.v_max;
  EXPECT_LE(relative_error(fit.f_max, truth.f_max), tol) << side << " f_max " << fit.f_max;
}

TYPED_TEST(FourLineFitTest, RecoversLinesFromNoisyPaperGridWithinTwoPercent) {
  using T = TypeParam;
  // Noise 2.3 N (0.5 % of the breakaway level, ~1.2 % of the minimum friction), ten
  // repetitions of the 41-speed grid; the same 2 % bound holds for float because the
  // noise, not the arithmetic, sets the error. Standard errors from the Jacobian at the
  // truth (knot included), relative [%], positive / negative: f_zero 0.12 / 0.14,
  // v_min 0.22 / 0.37, f_min 0.25 / 0.21, f_max 0.22 / 0.19, so 2 % is ≥ 5 standard
  // errors (five repetitions left v_min− at 0.52 %, 3.8 standard errors). The RMS
  // residual of 200 samples per direction spreads by ~5 % of sigma, so ±25 % is ≥ 4.8
  // of its standard deviations. Checked on 400 seeds: none outside either bound.
  const double sigma = 0.005 * kTruth.positive.f_zero;
  const Samples s = paper_grid(10, sigma);
  const auto v = cast<T>(s.v), f = cast<T>(s.f);
  const auto fit = fit_four_line(v.data(), f.data(), v.size());
  ASSERT_TRUE(fit.status) << fit.status.field() << ": " << fit.status.rule();
  expect_branch_near(fit.params.positive, kTruth.positive, 0.02, "positive");
  expect_branch_near(fit.params.negative, kTruth.negative, 0.02, "negative");
  // The residual is the noise: the model is right, so RMS ≈ sigma.
  EXPECT_NEAR(fit.rms_residual_positive, sigma, 0.25 * sigma);
  EXPECT_NEAR(fit.rms_residual_negative, sigma, 0.25 * sigma);
}

TYPED_TEST(FourLineFitTest, RecoversLinesExactlyFromNoiseFreeData) {
  using T = TypeParam;
  const Samples s = paper_grid(1, 0.0);
  const auto v = cast<T>(s.v), f = cast<T>(s.f);
  const auto fit = fit_four_line(v.data(), f.data(), v.size());
  ASSERT_TRUE(fit.status) << fit.status.field() << ": " << fit.status.rule();
  // float: data rounded to 7 digits move the knot by the rounding over the slope change.
  const double tol = ehctl_test::is_float_v<T> ? 1e-4 : 1e-9;
  expect_branch_near(fit.params.positive, kTruth.positive, tol, "positive");
  expect_branch_near(fit.params.negative, kTruth.negative, tol, "negative");
}

// SSE of the best hinge with a fixed knot, by Eigen's SVD solver (not the library's QR).
double hinge_sse_at(const std::vector<double>& speed, const std::vector<double>& y, double knot) {
  Eigen::MatrixXd a(speed.size(), 3);
  Eigen::VectorXd b(speed.size());
  for (std::size_t i = 0; i < speed.size(); ++i) {
    a.row(i) << 1.0, speed[i], std::max(speed[i] - knot, 0.0);
    b(i) = y[i];
  }
  const Eigen::VectorXd x = a.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(b);
  return (a * x - b).squaredNorm();
}

TEST(FourLineFitOptimality, NoKnotOnADenseScanBeatsTheFit) {
  const Samples s = paper_grid(5, 0.005 * kTruth.positive.f_zero, 7);
  const auto fit = fit_four_line(s.v.data(), s.f.data(), s.v.size());
  ASSERT_TRUE(fit.status);
  std::vector<double> speed, y;
  for (std::size_t i = 0; i < s.v.size(); ++i) {
    if (s.v[i] > 0) speed.push_back(s.v[i]), y.push_back(s.f[i]);
  }
  const double fit_sse =
      fit.rms_residual_positive * fit.rms_residual_positive * static_cast<double>(speed.size());
  double scan_min = std::numeric_limits<double>::infinity();
  for (double knot = 0.010; knot <= 0.095; knot += 1e-5) {
    scan_min = std::min(scan_min, hinge_sse_at(speed, y, knot));
  }
  EXPECT_LE(fit_sse, scan_min * (1 + 1e-12));
  // And the fit's own knot reproduces its SSE (the reported lines are the optimum).
  EXPECT_NEAR(hinge_sse_at(speed, y, fit.params.positive.v_min), fit_sse, 1e-9 * fit_sse);
}

// The best fit of the four lines' shape with a fixed knot, by Eigen's SVD solver over
// every active set of the two inequalities c1 <= 0 <= c1 + c2 (a convex QP's optimum
// is the best feasible one of them).
double shaped_sse_at(const std::vector<double>& speed, const std::vector<double>& y,
                     double knot) {
  double best = std::numeric_limits<double>::infinity();
  for (int active = 0; active < 4; ++active) {  // bit 0: c1 = 0, bit 1: c1 + c2 = 0
    Eigen::MatrixXd a(speed.size(), 3);
    for (std::size_t i = 0; i < speed.size(); ++i)
      a.row(i) << 1.0, speed[i], std::max(speed[i] - knot, 0.0);
    Eigen::MatrixXd basis = Eigen::MatrixXd::Identity(3, 3);  // c = basis * z
    if (active == 1) basis = (Eigen::MatrixXd(3, 2) << 1, 0, 0, 0, 0, 1).finished();
    if (active == 2) basis = (Eigen::MatrixXd(3, 2) << 1, 0, 0, 1, 0, -1).finished();
    if (active == 3) basis = (Eigen::MatrixXd(3, 1) << 1, 0, 0).finished();
    const Eigen::VectorXd b = Eigen::Map<const Eigen::VectorXd>(y.data(), Eigen::Index(y.size()));
    const Eigen::MatrixXd reduced = a * basis;
    const Eigen::VectorXd c =
        basis * reduced.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(b);
    if (c(1) <= 1e-12 && c(1) + c(2) >= -1e-12) best = std::min(best, (a * c - b).squaredNorm());
  }
  return best;
}

TEST(FourLineFitShape, DataThatRiseThenFallGetTheBestFitOfTheShapeNotAPeak) {
  // Rising to 60 mm/s and falling after it: the free hinge would be a peak.
  std::vector<double> v, f, speed, y;
  SeededNoise noise(11);
  for (int i = 1; i <= 20; ++i) {
    const double s = 0.005 * i;
    const double truth = 20 + 100 * std::min(s, 0.06) - 150 * std::max(s - 0.06, 0.0);
    for (const double sign : {1.0, -1.0}) {
      v.push_back(sign * s);
      f.push_back(sign * (truth + noise.gaussian(0.05)));
      if (sign > 0) speed.push_back(s), y.push_back(f.back());
    }
  }
  const auto fit = fit_four_line(v.data(), f.data(), v.size());
  ASSERT_TRUE(fit.status) << fit.status.field() << ": " << fit.status.rule();
  for (const auto& b : {fit.params.positive, fit.params.negative}) {
    EXPECT_GE(b.f_zero, b.f_min);
    EXPECT_GE(b.f_max, b.f_min);
  }
  const double fit_sse =
      fit.rms_residual_positive * fit.rms_residual_positive * static_cast<double>(speed.size());
  double scan_min = std::numeric_limits<double>::infinity();
  for (double knot = 0.010; knot <= 0.095; knot += 1e-5)
    scan_min = std::min(scan_min, shaped_sse_at(speed, y, knot));
  EXPECT_LE(fit_sse, scan_min * (1 + 1e-9));
  EXPECT_GE(fit_sse, scan_min * (1 - 1e-3));  // the scan's 10 µm/s knot step
}

TEST(FourLineFitValidation, RejectsEmptyNonFiniteAndTooFewSpeeds) {
  const double v_ok[] = {0.01, 0.02, 0.03, 0.04, -0.01, -0.02, -0.03, -0.04};
  const double f_ok[] = {300, 250, 200, 190, -300, -250, -200, -190};
  auto fit = fit_four_line(v_ok, f_ok, 0);
  EXPECT_EQ(fit.status.code(), StatusCode::kInvalidInput);
  EXPECT_STREQ(fit.status.field(), "n");

  double v_nan[] = {0.01, 0.02, std::nan(""), 0.04, -0.01, -0.02, -0.03, -0.04};
  fit = fit_four_line(v_nan, f_ok, 8);
  EXPECT_EQ(fit.status.code(), StatusCode::kNotFinite);
  EXPECT_STREQ(fit.status.field(), "v");

  double f_inf[] = {300, 250, 200, 190, -300, -250, -std::numeric_limits<double>::infinity(), -190};
  fit = fit_four_line(v_ok, f_inf, 8);
  EXPECT_EQ(fit.status.code(), StatusCode::kNotFinite);
  EXPECT_STREQ(fit.status.field(), "F");

  // Three distinct negative speeds (repeated) cannot pin two lines.
  const double v_few[] = {0.01, 0.02, 0.03, 0.04, -0.01, -0.02, -0.03, -0.03};
  fit = fit_four_line(v_few, f_ok, 8);
  EXPECT_EQ(fit.status.code(), StatusCode::kInvalidInput);
  EXPECT_STREQ(fit.status.field(), "negative.v");

  // Only one direction measured.
  fit = fit_four_line(v_ok, f_ok, 4);
  EXPECT_STREQ(fit.status.field(), "negative.v");

  EXPECT_TRUE(fit_four_line(v_ok, f_ok, 8).status);
}

TEST(FourLineFitValidation, SamplesAtRestAreIgnored) {
  Samples s = paper_grid(2, 1.0, 3);
  const auto reference = fit_four_line(s.v.data(), s.f.data(), s.v.size());
  s.v.push_back(0.0);
  s.f.push_back(1e6);  // whatever is measured at rest must not move the lines
  const auto with_rest = fit_four_line(s.v.data(), s.f.data(), s.v.size());
  ASSERT_TRUE(reference.status && with_rest.status);
  EXPECT_EQ(with_rest.params.positive.v_min, reference.params.positive.v_min);
  EXPECT_EQ(with_rest.params.negative.f_zero, reference.params.negative.f_zero);
}

}  // namespace
