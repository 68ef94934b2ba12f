// Static friction models against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ehctl/friction/friction.hpp"

namespace {

using ehctl::StatusCode;
using ehctl::friction::CoulombViscous;
using ehctl::friction::FourLine;
using ehctl::friction::LugreSteady;
using ehctl::friction::StribeckShape;
using ehctl::friction::Tustin;

template <typename T>
class StaticFrictionTest : public ::testing::Test {
 protected:
  // float carries ~7 digits: compare relative to the force level.
  static T tol(T scale) { return scale * (std::is_same<T, float>::value ? T(2e-6) : T(1e-12)); }
};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(StaticFrictionTest, Scalars);

TYPED_TEST(StaticFrictionTest, CoulombViscousHandValues) {
  using T = TypeParam;
  typename CoulombViscous<T>::Params p;
  p.positive = {T(10), T(2)};
  p.negative = {T(12), T(3)};
  const CoulombViscous<T> m(p);
  ASSERT_TRUE(m.status());
  const auto s = m.initial_state();
  EXPECT_NEAR(m.force(s, T(0.5)), T(11), this->tol(T(11)));    // 10 + 2·0.5
  EXPECT_NEAR(m.force(s, T(-0.5)), T(-13.5), this->tol(T(13)));  // −12 + 3·(−0.5)
  EXPECT_EQ(m.force(s, T(0)), T(0));
  EXPECT_EQ(m.breakaway_force(T(1)), T(10));
  EXPECT_EQ(m.breakaway_force(T(-1)), T(12));
}

TYPED_TEST(StaticFrictionTest, TustinExponentialAndGaussianHandValues) {
  using T = TypeParam;
  typename Tustin<T>::Params p;
  p.positive = {T(100), T(300), T(0.01), T(50)};
  p.negative = {T(120), T(250), T(0.02), T(40)};
  const auto s = ehctl::friction::NoState{};
  {
    const Tustin<T> m(p);
    // v = 0.01: 100 + 200·e^-1 + 0.5
    EXPECT_NEAR(m.force(s, T(0.01)), T(100 + 200 * std::exp(-1.0) + 0.5), this->tol(T(300)));
    // v = −0.04: −(120 + 130·e^-2) + 40·(−0.04)
    EXPECT_NEAR(m.force(s, T(-0.04)), T(-(120 + 130 * std::exp(-2.0)) - 1.6), this->tol(T(300)));
  }
  p.shape = StribeckShape::kGaussian;
  {
    const Tustin<T> m(p);
    EXPECT_NEAR(m.force(s, T(0.02)), T(100 + 200 * std::exp(-4.0) + 1.0), this->tol(T(300)));
    EXPECT_NEAR(m.force(s, T(-0.02)), T(-(120 + 130 * std::exp(-1.0)) - 0.8), this->tol(T(300)));
    // Near rest both shapes approach f_s.
    EXPECT_NEAR(m.force(s, T(1e-9)), T(300), T(1e-3));
  }
  EXPECT_EQ(Tustin<T>(p).force(s, T(0)), T(0));
}

TYPED_TEST(StaticFrictionTest, TustinRejectsNonPhysicalParameters) {
  using T = TypeParam;
  typename Tustin<T>::Params p;
  p.negative.f_s = p.negative.f_c - T(1);
  auto st = p.validate();
  EXPECT_EQ(st.code(), StatusCode::kOrdering);
  EXPECT_STREQ(st.field(), "negative.f_s");

  p = {};
  p.positive.v_s = T(0);
  st = p.validate();
  EXPECT_EQ(st.code(), StatusCode::kNotPositive);
  EXPECT_STREQ(st.field(), "positive.v_s");

  p = {};
  p.positive.f_v = std::numeric_limits<T>::quiet_NaN();
  st = p.validate();
  EXPECT_EQ(st.code(), StatusCode::kNotFinite);
  EXPECT_STREQ(st.field(), "positive.f_v");

  p = {};
  p.negative.f_c = T(-5);
  EXPECT_STREQ(p.validate().field(), "negative.f_c");
  EXPECT_FALSE(Tustin<T>(p).status());
}

TYPED_TEST(StaticFrictionTest, FourLineDefaultsAreTheLinearisationOfTableTwoTustin) {
  using T = TypeParam;
  typename Tustin<T>::Params tp;  // exponential shape, paper B Table 2 levels
  const auto derived = FourLine<T>::from_tustin(tp, T(0.1), T(0.1));
  const typename FourLine<T>::Params defaults;
  for (auto [d, e] : {std::pair{derived.positive, defaults.positive},
                      std::pair{derived.negative, defaults.negative}}) {
    EXPECT_NEAR(d.f_zero, e.f_zero, T(1e-3));
    EXPECT_NEAR(d.v_min, e.v_min, T(1e-6));
    EXPECT_NEAR(d.f_min, e.f_min, T(1e-3));
    EXPECT_NEAR(d.f_max, e.f_max, T(1e-3));
  }
  // Exponential Tustin minimum, analytically: v* = v_s·ln((f_s − f_c)/(v_s·f_v)).
  const auto& b = tp.positive;
  const double v_star = double(b.v_s) * std::log(double(b.f_s - b.f_c) / double(b.v_s * b.f_v));
  EXPECT_NEAR(double(derived.positive.v_min), v_star, 1e-6);
}

TYPED_TEST(StaticFrictionTest, FourLinePassesThroughItsPointsAndIsContinuous) {
  using T = TypeParam;
  const FourLine<T> m;
  const auto s = m.initial_state();
  const auto& p = m.params().positive;
  EXPECT_NEAR(m.force(s, T(1e-9)), p.f_zero, T(1e-3));
  EXPECT_NEAR(m.force(s, p.v_min), p.f_min, this->tol(T(500)));
  EXPECT_NEAR(m.force(s, p.v_max), p.f_max, this->tol(T(500)) * 10);
  const T eps = p.v_min * T(1e-5);
  EXPECT_NEAR(m.force(s, p.v_min - eps), m.force(s, p.v_min + eps), T(0.01));
  const auto& n = m.params().negative;
  EXPECT_NEAR(m.force(s, -n.v_min), -n.f_min, this->tol(T(500)));
  EXPECT_EQ(m.force(s, T(0)), T(0));
  // Beyond v_max the high line extrapolates: slope (f_max − f_min)/(v_max − v_min).
  const T slope = (p.f_max - p.f_min) / (p.v_max - p.v_min);
  EXPECT_NEAR(m.force(s, T(0.2)), p.f_max + slope * T(0.1), T(1e-3));
}

TYPED_TEST(StaticFrictionTest, FourLineFromLinesRoundTrips) {
  using T = TypeParam;
  const typename FourLine<T>::Branch b;
  const auto rebuilt = FourLine<T>::from_lines(b.low_line(), b.high_line(), b.v_max);
  EXPECT_NEAR(rebuilt.f_zero, b.f_zero, T(1e-3));
  EXPECT_NEAR(rebuilt.v_min, b.v_min, T(1e-5));
  EXPECT_NEAR(rebuilt.f_min, b.f_min, T(1e-2));
  EXPECT_NEAR(rebuilt.f_max, b.f_max, T(1e-2));
  // Parallel lines do not cross: the result must fail validation, not pass silently.
  const auto parallel = FourLine<T>::from_lines({T(100), T(1)}, {T(50), T(1)}, T(0.1));
  typename FourLine<T>::Params p;
  p.positive = parallel;
  EXPECT_FALSE(p.validate());
}

TYPED_TEST(StaticFrictionTest, LugreSteadyIsStribeckGaussianPlusViscous) {
  using T = TypeParam;
  const LugreSteady<T> m;  // Table 2
  const auto s = m.initial_state();
  // v = 0.00756 = v_s: 163.152 + (456.037 − 163.152)·e^-1 + 175.202·0.00756
  const double f_pos = 163.152 + (456.037 - 163.152) * std::exp(-1.0) + 175.202 * 0.00756;
  EXPECT_NEAR(m.force(s, T(0.00756)), T(f_pos), this->tol(T(500)) * 10);
  // v = −0.1: −(194.730 + (372.657 − 194.730)·e^{−(0.1/0.00966)^2}) − 145.923·0.1
  const double f_neg =
      -(194.730 + (372.657 - 194.730) * std::exp(-std::pow(0.1 / 0.00966, 2))) - 14.5923;
  EXPECT_NEAR(m.force(s, T(-0.1)), T(f_neg), this->tol(T(500)) * 10);
  EXPECT_EQ(m.force(s, T(0)), T(0));
}

}  // namespace
