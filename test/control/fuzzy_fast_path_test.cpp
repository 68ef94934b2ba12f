// The engine's fast path (partition fuzzification, grid rule firing, closed-form
// centroid): which term sets and rule bases take it, and that it gives the general
// path's results — the same activations bit for bit, the same centroid to 1e-12 — on
// the PD table and on random irregular partitions (trapezoids, shoulders, gaps,
// shuffled terms, weights), for every AND/implication combination. And PartitionEngine,
// the fast path run from the tables an engine precomputed: the engine's outputs bit for
// bit on the same systems.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "ehctl/control/fuzzy/engine.hpp"
#include "ehctl/control/fuzzy/partition_engine.hpp"
#include "ehctl/control/fuzzy_friction_controller.hpp"

namespace {

using namespace ehctl::control::fuzzy;
using ehctl::control::FuzzyFrictionController;
using ehctl::control::kFuzzyPdRules;

struct Method {
  TNorm conjunction;
  Implication implication;
};
constexpr Method kMethods[] = {{TNorm::kMinimum, Implication::kMinimum},
                               {TNorm::kProduct, Implication::kMinimum},
                               {TNorm::kMinimum, Implication::kProduct},
                               {TNorm::kProduct, Implication::kProduct}};

template <typename T>
typename FuzzyFrictionController<T>::Engine::Params pd_params(Method m, bool fast = true) {
  auto p = FuzzyFrictionController<T>::module_params(kFuzzyPdRules, m.conjunction);
  p.implication = m.implication;
  p.fast_path = fast;
  return p;
}

// Fast and general engines of the same Params agree: activations bit for bit, outputs
// to `tolerance`, fallbacks exactly. Returns the worst output difference.
template <typename E>
double compare_paths(const typename E::Params& params, const std::vector<std::array<double, 2>>& xs,
                     double tolerance) {
  using T = typename E::Scalar;
  auto general_params = params;
  general_params.fast_path = false;
  const E fast(params);
  const E general(general_params);
  EXPECT_TRUE(fast.status());
  EXPECT_FALSE(general.fast_rules());
  EXPECT_FALSE(general.fast_centroid(0));
  double worst = 0;
  for (const auto& x : xs) {
    const typename E::Inputs in{static_cast<T>(x[0]), static_cast<T>(x[1])};
    typename E::Activations af, ag;
    EXPECT_TRUE(fast.activate(in, af));
    EXPECT_TRUE(general.activate(in, ag));
    for (std::size_t j = 0; j < params.output_count; ++j)
      for (std::size_t k = 0; k < params.outputs[j].term_count; ++k)
        EXPECT_EQ(af[j][k], ag[j][k]) << x[0] << ", " << x[1] << " term " << k;
    const auto rf = fast.evaluate(in);
    const auto rg = general.evaluate(in);
    EXPECT_EQ(rf.defaulted, rg.defaulted) << x[0] << ", " << x[1];
    EXPECT_EQ(rf.fault, rg.fault);
    for (std::size_t j = 0; j < params.output_count; ++j) {
      const double d = std::abs(double(rf.outputs[j]) - double(rg.outputs[j]));
      worst = std::max(worst, d);
      EXPECT_LE(d, tolerance) << x[0] << ", " << x[1] << ": " << rf.outputs[j] << " vs "
                              << rg.outputs[j];
    }
  }
  return worst;
}

std::vector<std::array<double, 2>> random_inputs(double lo, double hi, int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  const double margin = 0.1 * (hi - lo);
  std::uniform_real_distribution<double> u(lo - margin, hi + margin);
  std::vector<std::array<double, 2>> xs;
  for (int k = 0; k < n; ++k) xs.push_back({u(rng), u(rng)});
  return xs;
}

using PdEngineD = FuzzyFrictionController<double>::Engine;
using PdEngineF = FuzzyFrictionController<float>::Engine;

TEST(FuzzyFastPath, PdTableTakesTheFastPath) {
  for (const Method m : kMethods) {
    const PdEngineD d(pd_params<double>(m));
    EXPECT_TRUE(d.fast_rules());
    EXPECT_TRUE(d.fast_centroid(0));
    EXPECT_FALSE(d.fast_centroid(1));  // no such output
    const PdEngineF f(pd_params<float>(m));
    EXPECT_TRUE(f.fast_rules());
    // In float the corners c/3 ± 1/3 overlap the next-but-one term by an ulp: the
    // closed form covers that for min implication, product takes the general centroid.
    EXPECT_EQ(f.fast_centroid(0), m.implication == Implication::kMinimum);
    const PdEngineD off(pd_params<double>(m, false));
    EXPECT_FALSE(off.fast_rules());
    EXPECT_FALSE(off.fast_centroid(0));
  }
}

TEST(FuzzyFastPath, PdTableFastEqualsGeneralOnRandomInputs) {
  auto xs = random_inputs(-1, 1, 20000, 11);
  for (int i = -6; i <= 6; ++i)
    for (int j = -6; j <= 6; ++j) xs.push_back({i / 6.0, j / 6.0});  // corners and centres
  for (const Method m : kMethods) {
    const double worst = compare_paths<PdEngineD>(pd_params<double>(m), xs, 1e-12);
    EXPECT_LT(worst, 1e-14);
    compare_paths<PdEngineF>(pd_params<float>(m), xs, 2e-6);
  }
}

// ---- random irregular partitions -----------------------------------------------------

using Irregular = Engine<double, 2, 2, 9, 81>;

// n terms over [lo, hi], shuffled: plateaus of random width (triangles sometimes),
// neighbours overlapping, touching or with a gap between them, shoulders at the ends.
Irregular::VariableType random_partition(std::mt19937_64& rng, double lo, double hi,
                                         std::size_t n) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> z(4 * n);
  for (auto& v : z) v = u(rng);
  std::sort(z.begin(), z.end());
  for (auto& v : z) v = lo + (hi - lo) * v;
  std::vector<Term<double>> terms;
  for (std::size_t k = 0; k < n; ++k) {
    // corners b, c of term k at z[4k+1], z[4k+2] (a triangle one time in three); the
    // pair z[4k+3], z[4k+4] is (a of k+1, d of k) for an overlap, else (d, a).
    double a = k == 0 ? (u(rng) < 0.5 ? lo : z[0]) : 0;
    double b = z[4 * k + 1];
    double c = u(rng) < 0.33 ? b : z[4 * k + 2];
    double d = hi;
    if (k > 0) {
      const double p = z[4 * k - 1], q = z[4 * k];
      const double r = u(rng);
      a = r < 0.6 ? p : (r < 0.8 ? q : p);  // overlap, gap, touching
      const double prev_d = r < 0.6 ? q : (r < 0.8 ? p : p);
      terms.back() = Term<double>::trapezoid(terms.back().a(), terms.back().b(),
                                             terms.back().c(), prev_d);
    }
    if (k == 0 && a == lo && u(rng) < 0.5) b = lo;  // left shoulder
    if (k + 1 == n) {
      d = u(rng) < 0.5 ? hi : z[4 * n - 1];
      if (d == hi && u(rng) < 0.5) c = hi;  // right shoulder
    }
    terms.push_back(Term<double>::trapezoid(a, b, c, d));
  }
  std::shuffle(terms.begin(), terms.end(), rng);
  Irregular::VariableType v{lo, hi};
  for (const auto& t : terms) EXPECT_TRUE(v.add_term(t));
  EXPECT_TRUE(v.validate());
  return v;
}

Irregular::Params random_system(std::mt19937_64& rng, Method m) {
  std::uniform_int_distribution<std::size_t> count(3, 9);
  std::uniform_real_distribution<double> u(0, 1);
  Irregular::Params p;
  p.add_input(random_partition(rng, -2, 3, count(rng)));
  p.add_input(random_partition(rng, 0, 1, count(rng)));
  p.add_output(random_partition(rng, -1, 1, count(rng)));
  p.add_output(random_partition(rng, 10, 20, count(rng)));
  for (std::size_t i = 0; i < p.inputs[0].term_count; ++i)
    for (std::size_t j = 0; j < p.inputs[1].term_count; ++j) {
      if (u(rng) < 0.15) continue;  // an empty cell
      const int k0 = static_cast<int>(u(rng) * double(p.outputs[0].term_count));
      const int k1 = u(rng) < 0.2 ? Irregular::RuleType::kNone
                                  : static_cast<int>(u(rng) * double(p.outputs[1].term_count));
      const double w = u(rng) < 0.5 ? 1.0 : 0.2 + 0.8 * u(rng);
      p.add_rule(Irregular::RuleType::make({int(i), int(j)}, {k0, k1}, w));
    }
  p.conjunction = m.conjunction;
  p.implication = m.implication;
  return p;
}

// Inputs at random, plus every corner of every input term (edges, feet, shoulders).
std::vector<std::array<double, 2>> probing_inputs(const Irregular::Params& p, unsigned seed) {
  auto xs = random_inputs(-2, 3, 600, seed);
  for (auto& x : xs) x[1] = (x[1] + 2) / 5;  // input 1 lives on [0, 1]
  const auto& v0 = p.inputs[0];
  const auto& v1 = p.inputs[1];
  for (std::size_t k = 0; k < v0.term_count; ++k)
    for (std::size_t l = 0; l < v1.term_count; ++l) {
      const auto& s = v0.terms[k];
      const auto& t = v1.terms[l];
      xs.push_back({s.a(), t.d()});
      xs.push_back({s.b(), t.c()});
      xs.push_back({s.c(), t.b()});
      xs.push_back({s.d(), t.a()});
    }
  return xs;
}

TEST(FuzzyFastPath, IrregularPartitionsFastEqualsGeneral) {
  std::mt19937_64 rng(20241213);
  int systems = 0;
  for (int trial = 0; trial < 40; ++trial)
    for (const Method m : kMethods) {
      const auto p = random_system(rng, m);
      const Irregular e(p);
      ASSERT_TRUE(e.status());
      EXPECT_TRUE(e.fast_rules());
      EXPECT_TRUE(e.fast_centroid(0));
      EXPECT_TRUE(e.fast_centroid(1));
      compare_paths<Irregular>(p, probing_inputs(p, 100 + trial), 1e-12);
      ++systems;
    }
  EXPECT_EQ(systems, 160);
}

// Corners off a partition by 1e-9 (what float rounding does to c/3 ± 1/3): inputs and
// outputs with next-but-one overlaps a nanometre wide, probed inside them.
TEST(FuzzyFastPath, NearPartitionWithNextButOneOverlapsFastEqualsGeneral) {
  for (const Method m : kMethods) {
    auto p = pd_params<double>(m);
    for (auto* v : {&p.inputs[0], &p.inputs[1], &p.outputs[0]})
      for (std::size_t k = 0; k < 7; ++k) {
        const auto& t = v->terms[k];
        const double a = k == 0 ? t.a() : t.a() - 1e-9;
        const double d = k == 6 ? t.d() : t.d() + 1e-9;
        v->terms[k] = Term<double>::triangle(a, t.b(), d);
      }
    const PdEngineD e(p);
    EXPECT_TRUE(e.fast_rules());
    EXPECT_EQ(e.fast_centroid(0), m.implication == Implication::kMinimum);
    auto xs = random_inputs(-1, 1, 3000, 5);
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> u(-1e-9, 1e-9);
    for (int k = -2; k <= 2; ++k)
      for (int r = 0; r < 40; ++r) xs.push_back({k / 3.0 + u(rng), -k / 3.0 + u(rng)});
    compare_paths<PdEngineD>(p, xs, 1e-12);
  }
}

// ---- precondition detection ------------------------------------------------------------

using Small = Engine<double, 2, 1, 5, 25>;

Small::VariableType triangles(double lo, double hi, int n) {  // a uniform partition
  Small::VariableType v{lo, hi};
  const double step = (hi - lo) / (n - 1);
  for (int k = 0; k < n; ++k) {
    const double c = lo + k * step;
    v.add_term(Term<double>::triangle(k == 0 ? lo : c - step, c, k == n - 1 ? hi : c + step));
  }
  return v;
}

Small::Params grid(Small::VariableType in0, Small::VariableType in1, Small::VariableType out) {
  Small::Params p;
  p.add_input(in0);
  p.add_input(in1);
  p.add_output(out);
  for (int i = 0; i < static_cast<int>(in0.term_count); ++i)
    for (int j = 0; j < static_cast<int>(in1.term_count); ++j)
      p.add_rule(Small::RuleType::make({i, j}, {(i + j) % static_cast<int>(out.term_count)}));
  return p;
}

TEST(FuzzyFastPath, RuleBasesOffTheGridTakeTheGeneralRules) {
  const auto base = grid(triangles(-1, 1, 5), triangles(-1, 1, 5), triangles(0, 1, 5));
  EXPECT_TRUE(Small(base).fast_rules());
  using R = Small::RuleType;
  const auto xs = random_inputs(-1, 1, 300, 3);
  {
    auto p = base;  // an OR rule
    p.rules[3].connective = Connective::kOr;
    EXPECT_FALSE(Small(p).fast_rules());
    EXPECT_TRUE(Small(p).fast_centroid(0));
    compare_paths<Small>(p, xs, 1e-12);
  }
  {
    auto p = base;  // NOT
    p.rules[7].negate(1);
    EXPECT_FALSE(Small(p).fast_rules());
    compare_paths<Small>(p, xs, 1e-12);
  }
  {
    auto p = base;  // don't care
    p.rules[0].antecedent[0] = static_cast<std::int8_t>(R::kAny);
    EXPECT_FALSE(Small(p).fast_rules());
    compare_paths<Small>(p, xs, 1e-12);
  }
  {
    auto p = base;  // two rules in one cell
    p.rule_count = 24;
    p.add_rule(R::make({0, 0}, {4}));
    EXPECT_FALSE(Small(p).fast_rules());
    compare_paths<Small>(p, xs, 1e-12);
  }
  {
    Small::Params p;  // one input
    p.add_input(triangles(-1, 1, 5));
    p.add_output(triangles(0, 1, 5));
    for (int i = 0; i < 5; ++i) p.add_rule(R::make({i}, {4 - i}));
    const Small e(p);
    EXPECT_FALSE(e.fast_rules());
    EXPECT_TRUE(e.fast_centroid(0));
  }
  {
    auto p = base;  // a partial table is still a grid; empty cells fire nothing
    p.rule_count = 10;
    EXPECT_TRUE(Small(p).fast_rules());
    compare_paths<Small>(p, xs, 1e-12);
  }
}

TEST(FuzzyFastPath, InputTermSetsThatAreNoPartitionTakeTheGeneralRules) {
  const auto out = triangles(0, 1, 5);
  {  // each term reaches over three neighbours: four non-zero at once
    Small::VariableType v{-1, 1};
    for (int k = 0; k < 5; ++k) v.add_term(Term<double>::triangle(-1 + 0.2 * k, -0.6 + 0.2 * k, -0.2 + 0.3 * k));
    const auto p = grid(v, triangles(-1, 1, 5), out);
    EXPECT_FALSE(Small(p).fast_rules());
    compare_paths<Small>(p, random_inputs(-1, 1, 300, 4), 1e-12);
  }
  {  // three at once: the window of 3
    Small::VariableType v{-1, 1};
    for (int k = 0; k < 5; ++k)
      v.add_term(Term<double>::triangle(-1 + 0.4 * k - 0.5, -1 + 0.4 * k, -1 + 0.4 * k + 0.5));
    const auto p = grid(v, triangles(-1, 1, 5), out);
    EXPECT_TRUE(Small(p).fast_rules());
    compare_paths<Small>(p, random_inputs(-1, 1, 2000, 5), 1e-12);
  }
  {  // a vertical falling edge exactly at the next-but-one's foot is non-zero there
    auto v = triangles(-1, 1, 5);
    v.terms[1] = Term<double>::trapezoid(-1, -0.5, 0, 0);  // μ(0) = 1, and term 3 starts at 0
    const auto p = grid(v, triangles(-1, 1, 5), out);
    const Small e(p);
    compare_paths<Small>(p, {{0.0, 0.1}, {0.0, -0.3}, {-1e-17, 0.2}, {0.2, 0.2}}, 1e-12);
  }
  {  // shuffled terms are sorted at setup
    auto v = triangles(-1, 1, 5);
    std::swap(v.terms[0], v.terms[3]);
    std::swap(v.terms[1], v.terms[4]);
    const auto p = grid(v, triangles(-1, 1, 5), out);
    EXPECT_TRUE(Small(p).fast_rules());
    compare_paths<Small>(p, random_inputs(-1, 1, 1000, 6), 1e-12);
  }
}

TEST(FuzzyFastPath, OutputTermSetsOutsideThePreconditionsTakeTheGeneralCentroid) {
  const auto in = triangles(-1, 1, 5);
  const auto xs = random_inputs(-1, 1, 1000, 8);
  auto check = [&](const char* what, const Small::VariableType& out, bool fast_min,
                   bool fast_product) {
    SCOPED_TRACE(what);
    for (const Method m : kMethods) {
      auto p = grid(in, in, out);
      p.conjunction = m.conjunction;
      p.implication = m.implication;
      const Small e(p);
      ASSERT_TRUE(e.status());
      EXPECT_EQ(e.fast_centroid(0),
                m.implication == Implication::kMinimum ? fast_min : fast_product);
      compare_paths<Small>(p, xs, 1e-12);
    }
  };
  check("uniform", triangles(0, 1, 5), true, true);
  {  // a term reaching past the universe (MATLAB cuts it off)
    auto out = triangles(0, 1, 5);
    out.terms[4] = Term<double>::triangle(0.75, 1, 1.25);
    check("past the universe", out, false, false);
  }
  {  // a vertical edge inside an overlap
    auto out = triangles(0, 1, 5);
    out.terms[1] = Term<double>::trapezoid(0, 0.25, 0.4, 0.4);
    check("vertical edge", out, false, false);
  }
  {  // overlap reaching into both plateaus: still a tent, for both implications
    Small::VariableType out{0, 6};
    out.add_term(Term<double>::trapezoid(0, 1, 2, 4));
    out.add_term(Term<double>::trapezoid(1.5, 3, 5, 6));
    check("into plateaus", out, true, true);  // product: clipped at min(α_l, α_r)
  }
  {  // overlap over the left term's rise: still a tent for min implication
    Small::VariableType out{0, 6};
    out.add_term(Term<double>::triangle(0, 1, 4));
    out.add_term(Term<double>::triangle(0.5, 3.5, 4.5));
    check("over the rise", out, true, false);
  }
  {  // the tent's apex above 1: min(μ, μ) runs along a plateau, no tent
    Small::VariableType out{0, 4};
    out.add_term(Term<double>::trapezoid(0, 0.5, 1, 2));
    out.add_term(Term<double>::trapezoid(0.2, 0.3, 3, 4));
    check("apex above 1", out, false, false);
  }
  {  // four terms non-zero at once
    Small::VariableType out{0, 1};
    for (int k = 0; k < 5; ++k) out.add_term(Term<double>::triangle(0.1 * k, 0.1 * k + 0.3, 0.1 * k + 0.6));
    check("four at once", out, false, false);
  }
  {  // shuffled terms are sorted at setup
    auto out = triangles(0, 1, 5);
    std::swap(out.terms[0], out.terms[2]);
    std::swap(out.terms[3], out.terms[4]);
    check("shuffled", out, true, true);
  }
}

TEST(FuzzyFastPath, PartitionCentroidAgainstExactCentroidDirectly) {
  // The closed form alone, with levels set by hand (including 0 and 1 and equal
  // neighbours), against exact_centroid over the same implied terms.
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u(0, 1);
  for (const Implication imp : {Implication::kMinimum, Implication::kProduct}) {
    const auto v = triangles(-1, 1, 5);
    PartitionCentroid<double, 5> pc;
    ASSERT_TRUE(pc.build(v.terms.data(), v.term_count, v.minimum, v.maximum, imp));
    for (int trial = 0; trial < 2000; ++trial) {
      std::array<double, 5> alpha{};
      for (auto& a : alpha) {
        const double r = u(rng);
        a = r < 0.3 ? 0.0 : (r < 0.4 ? 1.0 : (r < 0.5 ? 0.5 : u(rng)));
      }
      std::array<ImpliedTerm<double>, 5> shapes;
      std::size_t n = 0;
      for (std::size_t k = 0; k < 5; ++k)
        if (alpha[k] > 0) shapes[n++] = ImpliedTerm<double>::make(v.terms[k], alpha[k], imp);
      const auto want = exact_centroid<double, 5>(shapes.data(), n, v.minimum, v.maximum);
      const auto got = pc.evaluate(alpha.data());
      if (n == 0) {
        EXPECT_EQ(got.area, 0.0);
        EXPECT_TRUE(std::isnan(got.value));
        continue;
      }
      EXPECT_NEAR(got.area, want.area, 1e-14);
      EXPECT_NEAR(got.value, want.value, 1e-12);
    }
  }
}

// ---- PartitionEngine: the fast path from its precomputed tables ----------------------

template <typename T>
bool same_bits(T a, T b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// The module from `engine`'s tables gives engine.evaluate() bit for bit: outputs,
// fault and fallback flag, on `xs` and on non-finite inputs.
template <typename E>
void expect_tables_give_the_engine(const E& engine, std::vector<std::array<double, 2>> xs) {
  using T = typename E::Scalar;
  using Module = PartitionEngine<T, E::kMaxTerms>;
  typename Module::Tables tables;
  ASSERT_TRUE(Module::tables_of(engine, tables));
  const Module module(tables);
  ASSERT_TRUE(module.status()) << module.status().field();
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const double bad : {nan, inf, -inf}) {
    xs.push_back({bad, 0.0});
    xs.push_back({0.0, bad});
  }
  int fired = 0;
  for (const auto& x : xs) {
    const typename E::Inputs in{static_cast<T>(x[0]), static_cast<T>(x[1])};
    const auto want = engine.evaluate(in);
    const auto got = module.evaluate({in[0], in[1]});
    ASSERT_TRUE(same_bits(want.outputs[0], got.outputs[0]))
        << x[0] << ", " << x[1] << ": " << want.outputs[0] << " vs " << got.outputs[0];
    ASSERT_EQ(want.fault, got.fault) << x[0] << ", " << x[1];
    ASSERT_EQ(want.defaulted, got.defaulted) << x[0] << ", " << x[1];
    fired += want.ok();
  }
  EXPECT_GT(fired, 0);
}

TEST(FuzzyPartitionEngine, FrictionControllerModulesFromTablesBitForBit) {
  auto xs = random_inputs(-1, 1, 5000, 21);  // 10 % past the universe on each side
  for (int i = -12; i <= 12; ++i)
    for (int j = -12; j <= 12; ++j) xs.push_back({i / 12.0, j / 12.0});  // feet and centres
  using F = FuzzyFrictionController<float>;
  using D = FuzzyFrictionController<double>;
  for (const TNorm and_ : {TNorm::kMinimum, TNorm::kProduct})
    for (const auto& table : {&kFuzzyPdRules, &ehctl::control::kFuzzyFrictionRules}) {
      // The uniform output terms and the EHS chain's gentler inner ones.
      expect_tables_give_the_engine(F::Engine(F::module_params(*table, and_)), xs);
      expect_tables_give_the_engine(F::Engine(F::module_params(*table, and_, 0.05f, 0.12f)), xs);
      expect_tables_give_the_engine(D::Engine(D::module_params(*table, and_)), xs);
      expect_tables_give_the_engine(D::Engine(D::module_params(*table, and_, 0.05, 0.12)), xs);
    }
}

using IrregularOne = Engine<double, 2, 1, 9, 81>;

TEST(FuzzyPartitionEngine, IrregularPartitionsFromTablesBitForBit) {
  std::mt19937_64 rng(20261217);
  int systems = 0;
  for (int trial = 0; trial < 20; ++trial)
    for (const Method m : kMethods) {
      const auto two = random_system(rng, m);  // keep its first output
      IrregularOne::Params p;
      p.add_input(two.inputs[0]);
      p.add_input(two.inputs[1]);
      p.add_output(two.outputs[0]);
      for (std::size_t r = 0; r < two.rule_count; ++r)
        p.add_rule(IrregularOne::RuleType::make({two.rules[r].antecedent[0], two.rules[r].antecedent[1]},
                                                {two.rules[r].consequent[0]}, two.rules[r].weight));
      p.conjunction = m.conjunction;
      p.implication = m.implication;
      const IrregularOne e(p);
      ASSERT_TRUE(e.status());
      ASSERT_TRUE(e.fast_rules() && e.fast_centroid(0));
      expect_tables_give_the_engine(e, probing_inputs(two, 300 + trial));
      ++systems;
    }
  EXPECT_EQ(systems, 80);
}

TEST(FuzzyPartitionEngine, NoFiredRuleGivesTheFallbackAsTheEngine) {
  // Rules only in the first row: inputs elsewhere fire nothing.
  auto p = grid(triangles(-1, 1, 5), triangles(-1, 1, 5), triangles(0, 1, 5));
  p.rule_count = 5;
  p.outputs[0].default_value = 0.25;
  const Small e(p);
  ASSERT_TRUE(e.fast_rules() && e.fast_centroid(0));
  expect_tables_give_the_engine(e, {{0.5, 0.5}, {-1.0, 0.3}, {1.0, 1.0}, {-0.9, -0.2}});
  using Module = PartitionEngine<double, 5>;
  Module::Tables t;
  ASSERT_TRUE(Module::tables_of(e, t));
  const auto r = Module(t).evaluate({0.5, 0.5});
  EXPECT_EQ(r.outputs[0], 0.25);
  EXPECT_EQ(r.defaulted, 1u);
  EXPECT_FALSE(r.ok());
}

TEST(FuzzyPartitionEngine, EnginesOffTheFastPathHaveNoTables) {
  using Module = PartitionEngine<double, 5>;
  Module::Tables t;
  t.fallback = 42;
  auto p = grid(triangles(-1, 1, 5), triangles(-1, 1, 5), triangles(0, 1, 5));
  p.fast_path = false;
  EXPECT_FALSE(Module::tables_of(Small(p), t));
  p.fast_path = true;
  p.outputs[0].terms[1] = Term<double>::trapezoid(0, 0.25, 0.4, 0.4);  // general centroid
  EXPECT_FALSE(Module::tables_of(Small(p), t));
  p = grid(triangles(-1, 1, 5), triangles(-1, 1, 5), triangles(0, 1, 5));
  p.rules[3].connective = Connective::kOr;  // general rules
  EXPECT_FALSE(Module::tables_of(Small(p), t));
  p.rules[3].antecedent[0] = 9;  // invalid engine
  EXPECT_FALSE(Module::tables_of(Small(p), t));
  EXPECT_EQ(t.fallback, 42) << "untouched on failure";
}

TEST(FuzzyPartitionEngine, TablesIndexingPastTheArraysAreRefused) {
  using Module = PartitionEngine<double, 5>;
  Module::Tables good;
  ASSERT_TRUE(Module::tables_of(
      Small(grid(triangles(-1, 1, 5), triangles(-1, 1, 5), triangles(0, 1, 5))), good));
  ASSERT_TRUE(Module(good).status());
  auto refused = [](const Module::Tables& t, const char* field) {
    const Module m(t);
    EXPECT_FALSE(m.status());
    EXPECT_STREQ(m.status().field(), field);
    const auto r = m.evaluate({0.1, 0.2});
    EXPECT_TRUE(std::isnan(r.outputs[0]));
    EXPECT_EQ(r.fault, EvaluationFault::kInvalidEngine);
  };
  auto t = good;
  t.rules.window = 4;
  refused(t, "rules");
  t = good;
  t.rules.inputs[1].last_first = 4;
  refused(t, "rules.last_first");
  t = good;
  t.rules.cells[7].term[0] = 5;
  refused(t, "rules.cells");
  t = good;
  t.centroid.pair[0].right = 5;
  refused(t, "centroid.pair");
  t = good;
  t.centroid.valid = false;
  refused(t, "centroid");
  t = good;
  t.input_maximum[0] = t.input_minimum[0];
  refused(t, "input range");
}

}  // namespace
