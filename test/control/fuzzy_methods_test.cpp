// Every MATLAB membership function against its documented formula at hand-checked
// points; Sugeno systems against the closed form to 1e-12; curved-output Mamdani
// systems (Gaussian and bell outputs, max / sum / probor aggregation, centroid and
// bisector) against a composite Simpson reference on 2^21 panels, to 1e-9 of the range
// and within the engine's own bound; mom / som / lom by hand; no allocation per
// evaluation for any of them.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "ehctl/control/fuzzy/engine.hpp"
#include "malloc_counter.hpp"

namespace {

using namespace ehctl::control::fuzzy;
using Engine = Engine<double, 2, 1, 8, 16>;

double shape(TermShape s, std::initializer_list<double> p, double x) {
  return Termd::from_parameters(s, std::data(p)).membership(x);
}

TEST(FuzzyTerms, EveryMatlabShapeAtHandCheckedPoints) {
  EXPECT_DOUBLE_EQ(shape(TermShape::kGaussian, {2, 1}, 3), std::exp(-0.5));
  EXPECT_DOUBLE_EQ(shape(TermShape::kGaussian2, {1, 0, 2, 1}, 0.5), 1.0);  // between centres
  EXPECT_DOUBLE_EQ(shape(TermShape::kGaussian2, {1, 0, 2, 1}, -1), std::exp(-0.5));
  EXPECT_DOUBLE_EQ(shape(TermShape::kGaussian2, {1, 0, 2, 1}, 3), std::exp(-0.5));
  EXPECT_DOUBLE_EQ(shape(TermShape::kBell, {2, 4, 6}, 8), 0.5);  // |x − c| = a
  EXPECT_DOUBLE_EQ(shape(TermShape::kBell, {2, 1, 6}, 10), 1.0 / 5);
  EXPECT_DOUBLE_EQ(shape(TermShape::kSigmoid, {2, 4}, 4), 0.5);
  EXPECT_DOUBLE_EQ(shape(TermShape::kSigmoid, {2, 4}, 5), 1 / (1 + std::exp(-2.0)));
  EXPECT_DOUBLE_EQ(shape(TermShape::kSigmoidDifference, {5, 2, 5, 7}, 2),
                   std::fabs(0.5 - 1 / (1 + std::exp(25.0))));
  EXPECT_DOUBLE_EQ(shape(TermShape::kSigmoidProduct, {2, 3, -5, 8}, 3),
                   0.5 / (1 + std::exp(-25.0)));
  // smf [1 8]: 2((x−1)/7)² up to 4.5, 1 − 2((x−8)/7)² after.
  EXPECT_DOUBLE_EQ(shape(TermShape::kS, {1, 8}, 2), 2.0 / 49);
  EXPECT_DOUBLE_EQ(shape(TermShape::kS, {1, 8}, 4.5), 0.5);
  EXPECT_DOUBLE_EQ(shape(TermShape::kS, {1, 8}, 7), 1 - 2.0 / 49);
  EXPECT_DOUBLE_EQ(shape(TermShape::kZ, {1, 8}, 2), 1 - 2.0 / 49);
  EXPECT_DOUBLE_EQ(shape(TermShape::kPi, {1, 4, 5, 10}, 4.5), 1.0);
  EXPECT_DOUBLE_EQ(shape(TermShape::kPi, {1, 4, 5, 10}, 2.5), 0.5);
  EXPECT_DOUBLE_EQ(shape(TermShape::kLinearS, {4, 6}, 5), 0.5);
  EXPECT_DOUBLE_EQ(shape(TermShape::kLinearZ, {4, 6}, 5.5), 0.25);
  EXPECT_DOUBLE_EQ(shape(TermShape::kLinearS, {4, 6}, 9), 1.0);
  EXPECT_FALSE(Termd::gaussian(0, 1).validate());
  EXPECT_FALSE(Termd::bell(1, -1, 0).validate());
  EXPECT_TRUE(Termd::bell(1, 2, 0).validate());
}

Engine::VariableType input_terms() {
  Engine::VariableType v{-1, 1};
  v.add_term(Termd::gaussian(0.4, -1));
  v.add_term(Termd::bell(0.5, 2, 0));
  v.add_term(Termd::sigmoid(6, 0.5));
  return v;
}

// 2 inputs × 3 terms, one rule per pair, consequents (k0 + k1) % n.
Engine::Params base_params(std::size_t output_terms) {
  Engine::Params p;
  p.add_input(input_terms());
  p.add_input(input_terms());
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      p.add_rule(Engine::RuleType::make({a, b}, {static_cast<int>((a + b) % output_terms)},
                                        a == b ? 0.7 : 1.0));
  return p;
}

TEST(FuzzySugeno, LinearAndConstantOutputsMatchTheClosedForm) {
  for (const auto method : {Defuzzification::kWeightedAverage, Defuzzification::kWeightedSum}) {
    Engine::Params p = base_params(3);
    p.type = SystemType::kSugeno;
    p.defuzzification = method;
    p.conjunction = TNorm::kProduct;
    p.add_output(Engine::VariableType{-10, 10});
    ASSERT_TRUE(p.add_sugeno_term(0, Engine::SugenoTermType::constant(2.5)));
    ASSERT_TRUE(p.add_sugeno_term(0, Engine::SugenoTermType::linear_of({1.5, -2.0}, 0.25)));
    ASSERT_TRUE(p.add_sugeno_term(0, Engine::SugenoTermType::linear_of({-0.5, 3.0}, -1.0)));
    const Engine engine(p);
    ASSERT_TRUE(engine.status()) << engine.status().rule();
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int n = 0; n < 200; ++n) {
      const double x0 = u(rng), x1 = u(rng);
      const auto in = input_terms();
      double num = 0, den = 0;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
          const double h =
              (a == b ? 0.7 : 1.0) * in.terms[a].membership(x0) * in.terms[b].membership(x1);
          const int k = (a + b) % 3;
          const double z = k == 0 ? 2.5 : (k == 1 ? 1.5 * x0 - 2 * x1 + 0.25 : -0.5 * x0 + 3 * x1 - 1);
          num += h * z;
          den += h;
        }
      const double want = method == Defuzzification::kWeightedSum ? num : num / den;
      const auto r = engine.evaluate({x0, x1});
      EXPECT_NEAR(r.outputs[0], want, 1e-12 * std::max(20.0, std::fabs(want)));
      EXPECT_EQ(r.error_bound[0], 0.0);
    }
  }
}

// The aggregate by the engine's definition, integrated by composite Simpson on 2^21
// panels (a kink inside a panel costs O(L·w²) ≈ 2e-12 of the range).
double reference(const Engine::Params& p, double x0, double x1, bool bisector) {
  const auto& out = p.outputs[0];
  std::array<double, 16> h{};
  std::array<int, 16> term{};
  int n = 0;
  for (std::size_t r = 0; r < p.rule_count; ++r) {
    const auto& rule = p.rules[r];
    const double m0 = p.inputs[0].terms[rule.antecedent[0]].membership(x0);
    const double m1 = p.inputs[1].terms[rule.antecedent[1]].membership(x1);
    const double s = rule.weight * (p.conjunction == TNorm::kProduct ? m0 * m1 : std::min(m0, m1));
    h[n] = s;
    term[n++] = rule.consequent[0];
  }
  auto mu = [&](double y) {
    double acc = 0;
    for (int i = 0; i < n; ++i) {
      const double m = out.terms[term[i]].membership(y);
      const double z = p.implication == Implication::kProduct ? h[i] * m : std::min(h[i], m);
      acc = p.aggregation == Aggregation::kSum ? acc + z
            : p.aggregation == Aggregation::kProbabilisticSum ? acc + z - acc * z
                                                              : std::max(acc, z);
    }
    return acc;
  };
  const int panels = 1 << 21;
  const double lo = out.minimum, hi = out.maximum, w = (hi - lo) / panels;
  double area = 0, moment = 0;
  std::vector<double> cumulative;
  if (bisector) cumulative.reserve(panels + 1);
  double prev = mu(lo);
  for (int k = 0; k < panels; ++k) {
    const double a = lo + k * w, b = a + w, m = (a + b) / 2;
    const double fm = mu(m), fb = mu(b);
    const double da = w / 6 * (prev + 4 * fm + fb);
    if (bisector) cumulative.push_back(area);
    area += da;
    moment += w / 6 * (a * prev + 4 * m * fm + b * fb);
    prev = fb;
  }
  if (!bisector) return moment / area;
  cumulative.push_back(area);
  const auto it = std::lower_bound(cumulative.begin(), cumulative.end(), area / 2);
  const std::size_t k = static_cast<std::size_t>(it - cumulative.begin()) - 1;
  // Linear in the panel: off by O(w²·μ'/μ), far below 1e-9 of the range.
  return lo + (static_cast<double>(k) + (area / 2 - cumulative[k]) / (cumulative[k + 1] - cumulative[k])) * w;
}

struct CurvedCase {
  Implication implication;
  Aggregation aggregation;
  Defuzzification method;
};

class FuzzyCurvedOutputs : public ::testing::TestWithParam<CurvedCase> {};

TEST_P(FuzzyCurvedOutputs, MeetTheOneInABillionBoundAgainstAFinerReference) {
  const CurvedCase c = GetParam();
  Engine::Params p = base_params(4);
  p.implication = c.implication;
  p.aggregation = c.aggregation;
  p.defuzzification = c.method;
  Engine::VariableType out{0, 10};
  out.add_term(Termd::gaussian(1.2, 1.5));
  out.add_term(Termd::bell(1.5, 2, 4.5));
  const double g2[4] = {0.8, 6, 1.1, 7};
  out.add_term(Termd::from_parameters(TermShape::kGaussian2, g2));
  const double ps[4] = {4, 8, -3, 11};
  out.add_term(Termd::from_parameters(TermShape::kSigmoidProduct, ps));
  p.add_output(out);
  const Engine engine(p);
  ASSERT_TRUE(engine.status()) << engine.status().rule();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const bool bisector = c.method == Defuzzification::kBisector;
  for (int n = 0; n < 2; ++n) {
    const double x0 = u(rng), x1 = u(rng);
    const auto r = engine.evaluate({x0, x1});
    ASSERT_EQ(r.defaulted, 0u);
    EXPECT_EQ(r.uncertified, 0u);
    const double want = reference(p, x0, x1, bisector);
    const double slack = 1e-11;
    EXPECT_LE(r.error_bound[0], 1e-9 * 10);
    EXPECT_NEAR(r.outputs[0], want, std::max(1e-9 * 10, r.error_bound[0]) + slack)
        << "x = " << x0 << ", " << x1;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Methods, FuzzyCurvedOutputs,
    ::testing::Values(
        CurvedCase{Implication::kMinimum, Aggregation::kMaximum, Defuzzification::kCentroid},
        CurvedCase{Implication::kProduct, Aggregation::kMaximum, Defuzzification::kCentroid},
        CurvedCase{Implication::kMinimum, Aggregation::kSum, Defuzzification::kCentroid},
        CurvedCase{Implication::kProduct, Aggregation::kProbabilisticSum, Defuzzification::kCentroid},
        CurvedCase{Implication::kMinimum, Aggregation::kMaximum, Defuzzification::kBisector}));

TEST(FuzzyMaximumMethods, PlateauOfTheHighestClippedTermByHand) {
  // One input term fires at 0.6 (trimf at 0.4), one at 0.4: the first consequent is
  // clipped at 0.6 → plateau [2 + 0.6·2, 6 − 0.6·2] = [3.2, 4.8] of trapmf [2 4 4 6].
  Engine::Params p;
  Engine::VariableType in{0, 1};
  in.add_term(Termd::triangle(-1, 0, 1));
  in.add_term(Termd::triangle(0, 1, 2));
  p.add_input(in);
  Engine::VariableType out{0, 10};
  out.add_term(Termd::triangle(2, 4, 6));
  out.add_term(Termd::gaussian(1, 8));
  p.add_output(out);
  p.add_rule(Engine::RuleType::make({0}, {0}));
  p.add_rule(Engine::RuleType::make({1}, {1}));
  for (const auto& [method, want] : {std::pair{Defuzzification::kSmallestOfMaximum, 3.2},
                                    std::pair{Defuzzification::kLargestOfMaximum, 4.8},
                                    std::pair{Defuzzification::kMeanOfMaximum, 4.0}}) {
    p.defuzzification = method;
    const Engine engine(p);
    const auto r = engine.evaluate({0.4});
    EXPECT_NEAR(r.outputs[0], want, 1e-12);
  }
}

TEST(FuzzyMethods, NoAllocationPerEvaluationForAnyMethod) {
  for (int variant = 0; variant < 7; ++variant) {
    Engine::Params p = base_params(2);
    Engine::VariableType out{0, 10};
    out.add_term(Termd::gaussian(1.2, 3));
    out.add_term(Termd::bell(1.5, 2, 6));
    p.add_output(out);
    p.aggregation = variant == 1 ? Aggregation::kSum
                    : variant == 2 ? Aggregation::kProbabilisticSum
                                   : Aggregation::kMaximum;
    const Defuzzification methods[7] = {
        Defuzzification::kCentroid, Defuzzification::kCentroid, Defuzzification::kCentroid,
        Defuzzification::kBisector, Defuzzification::kMeanOfMaximum,
        Defuzzification::kLargestOfMaximum, Defuzzification::kWeightedAverage};
    p.defuzzification = methods[variant];
    if (variant == 6) {
      p.type = SystemType::kSugeno;
      p.outputs[0].term_count = 0;
      p.add_sugeno_term(0, Engine::SugenoTermType::constant(1));
      p.add_sugeno_term(0, Engine::SugenoTermType::linear_of({1, 2}, 3));
    }
    const Engine engine(p);
    ASSERT_TRUE(engine.status()) << variant << " " << engine.status().rule();
    double sink = 0;
    ehctl::test::AllocationCounter counter;
    for (int n = 0; n < 20; ++n) sink += engine.evaluate({-0.9 + 0.09 * n, 0.3}).outputs[0];
    EXPECT_EQ(counter.count(), 0u) << "variant " << variant;
    EXPECT_TRUE(std::isfinite(sink));
  }
}

}  // namespace
