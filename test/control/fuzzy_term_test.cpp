// Terms and norms of the fuzzy engine: hand-computed memberships and validation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ehctl/control/fuzzy/norms.hpp"
#include "ehctl/control/fuzzy/term.hpp"
#include "ehctl/control/fuzzy/variable.hpp"

namespace {

using namespace ehctl::control::fuzzy;

template <typename T>
class FuzzyTermTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(FuzzyTermTest, Scalars);

TYPED_TEST(FuzzyTermTest, TriangleByHand) {
  using T = TypeParam;
  const auto t = Term<T>::triangle(T(0), T(1), T(3));
  EXPECT_EQ(t.shape(), TermShape::kTriangle);
  EXPECT_EQ(t.membership(T(-1)), T(0));
  EXPECT_EQ(t.membership(T(0)), T(0));
  EXPECT_NEAR(t.membership(T(0.25)), T(0.25), T(1e-7));
  EXPECT_EQ(t.membership(T(1)), T(1));
  EXPECT_NEAR(t.membership(T(2)), T(0.5), T(1e-7));
  EXPECT_NEAR(t.membership(T(2.7)), T(0.15), T(1e-6));
  EXPECT_EQ(t.membership(T(3)), T(0));
  EXPECT_EQ(t.membership(T(4)), T(0));
  EXPECT_TRUE(t.validate());
}

TYPED_TEST(FuzzyTermTest, TrapezoidByHand) {
  using T = TypeParam;
  const auto t = Term<T>::trapezoid(T(-2), T(-1), T(1), T(3));
  EXPECT_EQ(t.shape(), TermShape::kTrapezoid);
  EXPECT_NEAR(t.membership(T(-1.5)), T(0.5), T(1e-7));
  EXPECT_EQ(t.membership(T(-1)), T(1));
  EXPECT_EQ(t.membership(T(0.3)), T(1));
  EXPECT_EQ(t.membership(T(1)), T(1));
  EXPECT_NEAR(t.membership(T(2.5)), T(0.25), T(1e-7));
  EXPECT_EQ(t.membership(T(-3)), T(0));
  EXPECT_EQ(t.membership(T(3.5)), T(0));
}

TYPED_TEST(FuzzyTermTest, ShouldersAreOneAtTheVerticalEdge) {
  using T = TypeParam;
  const auto left = Term<T>::triangle(T(0), T(0), T(2));  // MATLAB trimf [0 0 2]
  EXPECT_EQ(left.membership(T(0)), T(1));
  EXPECT_NEAR(left.membership(T(1)), T(0.5), T(1e-7));
  EXPECT_EQ(left.membership(T(-1e-3)), T(0));
  const auto right = Term<T>::trapezoid(T(0), T(1), T(2), T(2));
  EXPECT_EQ(right.membership(T(2)), T(1));
  EXPECT_EQ(right.membership(T(2.001)), T(0));
}

TYPED_TEST(FuzzyTermTest, ValidationNamesTheRule) {
  using T = TypeParam;
  EXPECT_FALSE(Term<T>{}.validate());  // default: zero width
  EXPECT_EQ(Term<T>::triangle(T(1), T(0), T(2)).validate().code(), ehctl::StatusCode::kOrdering);
  EXPECT_EQ(Term<T>::trapezoid(T(0), T(2), T(1), T(3)).validate().code(),
            ehctl::StatusCode::kOrdering);
  EXPECT_EQ(Term<T>::triangle(T(1), T(1), T(1)).validate().code(), ehctl::StatusCode::kOrdering);
  EXPECT_EQ(Term<T>::triangle(T(0), std::numeric_limits<T>::quiet_NaN(), T(1)).validate().code(),
            ehctl::StatusCode::kNotFinite);
}

TYPED_TEST(FuzzyTermTest, VariableClampsAndValidates) {
  using T = TypeParam;
  Variable<T, 2> v{T(-1), T(1)};
  EXPECT_FALSE(v.validate());  // no terms
  EXPECT_TRUE(v.add_term(Term<T>::triangle(T(-1), T(0), T(1))));
  EXPECT_TRUE(v.add_term(Term<T>::triangle(T(0), T(1), T(2))));
  EXPECT_FALSE(v.add_term(Term<T>::triangle(T(0), T(1), T(2))));  // full
  EXPECT_TRUE(v.validate());
  EXPECT_EQ(v.clamp(T(5)), T(1));
  EXPECT_EQ(v.clamp(T(-5)), T(-1));
  EXPECT_EQ(v.fallback(), T(0));  // NaN default → middle of the universe
  v.default_value = T(0.25);
  EXPECT_EQ(v.fallback(), T(0.25));
  v.maximum = T(-2);
  EXPECT_EQ(v.validate().code(), ehctl::StatusCode::kOrdering);
  EXPECT_STREQ(v.validate().field(), "range");
}

TYPED_TEST(FuzzyTermTest, Norms) {
  using T = TypeParam;
  EXPECT_EQ(t_norm(TNorm::kMinimum, T(0.5), T(0.25)), T(0.25));
  EXPECT_EQ(t_norm(TNorm::kProduct, T(0.5), T(0.25)), T(0.125));
  EXPECT_EQ(s_norm(SNorm::kMaximum, T(0.5), T(0.25)), T(0.5));
  EXPECT_EQ(s_norm(SNorm::kProbabilisticSum, T(0.5), T(0.25)), T(0.625));
}

}  // namespace
