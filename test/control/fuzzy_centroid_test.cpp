// Exact centroid of clipped/scaled terms against closed forms.
#include "ehctl/control/fuzzy/centroid.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace {

using namespace ehctl::control::fuzzy;

template <typename T>
class FuzzyCentroidTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(FuzzyCentroidTest, Scalars);

// Trapezoid (a,0)-(p,h)-(q,h)-(d,0) as left triangle + rectangle + right triangle.
double trapezoid_centroid(double a, double p, double q, double d, double h) {
  const double a1 = h * (p - a) / 2, x1 = a + 2 * (p - a) / 3;
  const double a2 = h * (q - p), x2 = (p + q) / 2;
  const double a3 = h * (d - q) / 2, x3 = q + (d - q) / 3;
  return (a1 * x1 + a2 * x2 + a3 * x3) / (a1 + a2 + a3);
}
double trapezoid_area(double a, double p, double q, double d, double h) {
  return h * ((p - a) / 2 + (q - p) + (d - q) / 2);
}

template <typename T>
T tol() {
  return std::is_same<T, float>::value ? T(2e-6) : T(1e-13);
}

TYPED_TEST(FuzzyCentroidTest, FullTriangleIsTheMeanOfItsCorners) {
  using T = TypeParam;
  const std::array<ImpliedTerm<T>, 1> s{
      ImpliedTerm<T>::make(Term<T>::triangle(T(-1), T(0.5), T(3)), T(1), Implication::kMinimum)};
  const auto c = exact_centroid<T, 1>(s.data(), 1, T(-5), T(5));
  EXPECT_NEAR(c.value, T((-1 + 0.5 + 3) / 3.0), tol<T>());
  EXPECT_NEAR(c.area, T(2), tol<T>());
}

TYPED_TEST(FuzzyCentroidTest, ClippedTriangleAgainstClosedForm) {
  using T = TypeParam;
  for (double h : {0.05, 0.3, 0.5, 0.77, 0.999}) {
    const double a = -0.4, b = 0.1, c = 1.3;
    const double p = a + h * (b - a), q = c - h * (c - b);
    const std::array<ImpliedTerm<T>, 1> s{
        ImpliedTerm<T>::make(Term<T>::triangle(T(a), T(b), T(c)), T(h), Implication::kMinimum)};
    const auto r = exact_centroid<T, 1>(s.data(), 1, T(-2), T(2));
    EXPECT_NEAR(r.value, T(trapezoid_centroid(a, p, q, c, h)), tol<T>()) << h;
    EXPECT_NEAR(r.area, T(trapezoid_area(a, p, q, c, h)), tol<T>()) << h;
  }
}

TYPED_TEST(FuzzyCentroidTest, ClippedTrapezoidAgainstClosedForm) {
  using T = TypeParam;
  for (double h : {0.1, 0.6, 1.0}) {
    const double a = 1, b = 2, c = 2.5, d = 5;
    const double p = a + h * (b - a), q = d - h * (d - c);
    const std::array<ImpliedTerm<T>, 1> s{ImpliedTerm<T>::make(
        Term<T>::trapezoid(T(a), T(b), T(c), T(d)), T(h), Implication::kMinimum)};
    const auto r = exact_centroid<T, 1>(s.data(), 1, T(0), T(6));
    EXPECT_NEAR(r.value, T(trapezoid_centroid(a, p, q, d, h)), T(10) * tol<T>()) << h;
    EXPECT_NEAR(r.area, T(trapezoid_area(a, p, q, d, h)), T(10) * tol<T>()) << h;
  }
}

TYPED_TEST(FuzzyCentroidTest, ProductImplicationScalesWithoutMovingTheCentroid) {
  using T = TypeParam;
  const std::array<ImpliedTerm<T>, 1> s{
      ImpliedTerm<T>::make(Term<T>::triangle(T(0), T(1), T(4)), T(0.3), Implication::kProduct)};
  const auto r = exact_centroid<T, 1>(s.data(), 1, T(-1), T(5));
  EXPECT_NEAR(r.value, T(5.0 / 3.0), tol<T>());
  EXPECT_NEAR(r.area, T(0.6), tol<T>());
}

TYPED_TEST(FuzzyCentroidTest, UniverseCutsTheAggregate) {
  using T = TypeParam;
  // Triangle [0, 1, 2] integrated over [0, 1] only: a right triangle, centroid 2/3.
  const std::array<ImpliedTerm<T>, 1> s{
      ImpliedTerm<T>::make(Term<T>::triangle(T(0), T(1), T(2)), T(1), Implication::kMinimum)};
  const auto r = exact_centroid<T, 1>(s.data(), 1, T(0), T(1));
  EXPECT_NEAR(r.value, T(2.0 / 3.0), tol<T>());
  EXPECT_NEAR(r.area, T(0.5), tol<T>());
}

TYPED_TEST(FuzzyCentroidTest, OverlappingClippedTrianglesAgainstHandIntegration) {
  using T = TypeParam;
  // ZE [-1,0,1] clipped at 0.75 and PS [0,1,2] clipped at 0.25. Upper envelope:
  // rise of ZE on [-1,-0.25], plateau 0.75 to 0.25, ZE falling to 0.75 (y = 0.25),
  // PS plateau 0.25 to 1.75, PS falling to 2.
  const std::array<ImpliedTerm<T>, 2> s{
      ImpliedTerm<T>::make(Term<T>::triangle(T(-1), T(0), T(1)), T(0.75), Implication::kMinimum),
      ImpliedTerm<T>::make(Term<T>::triangle(T(0), T(1), T(2)), T(0.25), Implication::kMinimum)};
  // Pieces: (x0,y0,x1,y1)
  const double pieces[][4] = {{-1, 0, -0.25, 0.75},
                              {-0.25, 0.75, 0.25, 0.75},
                              {0.25, 0.75, 0.75, 0.25},
                              {0.75, 0.25, 1.75, 0.25},
                              {1.75, 0.25, 2, 0}};
  double area = 0, moment = 0;
  for (const auto& pc : pieces) {
    const double w = pc[2] - pc[0];
    area += w * (pc[1] + pc[3]) / 2;
    moment += w * (pc[0] * (2 * pc[1] + pc[3]) + pc[2] * (pc[1] + 2 * pc[3])) / 6;
  }
  const auto r = exact_centroid<T, 2>(s.data(), 2, T(-1), T(2));
  EXPECT_NEAR(r.value, T(moment / area), tol<T>());
  EXPECT_NEAR(r.area, T(area), tol<T>());
}

TYPED_TEST(FuzzyCentroidTest, ThreeLinesMeetingInsideOneIntervalAreSplitCorrectly) {
  using T = TypeParam;
  // Wide, low plateau with a narrow tall spike whose edges cross it, and a third term
  // rising through both: exercises the split recursion.
  const std::array<ImpliedTerm<T>, 3> s{
      ImpliedTerm<T>::make(Term<T>::trapezoid(T(0), T(0.1), T(3.9), T(4)), T(0.3),
                           Implication::kMinimum),
      ImpliedTerm<T>::make(Term<T>::triangle(T(1), T(2), T(3)), T(1), Implication::kMinimum),
      ImpliedTerm<T>::make(Term<T>::triangle(T(0), T(4), T(4)), T(1), Implication::kMinimum)};
  // Brute force: very fine trapezoid rule (piecewise-linear integrand, error ~h²).
  const int n = 2000000;
  double area = 0, moment = 0;
  auto mu = [&](double x) {
    double m = 0;
    for (const auto& si : s) m = std::fmax(m, double(si.value(T(x))));
    return m;
  };
  double prev = mu(0);
  for (int k = 1; k <= n; ++k) {
    const double x0 = 4.0 * (k - 1) / n, x1 = 4.0 * k / n;
    const double cur = mu(x1);
    area += (x1 - x0) * (prev + cur) / 2;
    moment += (x1 - x0) * (x0 * prev + x1 * cur) / 2;
    prev = cur;
  }
  const auto r = exact_centroid<T, 3>(s.data(), 3, T(0), T(4));
  const T loose = std::is_same<T, float>::value ? T(2e-5) : T(1e-9);
  EXPECT_NEAR(r.value, T(moment / area), loose);
  EXPECT_NEAR(r.area, T(area), loose);
}

TYPED_TEST(FuzzyCentroidTest, NothingToIntegrateGivesNaNAndZeroArea) {
  using T = TypeParam;
  const auto r = exact_centroid<T, 1>(nullptr, 0, T(0), T(1));
  EXPECT_TRUE(std::isnan(r.value));
  EXPECT_EQ(r.area, T(0));
  // A shape entirely outside the universe.
  const std::array<ImpliedTerm<T>, 1> s{
      ImpliedTerm<T>::make(Term<T>::triangle(T(5), T(6), T(7)), T(1), Implication::kMinimum)};
  const auto outside = exact_centroid<T, 1>(s.data(), 1, T(0), T(1));
  EXPECT_TRUE(std::isnan(outside.value));
  EXPECT_EQ(outside.area, T(0));
}

}  // namespace
