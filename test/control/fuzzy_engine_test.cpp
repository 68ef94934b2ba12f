// The Mamdani engine: rule firing by hand, min vs product, don't care / NOT / OR /
// weights, fallbacks, and the acceptance check: the 7×7, 49-rule PD table matches an
// independently computed exact centroid to 1e-9 over many random inputs.
#include "ehctl/control/fuzzy/engine.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "ehctl/control/fuzzy_friction_controller.hpp"
#include "malloc_counter.hpp"

namespace {

using namespace ehctl::control::fuzzy;

std::string scientific(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3e", x);
  return text;
}
using ehctl::control::FuzzyFrictionController;
using ehctl::control::kFuzzyPdRules;

template <typename T>
using PdEngine = typename FuzzyFrictionController<T>::Engine;

template <typename T>
PdEngine<T> pd_engine(TNorm conjunction = TNorm::kMinimum,
                      Implication implication = Implication::kMinimum) {
  auto p = FuzzyFrictionController<T>::module_params(kFuzzyPdRules, conjunction);
  p.implication = implication;
  return PdEngine<T>(p);
}

// ---- an independent reference, written the way a textbook states Mamdani ----------
// Terms are MATLAB's trimf with divisions; firing is the literal 7×7 double loop over
// the table; the aggregate is evaluated point-wise as max_k min(α_k, μ_k(x)).
struct Reference {
  static double trimf(double x, double a, double b, double c) {
    double left = b > a ? (x - a) / (b - a) : (x >= a ? 1.0 : 0.0);
    double right = c > b ? (c - x) / (c - b) : (x <= c ? 1.0 : 0.0);
    return std::max(0.0, std::min(left, right));
  }
  static double center(int k) { return (k - 3) / 3.0; }
  static double term(int k, double x) {
    return trimf(x, center(k) - 1.0 / 3, center(k), center(k) + 1.0 / 3);
  }

  bool product_and = false;
  bool product_implication = false;
  std::array<double, 7> alpha{};

  void fire(double e, double de) {
    e = std::clamp(e, -1.0, 1.0);
    de = std::clamp(de, -1.0, 1.0);
    alpha.fill(0.0);
    for (int i = 0; i < 7; ++i)
      for (int j = 0; j < 7; ++j) {
        const double a = term(i, e), b = term(j, de);
        const double h = product_and ? a * b : std::min(a, b);
        const int k = kFuzzyPdRules[i][j];
        alpha[k] = std::max(alpha[k], h);
      }
  }
  double mu(double x) const {
    double m = 0;
    for (int k = 0; k < 7; ++k) {
      const double t = term(k, x);
      m = std::max(m, product_implication ? alpha[k] * t : std::min(alpha[k], t));
    }
    return m;
  }

  // Symbolic: breakpoints are every corner, every clip-level crossing and every
  // pairwise crossing of the lines that make up the implied terms; between sorted
  // breakpoints μ is linear, so the two-point rule per piece is exact.
  double symbolic_centroid() const {
    const double lo = -4.0 / 3, hi = 4.0 / 3;
    struct Line {
      double slope, offset;
    };
    std::vector<double> xs = {lo, hi};
    std::vector<Line> lines;
    for (int k = 0; k < 7; ++k) {
      if (alpha[k] <= 0) continue;
      const double a = center(k) - 1.0 / 3, b = center(k), c = center(k) + 1.0 / 3;
      xs.insert(xs.end(), {a, b, c});
      if (product_implication) {
        lines.push_back({alpha[k] * 3, -alpha[k] * 3 * a});
        lines.push_back({-alpha[k] * 3, alpha[k] * 3 * c});
      } else {
        xs.push_back(a + alpha[k] * (b - a));
        xs.push_back(c - alpha[k] * (c - b));
        lines.push_back({3, -3 * a});
        lines.push_back({-3, 3 * c});
        lines.push_back({0, alpha[k]});
      }
    }
    for (std::size_t p = 0; p < lines.size(); ++p)
      for (std::size_t q = p + 1; q < lines.size(); ++q) {
        const double ds = lines[p].slope - lines[q].slope;
        if (ds == 0) continue;
        const double x = (lines[q].offset - lines[p].offset) / ds;
        if (x > lo && x < hi) xs.push_back(x);
      }
    std::sort(xs.begin(), xs.end());
    long double area = 0, moment = 0;
    for (std::size_t n = 0; n + 1 < xs.size(); ++n) {
      const long double x0 = xs[n], x1 = xs[n + 1], y0 = mu(xs[n]), y1 = mu(xs[n + 1]);
      area += (x1 - x0) * (y0 + y1) / 2;
      moment += (x1 - x0) * (x0 * (2 * y0 + y1) + x1 * (y0 + 2 * y1)) / 6;
    }
    return static_cast<double>(moment / area);
  }

  // Brute force: composite trapezoid rule on n points (error O(h²) at each kink).
  double sampled_centroid(int n) const {
    const double lo = -4.0 / 3, hi = 4.0 / 3, h = (hi - lo) / n;
    long double area = 0, moment = 0;
    double prev = mu(lo);
    for (int k = 1; k <= n; ++k) {
      const double x0 = lo + (k - 1) * h, x1 = lo + k * h;
      const double cur = mu(x1);
      area += h * (prev + cur) / 2;
      moment += h * (x0 * prev + x1 * cur) / 2;
      prev = cur;
    }
    return static_cast<double>(moment / area);
  }
};

// Inputs that hit the interesting places: random, term centres and feet, out of range.
std::vector<std::array<double, 2>> test_inputs(int random_count) {
  std::vector<std::array<double, 2>> in;
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  for (int k = 0; k < random_count; ++k) in.push_back({u(rng), u(rng)});
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j) in.push_back({i / 3.0, j / 6.0});
  in.push_back({5.0, -7.0});
  return in;
}

struct Case {
  TNorm conjunction;
  Implication implication;
};

class FuzzyPdTableExactness : public ::testing::TestWithParam<Case> {};

// The engine's output against the symbolic centroid on 5000 inputs; returns the worst
// absolute difference (also recorded as a test property).
double expect_symbolic_centroid(const PdEngine<double>& engine, const Case& c) {
  Reference ref;
  ref.product_and = c.conjunction == TNorm::kProduct;
  ref.product_implication = c.implication == Implication::kProduct;
  double worst = 0;
  for (const auto& x : test_inputs(5000)) {
    ref.fire(x[0], x[1]);
    const auto r = engine.evaluate({x[0], x[1]});
    EXPECT_TRUE(r.ok());
    if (!r.ok()) return std::numeric_limits<double>::infinity();
    const double expected = ref.symbolic_centroid();
    worst = std::max(worst, std::abs(r.outputs[0] - expected));
    EXPECT_NEAR(r.outputs[0], expected, 1e-9) << x[0] << ", " << x[1];
    if (std::abs(r.outputs[0] - expected) > 1e-9) return worst;
  }
  ::testing::Test::RecordProperty("worst_abs_error_vs_symbolic", scientific(worst));
  return worst;
}

TEST_P(FuzzyPdTableExactness, MatchesAnExactCentroidTo1e9On49RulePdTable) {
  const Case c = GetParam();
  const auto engine = pd_engine<double>(c.conjunction, c.implication);
  ASSERT_TRUE(engine.status());
  EXPECT_LT(expect_symbolic_centroid(engine, c), 1e-12);  // in fact both are exact up to rounding
}

// The same against the general path (fast_path off: sorted breakpoints, envelope
// search), which non-partition term sets take.
TEST_P(FuzzyPdTableExactness, GeneralPathMatchesAnExactCentroidTo1e9On49RulePdTable) {
  const Case c = GetParam();
  auto p = FuzzyFrictionController<double>::module_params(kFuzzyPdRules, c.conjunction);
  p.implication = c.implication;
  p.fast_path = false;
  const PdEngine<double> engine(p);
  ASSERT_TRUE(engine.status());
  ASSERT_FALSE(engine.fast_rules());
  ASSERT_FALSE(engine.fast_centroid(0));
  EXPECT_LT(expect_symbolic_centroid(engine, c), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(AllMethods, FuzzyPdTableExactness,
                         ::testing::Values(Case{TNorm::kMinimum, Implication::kMinimum},
                                           Case{TNorm::kProduct, Implication::kMinimum},
                                           Case{TNorm::kMinimum, Implication::kProduct},
                                           Case{TNorm::kProduct, Implication::kProduct}));

TEST(FuzzyPdTable, MatchesTwoMillionPointTrapezoidIntegrationTo1e9) {
  const auto engine = pd_engine<double>();
  Reference ref;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0;
  for (int k = 0; k < 12; ++k) {
    const double e = u(rng), de = u(rng);
    ref.fire(e, de);
    const double got = engine.evaluate({e, de}).outputs[0];
    const double sampled = ref.sampled_centroid(2000000);
    worst = std::max(worst, std::abs(got - sampled));
    EXPECT_NEAR(got, sampled, 1e-9) << e << ", " << de;
  }
  RecordProperty("worst_abs_error_vs_sampled", scientific(worst));
}

TEST(FuzzyPdTable, FloatAgreesWithDoubleToFloatPrecision) {
  const auto engine_d = pd_engine<double>();
  const auto engine_f = pd_engine<float>();
  for (const auto& x : test_inputs(2000)) {
    const double d = engine_d.evaluate({x[0], x[1]}).outputs[0];
    const float f =
        engine_f.evaluate({static_cast<float>(x[0]), static_cast<float>(x[1])}).outputs[0];
    // float inputs are rounded before fuzzification; the surface has slope <= ~3.
    EXPECT_NEAR(f, d, 2e-6) << x[0] << ", " << x[1];
  }
}

template <typename T>
class FuzzyEngineTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(FuzzyEngineTest, Scalars);

TYPED_TEST(FuzzyEngineTest, ProductAndMinimumTNormsFireByHand) {
  using T = TypeParam;
  // e = 0.1: ZE 0.7, PS 0.3; de = 0.2: ZE 0.4, PS 0.6. Rules (ZE,ZE)→ZE, (ZE,PS)→PS,
  // (PS,ZE)→PS, (PS,PS)→PM.
  typename PdEngine<T>::Activations a;
  ASSERT_TRUE(pd_engine<T>(TNorm::kMinimum).activate({T(0.1), T(0.2)}, a));
  EXPECT_NEAR(a[0][3], T(0.4), T(1e-6));
  EXPECT_NEAR(a[0][4], T(0.6), T(1e-6));  // max(min(.7,.6), min(.3,.4))
  EXPECT_NEAR(a[0][5], T(0.3), T(1e-6));
  EXPECT_EQ(a[0][0] + a[0][1] + a[0][2] + a[0][6], T(0));
  ASSERT_TRUE(pd_engine<T>(TNorm::kProduct).activate({T(0.1), T(0.2)}, a));
  EXPECT_NEAR(a[0][3], T(0.28), T(1e-6));
  EXPECT_NEAR(a[0][4], T(0.42), T(1e-6));  // max(.7·.6, .3·.4)
  EXPECT_NEAR(a[0][5], T(0.18), T(1e-6));
  const T u_min = pd_engine<T>(TNorm::kMinimum).evaluate({T(0.1), T(0.2)}).outputs[0];
  const T u_prod = pd_engine<T>(TNorm::kProduct).evaluate({T(0.1), T(0.2)}).outputs[0];
  EXPECT_GT(std::abs(u_min - u_prod), T(1e-3));
}

TYPED_TEST(FuzzyEngineTest, SingleFiredRuleGivesItsTermCentroid) {
  using T = TypeParam;
  const auto engine = pd_engine<T>();
  // e = PS exactly, de = ZE exactly → only (PS, ZE) → PS fires, at 1.
  const auto r = engine.evaluate({T(1) / T(3), T(0)});
  EXPECT_TRUE(r.ok());
  EXPECT_NEAR(r.outputs[0], T(1) / T(3), T(1e-6));
  EXPECT_NEAR(engine.evaluate({T(1), T(1)}).outputs[0], T(1), T(1e-6));  // PB whole
  EXPECT_NEAR(engine.evaluate({T(-1), T(-1)}).outputs[0], T(-1), T(1e-6));
}

TYPED_TEST(FuzzyEngineTest, InputsAreClampedToTheUniverse) {
  using T = TypeParam;
  const auto engine = pd_engine<T>();
  EXPECT_EQ(engine.evaluate({T(7), T(-0.2)}).outputs[0],
            engine.evaluate({T(1), T(-0.2)}).outputs[0]);
  EXPECT_EQ(engine.evaluate({T(-1e30), T(0.5)}).outputs[0],
            engine.evaluate({T(-1), T(0.5)}).outputs[0]);
}

TYPED_TEST(FuzzyEngineTest, NonFiniteInputGivesNaNAndAFault) {
  using T = TypeParam;
  const auto engine = pd_engine<T>();
  for (T bad : {std::numeric_limits<T>::quiet_NaN(), std::numeric_limits<T>::infinity()}) {
    const auto r = engine.evaluate({T(0.1), bad});
    EXPECT_EQ(r.fault, EvaluationFault::kNonFiniteInput);
    EXPECT_FALSE(r.ok());
    EXPECT_TRUE(std::isnan(r.outputs[0]));
  }
}

// A small hand system: one input x on [0, 2] with LO = [0,0,2] (shoulder) and
// HI = [0,2,2]; one output y on [0, 1] with two trapezoids.
template <typename T>
typename Engine<T, 2, 1, 4, 8>::Params small_system() {
  using E = Engine<T, 2, 1, 4, 8>;
  typename E::Params p;
  typename E::VariableType x{T(0), T(2)};
  x.add_term(Term<T>::triangle(T(0), T(0), T(2)));
  x.add_term(Term<T>::triangle(T(0), T(2), T(2)));
  typename E::VariableType z{T(0), T(2)};
  z.add_term(Term<T>::triangle(T(0), T(0), T(2)));
  z.add_term(Term<T>::triangle(T(0), T(2), T(2)));
  typename E::VariableType y{T(0), T(1)};
  y.add_term(Term<T>::trapezoid(T(0), T(0), T(0.25), T(0.5)));
  y.add_term(Term<T>::trapezoid(T(0.5), T(0.75), T(1), T(1)));
  p.add_input(x);
  p.add_input(z);
  p.add_output(y);
  return p;
}

TYPED_TEST(FuzzyEngineTest, DontCareNotOrAndWeights) {
  using T = TypeParam;
  using E = Engine<T, 2, 1, 4, 8>;
  using R = typename E::RuleType;
  typename E::Activations a;
  {  // IF x is HI (z don't care) THEN y is 1, weight 0.5
    auto p = small_system<T>();
    p.add_rule(R::make({1, R::kAny}, {1}, T(0.5)));
    const E e(p);
    ASSERT_TRUE(e.status());
    ASSERT_TRUE(e.activate({T(1.5), T(0)}, a));
    EXPECT_NEAR(a[0][1], T(0.5 * 0.75), T(1e-6));
  }
  {  // IF x is NOT HI OR z is HI THEN y is 0
    auto p = small_system<T>();
    auto r = R::make({1, 1}, {0}, T(1), Connective::kOr);
    r.negate(0);
    p.add_rule(r);
    const E e(p);
    ASSERT_TRUE(e.activate({T(1.5), T(0.5)}, a));
    EXPECT_NEAR(a[0][0], T(0.25), T(1e-6));  // max(1 − 0.75, 0.25)
    ASSERT_TRUE(e.activate({T(0.5), T(1.8)}, a));
    EXPECT_NEAR(a[0][0], T(0.9), T(1e-6));  // max(0.75, 0.9)
  }
  {  // OR with a don't care ignores that input (neutral 0), probabilistic-sum OR
    auto p = small_system<T>();
    p.disjunction = SNorm::kProbabilisticSum;
    p.add_rule(R::make({0, R::kAny}, {0}, T(1), Connective::kOr));
    p.add_rule(R::make({0, 1}, {1}, T(1), Connective::kOr));
    const E e(p);
    ASSERT_TRUE(e.activate({T(1.5), T(1)}, a));
    EXPECT_NEAR(a[0][0], T(0.25), T(1e-6));
    EXPECT_NEAR(a[0][1], T(0.25 + 0.5 - 0.125), T(1e-6));
  }
}

TYPED_TEST(FuzzyEngineTest, NoRuleFiredGivesTheFallbackAndSaysSo) {
  using T = TypeParam;
  using E = Engine<T, 2, 1, 4, 8>;
  using R = typename E::RuleType;
  auto p = small_system<T>();
  p.add_rule(R::make({1, 1}, {1}));  // fires only when x > 0 and z > 0
  E e(p);
  auto r = e.evaluate({T(0), T(1)});
  EXPECT_EQ(r.defaulted, 1u);
  EXPECT_EQ(r.fault, EvaluationFault::kNone);
  EXPECT_EQ(r.outputs[0], T(0.5));  // middle of [0, 1], MATLAB's choice
  p.outputs[0].default_value = T(0.1);
  e = E(p);
  EXPECT_EQ(e.evaluate({T(0), T(1)}).outputs[0], T(0.1));
  // Single rule, x = z = 2: y's HI trapezoid fully: centroid of (0.5,0)-(0.75,1)-(1,1).
  r = e.evaluate({T(2), T(2)});
  EXPECT_TRUE(r.ok());
  const double cx = (0.125 * (0.5 + 2 * 0.25 / 3) + 0.25 * 0.875) / 0.375;
  EXPECT_NEAR(r.outputs[0], T(cx), T(1e-6));
}

TYPED_TEST(FuzzyEngineTest, InvalidParamsAreReportedAndEvaluateSafely) {
  using T = TypeParam;
  using E = Engine<T, 2, 1, 4, 8>;
  using R = typename E::RuleType;
  {
    auto p = small_system<T>();
    p.add_rule(R::make({2, 0}, {0}));  // input 0 has terms 0..1
    const E e(p);
    EXPECT_STREQ(e.status().field(), "rules.antecedent");
    const auto r = e.evaluate({T(1), T(1)});
    EXPECT_EQ(r.fault, EvaluationFault::kInvalidEngine);
    EXPECT_TRUE(std::isnan(r.outputs[0]));
  }
  {
    auto p = small_system<T>();
    p.add_rule(R::make({0, 0}, {5}));
    EXPECT_STREQ(E(p).status().field(), "rules.consequent");
  }
  {
    auto p = small_system<T>();
    p.add_rule(R::make({0, 0}, {0}, T(1.5)));
    EXPECT_STREQ(E(p).status().field(), "rules.weight");
  }
  {
    auto p = small_system<T>();
    p.inputs[1].minimum = T(3);
    EXPECT_STREQ(E(p).status().field(), "range");
  }
  {
    typename E::Params p;
    EXPECT_STREQ(E(p).status().field(), "input_count");
    auto q = small_system<T>();
    EXPECT_FALSE(q.add_input(q.inputs[0]));  // capacity 2
  }
}

TYPED_TEST(FuzzyEngineTest, TenThousandEvaluationsAllocateNothing) {
  using T = TypeParam;
  const auto engine = pd_engine<T>();
  volatile T sink = T(0);
  ehctl::test::AllocationCounter counter;
  for (int k = 0; k < 10000; ++k) {
    const T e = T(1.1) * std::sin(T(k) * T(0.013));
    const T de = T(1.1) * std::cos(T(k) * T(0.007));
    sink = sink + engine.evaluate({e, de}).outputs[0];
  }
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
