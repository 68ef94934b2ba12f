#include "ehctl/core/math.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "ehctl/core/integrators.hpp"
#include "ehctl/core/status.hpp"

namespace {

template <typename T>
class CoreMathTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(CoreMathTest, Scalars);

TYPED_TEST(CoreMathTest, ClampAndSaturateHonourInfiniteLimits) {
  using T = TypeParam;
  const T inf = std::numeric_limits<T>::infinity();
  EXPECT_EQ(ehctl::clamp(T(5), T(-1), T(2)), T(2));
  EXPECT_EQ(ehctl::clamp(T(-5), T(-1), T(2)), T(-1));
  EXPECT_EQ(ehctl::clamp(T(0.5), T(-1), T(2)), T(0.5));
  EXPECT_EQ(ehctl::clamp(T(1e30), -inf, inf), T(1e30));
  EXPECT_EQ(ehctl::saturate(T(-3), T(2)), T(-2));
}

TYPED_TEST(CoreMathTest, SgnIsZeroAtZero) {
  using T = TypeParam;
  EXPECT_EQ(ehctl::sgn(T(0)), T(0));
  EXPECT_EQ(ehctl::sgn(T(-1e-30)), T(-1));
  EXPECT_EQ(ehctl::sgn(T(7)), T(1));
}

TYPED_TEST(CoreMathTest, BoundaryLayerSatIsLinearInsideAndSignOutside) {
  using T = TypeParam;
  EXPECT_NEAR(ehctl::sat(T(0.25), T(0.5)), T(0.5), T(1e-7));
  EXPECT_EQ(ehctl::sat(T(3), T(0.5)), T(1));
  EXPECT_EQ(ehctl::sat(T(-3), T(0.5)), T(-1));
}

TYPED_TEST(CoreMathTest, QuantiseRoundsToTheNearestStepAndClampsToTheRange) {
  using T = TypeParam;
  EXPECT_EQ(ehctl::quantise(T(0.26), T(0.1), T(0), T(1)), T(3) * T(0.1));
  EXPECT_EQ(ehctl::quantise(T(0.24), T(0.1), T(0), T(1)), T(2) * T(0.1));
  EXPECT_EQ(ehctl::quantise(T(-0.3), T(0.1), T(0), T(1)), T(0));
  EXPECT_EQ(ehctl::quantise(T(7), T(0.5), T(0), T(2)), T(2));
}

TYPED_TEST(CoreMathTest, SmoothSignApproachesSign) {
  using T = TypeParam;
  EXPECT_EQ(ehctl::smooth_sign(T(0), T(0.1)), T(0));
  EXPECT_NEAR(ehctl::smooth_sign(T(0.4), T(0.1)), T(1), T(1e-3));
  EXPECT_NEAR(ehctl::smooth_sign(T(-0.4), T(0.1)), T(-1), T(1e-3));
}

TYPED_TEST(CoreMathTest, SignedSqrtIsExactOutsideAndC1AtTheJoin) {
  using T = TypeParam;
  const T x_lin = T(1e4);  // e.g. 0.1 bar
  EXPECT_NEAR(ehctl::signed_sqrt(T(4e6), x_lin), T(2000), T(1e-3));
  EXPECT_NEAR(ehctl::signed_sqrt(T(-4e6), x_lin), T(-2000), T(1e-3));
  EXPECT_EQ(ehctl::signed_sqrt(T(0), x_lin), T(0));
  // Value and slope continuous at ±x_lin (finite differences on both sides).
  const T h = x_lin * T(1e-3);
  const T inside = ehctl::signed_sqrt(x_lin - h, x_lin);
  const T outside = ehctl::signed_sqrt(x_lin + h, x_lin);
  const T join = ehctl::signed_sqrt(x_lin, x_lin);
  EXPECT_NEAR(join, std::sqrt(x_lin), T(1e-4));
  const T slope_in = (join - inside) / h;
  const T slope_out = (outside - join) / h;
  EXPECT_NEAR(slope_in, T(0.5) / std::sqrt(x_lin), T(2e-3) / std::sqrt(x_lin));
  EXPECT_NEAR(slope_out, T(0.5) / std::sqrt(x_lin), T(2e-3) / std::sqrt(x_lin));
  // Monotone increasing through zero with slope 1.25/sqrt(x_lin) there.
  EXPECT_NEAR(ehctl::signed_sqrt(x_lin * T(1e-4), x_lin) / (x_lin * T(1e-4)),
              T(1.25) / std::sqrt(x_lin), T(1e-4) / std::sqrt(x_lin));
}

TEST(Rk4Test, MatchesExponentialDecayToFourthOrder) {
  // dx/dt = -x, x(0) = 1 → x(1) = e^-1. Error of RK4 scales as h^4.
  auto f = [](double, double x) { return -x; };
  auto integrate = [&](int n) {
    double x = 1.0;
    const double h = 1.0 / n;
    for (int k = 0; k < n; ++k) x = ehctl::rk4_step(f, k * h, x, h);
    return std::abs(x - std::exp(-1.0));
  };
  const double e10 = integrate(10);
  const double e20 = integrate(20);
  EXPECT_LT(e10, 1e-6);
  EXPECT_NEAR(e10 / e20, 16.0, 1.0);  // fourth order
}

TEST(Rk4Test, IntegratesHarmonicOscillatorConservingEnergy) {
  using V = Eigen::Matrix<double, 2, 1>;
  auto f = [](double, const V& x) { return V(x(1), -x(0)); };
  V x(1.0, 0.0);
  const double h = 1e-3;
  for (int k = 0; k < 6284; ++k) x = ehctl::rk4_step(f, k * h, x, h);
  EXPECT_NEAR(x.squaredNorm(), 1.0, 1e-9);
  EXPECT_NEAR(x(0), std::cos(6.284), 1e-9);
}

TEST(EulerTest, IsFirstOrder) {
  auto f = [](double, double x) { return -x; };
  double x = 1.0;
  x = ehctl::euler_step(f, 0.0, x, 0.1);
  EXPECT_DOUBLE_EQ(x, 0.9);
}

TYPED_TEST(CoreMathTest, ExponentialStepIsExactAndStableForStiffRates) {
  using T = TypeParam;
  // dx/dt = a − b x with b h = 2400 (forward Euler would diverge): exact solution.
  const T a = T(0.2), b = T(2.4e6), h = T(1e-3), x0 = T(3e-4);
  const T x_inf = a / b;
  EXPECT_NEAR(ehctl::exponential_step(x0, a, b, h), x_inf, std::abs(x_inf) * T(1e-6));
  // Moderate b h: compare with the closed form computed here in double.
  const double bd = 50.0, hd = 1e-2, xd = 1.0, ad = 3.0;
  const double expected = ad / bd + (xd - ad / bd) * std::exp(-bd * hd);
  EXPECT_NEAR(ehctl::exponential_step(T(xd), T(ad), T(bd), T(hd)), T(expected), T(1e-6));
  // b = 0: pure integration of a.
  EXPECT_NEAR(ehctl::exponential_step(T(1), T(2), T(0), T(0.5)), T(2), T(1e-6));
}

TEST(StatusTest, NamesFieldAndRule) {
  const ehctl::Status ok = ehctl::Status::ok();
  EXPECT_TRUE(ok.is_ok());
  const auto bad = ehctl::check::positive(0.0, "positive.v_s");
  EXPECT_FALSE(bad.is_ok());
  EXPECT_EQ(bad.code(), ehctl::StatusCode::kNotPositive);
  EXPECT_STREQ(bad.field(), "positive.v_s");
  EXPECT_STREQ(bad.rule(), "must be > 0");
  const auto nan = ehctl::check::non_negative(std::nan(""), "f_c");
  EXPECT_EQ(nan.code(), ehctl::StatusCode::kNotFinite);
  EXPECT_STREQ(EHCTL_BRANCH_FIELD(false, "f_s"), "negative.f_s");
}

}  // namespace
