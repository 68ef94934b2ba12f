// ehctl's fuzzy engine beside fuzzylite 6 in the same run, on the same systems: two
// inputs of three Gaussians each (MATLAB's tipper service input, on both inputs), a
// 3×3 AND rule table, min implication, max aggregation, centroid; the output terms are
//   A: three triangles (ehctl: exact centroid), or
//   B: three Gaussians (ehctl: the certified defuzzifier, bound 1e-9 of the range).
// fuzzylite defuzzifies at its default resolution (100 samples). Reported: ns per
// evaluation (mean over 200 000 random inputs, after a warm-up) and each engine's
// largest error against a fuzzylite Centroid at 2·10⁶ samples. (For A that reference
// itself differs from the exact centroid by ~1.7e-6 of the range, where ehctl agrees
// with an independent numpy integration to 3e-12; likely cause: fuzzylite does not
// fire a rule whose activation is within its 1e-6 comparison tolerance of 0, which
// bench/fuzzylite_fis_compare.py shows on tank.fis: 2e-6 there, 2e-13 at 1e-300.)
// Built and run by bench/build_fuzzylite.sh, which is given a fuzzylite source tree.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "ehctl/control/fuzzy/engine.hpp"
#include "fl/Headers.h"

namespace {

namespace ef = ehctl::control::fuzzy;
using Ours = ef::Engine<double, 2, 1, 3, 9>;

constexpr int kTable[3][3] = {{0, 0, 1}, {0, 1, 2}, {1, 2, 2}};
const char* kIn[3] = {"low", "mid", "high"};
const char* kOut[3] = {"cheap", "average", "generous"};

Ours make_ours(bool gaussian_output) {
  Ours::Params p;
  for (int i = 0; i < 2; ++i) {
    Ours::VariableType v{0, 10};
    for (double c : {0.0, 5.0, 10.0}) v.add_term(ef::Termd::gaussian(1.5, c));
    p.add_input(v);
  }
  Ours::VariableType out{0, 30};
  for (double c : {5.0, 15.0, 25.0})
    out.add_term(gaussian_output ? ef::Termd::gaussian(3.0, c)
                                 : ef::Termd::triangle(c - 5, c, c + 5));
  p.add_output(out);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) p.add_rule(Ours::RuleType::make({a, b}, {kTable[a][b]}));
  return Ours(p);
}

struct Theirs {
  fl::Engine engine;
  fl::InputVariable* x0;
  fl::InputVariable* x1;
  fl::OutputVariable* y;
};

void make_theirs(Theirs& t, bool gaussian_output, int resolution) {
  const char* names[2] = {"service", "food"};
  fl::InputVariable* in[2];
  for (int i = 0; i < 2; ++i) {
    in[i] = new fl::InputVariable(names[i], 0, 10);
    for (int k = 0; k < 3; ++k) in[i]->addTerm(new fl::Gaussian(kIn[k], 5.0 * k, 1.5));
    t.engine.addInputVariable(in[i]);
  }
  t.y = new fl::OutputVariable("tip", 0, 30);
  for (int k = 0; k < 3; ++k) {
    const double c = 5 + 10.0 * k;
    if (gaussian_output)
      t.y->addTerm(new fl::Gaussian(kOut[k], c, 3.0));
    else
      t.y->addTerm(new fl::Triangle(kOut[k], c - 5, c, c + 5));
  }
  t.y->setAggregation(new fl::Maximum);
  t.y->setDefuzzifier(new fl::Centroid(resolution));
  t.y->setDefaultValue(fl::nan);
  t.engine.addOutputVariable(t.y);
  auto* rules = new fl::RuleBlock;
  rules->setConjunction(new fl::Minimum);
  rules->setDisjunction(new fl::Maximum);
  rules->setImplication(new fl::Minimum);
  rules->setActivation(new fl::General);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      rules->addRule(fl::Rule::parse(std::string("if service is ") + kIn[a] + " and food is " +
                                         kIn[b] + " then tip is " + kOut[kTable[a][b]],
                                     &t.engine));
  t.engine.addRuleBlock(rules);
  t.x0 = in[0];
  t.x1 = in[1];
}

double theirs_at(Theirs& t, double a, double b) {
  t.x0->setValue(a);
  t.x1->setValue(b);
  t.engine.process();
  return t.y->getValue();
}

}  // namespace

int main() {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0, 10);
  const int n = 200000;
  std::vector<double> xs(2 * n);
  for (double& x : xs) x = u(rng);
  std::printf("system  engine                      ns/eval   max |error| / range\n");
  for (const bool gaussian_output : {false, true}) {
    const Ours ours = make_ours(gaussian_output);
    Theirs theirs, reference;
    make_theirs(theirs, gaussian_output, 100);
    make_theirs(reference, gaussian_output, 2000000);
    const int timed = gaussian_output ? n / 20 : n;
    double sink = 0;
    for (int k = 0; k < 1000; ++k) sink += ours.evaluate({xs[2 * k], xs[2 * k + 1]}).outputs[0];
    auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < timed; ++k) sink += ours.evaluate({xs[2 * k], xs[2 * k + 1]}).outputs[0];
    auto t1 = std::chrono::steady_clock::now();
    const double ours_ns = std::chrono::duration<double, std::nano>(t1 - t0).count() / timed;
    for (int k = 0; k < 1000; ++k) sink += theirs_at(theirs, xs[2 * k], xs[2 * k + 1]);
    t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < timed; ++k) sink += theirs_at(theirs, xs[2 * k], xs[2 * k + 1]);
    t1 = std::chrono::steady_clock::now();
    const double theirs_ns = std::chrono::duration<double, std::nano>(t1 - t0).count() / timed;
    double ours_err = 0, theirs_err = 0, bound = 0;
    for (int k = 0; k < 200; ++k) {
      const double a = xs[2 * k], b = xs[2 * k + 1];
      const auto r = ours.evaluate({a, b});
      const double ref = theirs_at(reference, a, b);
      ours_err = std::fmax(ours_err, std::fabs(r.outputs[0] - ref) / 30);
      theirs_err = std::fmax(theirs_err, std::fabs(theirs_at(theirs, a, b) - ref) / 30);
      bound = std::fmax(bound, r.error_bound[0] / 30);
    }
    const char* name = gaussian_output ? "B" : "A";
    std::printf("%s       ehctl%-22s %9.0f   %.2e (its bound %.1e)\n", name,
                gaussian_output ? " (certified)" : " (exact)", ours_ns, ours_err, bound);
    std::printf("%s       fuzzylite 6 (resolution 100) %9.0f   %.2e\n", name, theirs_ns, theirs_err);
    if (sink == 0.123) std::printf(" ");
  }
  std::printf("(errors against fuzzylite's Centroid at 2e6 samples)\n");
  return 0;
}
