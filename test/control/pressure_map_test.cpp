// Desired-pressure map: dead zone, hand values, monotonicity, clamp, NaN policy,
// least-squares fit recovering known coefficients, and validation.
#include "ehctl/control/pressure_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace {

using ehctl::StatusCode;
using ehctl::control::fit_pressure_map;
using ehctl::control::PressureMap;
using ehctl::control::PressureMapParams;

template <typename T>
class PressureMapTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(PressureMapTest, Scalars);

template <typename T>
double rel() {
  return std::is_same<T, float>::value ? 1e-6 : 1e-12;
}

TYPED_TEST(PressureMapTest, ZeroInsideTheIdleStroke) {
  using T = TypeParam;
  const PressureMap<T> map;
  ASSERT_TRUE(map.status());
  EXPECT_EQ(map.pressure(T(0)), T(0));
  EXPECT_EQ(map.pressure(T(-0.01)), T(0));            // pedal pulled back past rest
  EXPECT_EQ(map.pressure(T(3.4) * T(2.7e-3)), T(0));  // push rod 2.7 mm < 2.8 mm idle
  EXPECT_EQ(map.pressure_from_push_rod(T(2.8e-3)), T(0));
  EXPECT_GT(map.pressure_from_push_rod(T(2.81e-3)), T(0));
}

TYPED_TEST(PressureMapTest, HandValuesBeyondTheIdleStroke) {
  using T = TypeParam;
  const PressureMap<T> map;  // a = 1e8 Pa/m, b = 8e9 Pa/m², idle 2.8 mm, ratio 3.4
  // Push rod 12.8 mm: d = 10 mm, p = 1e8·0.01 + 8e9·1e-4 = 1e6 + 8e5 = 1.8 MPa.
  EXPECT_NEAR(double(map.pressure_from_push_rod(T(12.8e-3))), 1.8e6, 1.8e6 * rel<T>() * 10);
  // Pedal 3.4·22.8 mm = 77.52 mm: d = 20 mm, p = 2e6 + 3.2e6 = 5.2 MPa.
  EXPECT_NEAR(double(map.pressure(T(77.52e-3))), 5.2e6, 5.2e6 * rel<T>() * 10);
  // 10 MPa at d = (−1e8 + sqrt(1e16 + 3.2e17))/1.6e10 = 29.6535 mm, pedal 110.3 mm.
  const double d10 = (-1e8 + std::sqrt(1e16 + 3.2e17)) / 1.6e10;
  EXPECT_NEAR(double(map.pressure_from_push_rod(T(2.8e-3 + d10))), 10e6, 10e6 * rel<T>() * 10);
  EXPECT_NEAR(3.4 * (2.8e-3 + d10), 0.1104, 1e-4);
  EXPECT_NEAR(double(map.push_rod_stroke(T(0.034))), 0.01, 1e-9);
}

TYPED_TEST(PressureMapTest, ClampsAtPMaxAndStaysThere) {
  using T = TypeParam;
  const PressureMap<T> map;
  // 8e9·d² + 1e8·d = 1.5e7 at d = 37.5 mm exactly (sqrt(4.9e17) = 7e8).
  EXPECT_NEAR(double(map.saturation_push_rod_stroke()), 2.8e-3 + 37.5e-3, 1e-9);
  EXPECT_EQ(map.pressure_from_push_rod(T(0.0403)), T(15e6));
  EXPECT_EQ(map.pressure_from_push_rod(T(0.2)), T(15e6));
  EXPECT_EQ(map.pressure(std::numeric_limits<T>::infinity()), T(15e6));
  EXPECT_TRUE(std::isnan(map.pressure(std::numeric_limits<T>::quiet_NaN())));
}

TYPED_TEST(PressureMapTest, MonotoneNonDecreasingIncludingAConcaveCurve) {
  using T = TypeParam;
  PressureMapParams<T> concave;
  concave.a = T(8e8);  // vertex at −a/(2b) = 80 mm, value 32 MPa > p_max: allowed
  concave.b = T(-5e9);
  for (const auto& p : {PressureMapParams<T>{}, concave}) {
    const PressureMap<T> map(p);
    ASSERT_TRUE(map.status()) << map.status().field();
    T previous = map.pressure(T(-0.01));
    for (int i = 0; i <= 3000; ++i) {  // 0 … 300 mm pedal, beyond the clamp and the vertex
      const T value = map.pressure(T(i) * T(1e-4));
      EXPECT_GE(value, previous) << i;
      EXPECT_LE(value, p.p_max);
      previous = value;
    }
    EXPECT_EQ(previous, p.p_max);
  }
}

TYPED_TEST(PressureMapTest, ValidationNamesTheField) {
  using T = TypeParam;
  auto field = [](const PressureMapParams<T>& p) { return std::string(p.validate().field()); };
  PressureMapParams<T> p;
  EXPECT_TRUE(p.validate());
  p.pedal_ratio = T(0);
  EXPECT_EQ(field(p), "pedal_ratio");
  p = {};
  p.idle_stroke = T(-1e-3);
  EXPECT_EQ(field(p), "idle_stroke");
  p = {};
  p.a = T(-1);
  EXPECT_EQ(field(p), "a");
  p = {};
  p.b = std::numeric_limits<T>::quiet_NaN();
  EXPECT_EQ(field(p), "b");
  p = {};
  p.a = T(1e8);
  p.b = T(-1e10);  // vertex at 5 mm, 0.25 MPa < p_max: the curve would turn down
  EXPECT_EQ(field(p), "b");
  EXPECT_EQ(p.validate().code(), StatusCode::kOutOfRange);
  p = {};
  p.a = T(0);
  p.b = T(0);
  EXPECT_EQ(field(p), "b");
  p = {};
  p.p_max = T(0);
  EXPECT_EQ(field(p), "p_max");
  EXPECT_FALSE(PressureMap<T>(p).status());
}

TEST(PressureMapFitTest, RecoversKnownCoefficientsFromNoiseFreeData) {
  const double a = 2.3e8, b = 5.1e9;
  std::vector<double> x, p;
  for (int i = 0; i <= 40; ++i) {  // 0 … 40 mm push rod, some inside the idle stroke
    const double xi = i * 1e-3;
    const double d = xi - 2.8e-3;
    x.push_back(xi);
    p.push_back(d > 0 ? a * d + b * d * d : 0.0);
  }
  const auto fit = fit_pressure_map(x.data(), p.data(), x.size());
  ASSERT_TRUE(fit.status) << fit.status.field() << ": " << fit.status.rule();
  EXPECT_NEAR(fit.params.a, a, 1e-9 * a);
  EXPECT_NEAR(fit.params.b, b, 1e-9 * b);
  EXPECT_LT(fit.rms_residual, 1e-6);
  EXPECT_EQ(fit.points_used, 38u);         // 3 … 40 mm
  EXPECT_EQ(fit.params.pedal_ratio, 3.4);  // the rest comes from `base`
}

TEST(PressureMapFitTest, FloatDataAndNoisyDataFitClosely) {
  std::vector<float> x, p;
  double noise_sign = 1.0;
  for (int i = 3; i <= 40; ++i) {
    const double d = i * 1e-3 - 2.8e-3;
    x.push_back(float(i * 1e-3));
    p.push_back(float(1e8 * d + 8e9 * d * d + noise_sign * 1e4));  // ±0.01 MPa
    noise_sign = -noise_sign;
  }
  const auto fit = fit_pressure_map(x.data(), p.data(), x.size());
  ASSERT_TRUE(fit.status);
  EXPECT_NEAR(fit.params.a, 1e8, 0.01e8);
  EXPECT_NEAR(fit.params.b, 8e9, 0.01 * 8e9);
  EXPECT_NEAR(fit.rms_residual, 1e4, 0.1e4);
}

TEST(PressureMapFitTest, RejectsUnusableData) {
  const double x1[] = {0.001, 0.002, 0.010};  // only one point beyond idle
  const double p1[] = {0.0, 0.0, 1e6};
  EXPECT_EQ(fit_pressure_map(x1, p1, 3).status.code(), StatusCode::kInvalidInput);
  const double x2[] = {0.01, 0.02};
  const double p2[] = {1e6, std::nan("")};
  EXPECT_EQ(std::string(fit_pressure_map(x2, p2, 2).status.field()), "pressure");
  const double x3[] = {0.01, 0.02, 0.03};
  const double p3[] = {3e6, 2e6, 1e6};  // falling: a < 0 or non-monotone
  const auto bad = fit_pressure_map(x3, p3, 3);
  EXPECT_FALSE(bad.status);
  EXPECT_EQ(fit_pressure_map<double>(nullptr, p3, 3).status.code(), StatusCode::kInvalidInput);
}

}  // namespace

namespace {

// A P–S curve with a known idle stroke and quadratic, and a knee below p_min that the
// fit must leave out: recovered to round-off.
TEST(PressureMapIdleFit, RecoversIdleStrokeAndQuadraticFromData) {
  const double idle = 2.8e-3, a = 9e8, b = 2e10;
  std::vector<double> x, p;
  for (int i = 0; i <= 400; ++i) {
    const double xi = 1e-3 + 12e-3 * i / 400.0;
    const double d = xi - idle;
    x.push_back(xi);
    p.push_back(d <= 0 ? 2e4 * xi / idle : d * (a + b * d));  // knee below idle
  }
  const auto fit = ehctl::control::fit_pressure_map_with_idle(x.data(), p.data(), x.size(), 0.5e6,
                                                              1e9);
  ASSERT_TRUE(fit.status) << fit.status.field() << ": " << fit.status.rule();
  EXPECT_NEAR(fit.params.idle_stroke, idle, 1e-9);
  EXPECT_NEAR(fit.params.a / a, 1.0, 1e-6);
  EXPECT_NEAR(fit.params.b / b, 1.0, 1e-5);
  EXPECT_LT(fit.rms_residual, 1.0);
}

TEST(PressureMapIdleFit, TooFewPointsInTheRangeIsBadInput) {
  const double x[] = {1e-3, 2e-3, 3e-3}, p[] = {0.0, 0.0, 1e6};
  const auto fit = ehctl::control::fit_pressure_map_with_idle(x, p, 3, 0.5e6, 1e9);
  EXPECT_EQ(fit.status.code(), ehctl::StatusCode::kInvalidInput);
}

}  // namespace
