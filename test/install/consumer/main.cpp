// Outside consumer of an installed ehctl: every friction model for float and double,
// stepped along a short velocity sequence; the forces are checked against the
// equations in the headers' comments, written out again here. Exit 1 on a mismatch.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <ehctl/ehctl.hpp>

namespace {

int g_failures = 0;

template <typename T>
void expect_near(const char* what, T actual, double expected, double rel_tol) {
  const double err = std::abs(static_cast<double>(actual) - expected);
  const bool ok = std::isfinite(static_cast<double>(actual)) &&
                  err <= rel_tol * std::max(1.0, std::abs(expected));
  std::printf("%-4s %-44s got %14.6f want %14.6f\n", ok ? "ok" : "FAIL", what,
              static_cast<double>(actual), expected);
  if (!ok) ++g_failures;
}

// Paper B Table 2, positive and negative branches (the library's defaults).
constexpr double kFcP = 163.152, kFsP = 456.037, kVsP = 0.00756, kS0P = 2e6, kS1P = 1000,
                 kS2P = 175.202;
constexpr double kFcN = 194.730, kFsN = 372.657, kVsN = 0.00966, kS2N = 145.923;

double g_pos(double v) { return kFcP + (kFsP - kFcP) * std::exp(-(v / kVsP) * (v / kVsP)); }
double g_neg(double v) { return kFcN + (kFsN - kFcN) * std::exp(-(v / kVsN) * (v / kVsN)); }

// Run `model` over n steps at velocity v (dt = 1 ms); return the force at the last sample.
template <typename M>
typename M::Scalar run(const M& model, typename M::Scalar v, int n) {
  using T = typename M::Scalar;
  auto state = model.initial_state();
  T force = T(0);
  for (int k = 0; k < n; ++k) {
    force = model.force(state, v);
    model.step(state, v, T(1e-3));
  }
  return force;
}

template <typename T>
void check_models(const char* scalar, double tol) {
  using namespace ehctl::friction;
  char what[96];
  auto label = [&](const char* model, const char* point) {
    std::snprintf(what, sizeof what, "%s<%s> %s", model, scalar, point);
    return what;
  };
  const T v = T(0.1);  // m/s
  const T vn = T(-0.05);

  const CoulombViscous<T> cv;
  if (!cv.status()) ++g_failures;
  expect_near(label("CoulombViscous", "F(0.1)"), run(cv, v, 3), kFcP + kS2P * 0.1, tol);
  expect_near(label("CoulombViscous", "F(-0.05)"), run(cv, vn, 3), -kFcN + kS2N * -0.05, tol);

  const Tustin<T> tustin;  // exponential Stribeck shape by default
  if (!tustin.status()) ++g_failures;
  expect_near(label("Tustin", "F(0.01)"), run(tustin, T(0.01), 3),
              kFcP + (kFsP - kFcP) * std::exp(-0.01 / kVsP) + kS2P * 0.01, tol);
  expect_near(label("Tustin", "F(-0.05)"), run(tustin, vn, 3),
              -(kFcN + (kFsN - kFcN) * std::exp(-0.05 / kVsN)) + kS2N * -0.05, tol);

  const FourLine<T> four_line;  // defaults: points of the Tustin curve above
  if (!four_line.status()) ++g_failures;
  expect_near(label("FourLine", "F(0.1) = f_max"), run(four_line, v, 3), 180.6727, tol);
  expect_near(label("FourLine", "breakaway(+)"), four_line.breakaway_force(T(1)), kFsP, tol);

  const LugreSteady<T> steady;
  if (!steady.status()) ++g_failures;
  expect_near(label("LugreSteady", "F(0.005)"), run(steady, T(0.005), 3),
              g_pos(0.005) + kS2P * 0.005, tol);
  expect_near(label("LugreSteady", "F(-0.005)"), run(steady, T(-0.005), 3),
              -g_neg(-0.005) + kS2N * -0.005, tol);

  const Lugre<T> lugre;
  if (!lugre.status()) ++g_failures;
  // At z = 0 only damping acts: F = (σ1 + σ2)·v.
  expect_near(label("Lugre", "F(0.1) at z=0"), run(lugre, v, 1), (kS1P + kS2P) * 0.1, tol);
  // After one exact step z = z_ss·(1 − e^{−b·h}), b = σ0·|v|/g(v), z_ss = g(v)/σ0.
  {
    auto state = lugre.initial_state();
    lugre.step(state, v, T(1e-3));
    const double b = kS0P * 0.1 / g_pos(0.1);
    const double z1 = g_pos(0.1) / kS0P * (1.0 - std::exp(-b * 1e-3));
    expect_near(label("Lugre", "z after 1 ms [um]"), state.z * T(1e6), z1 * 1e6, tol * 10);
  }
  // Held long enough the force settles to the steady-state curve.
  expect_near(label("Lugre", "F(0.1) settled"), run(lugre, v, 200), g_pos(0.1) + kS2P * 0.1,
              tol * 10);
  expect_near(label("Lugre", "F(-0.05) settled"), run(lugre, vn, 400),
              -g_neg(-0.05) + kS2N * -0.05, tol * 10);
}

}  // namespace

int main() {
  std::printf("ehctl %s\n", EHCTL_VERSION_STRING);
  check_models<double>("double", 1e-6);
  check_models<float>("float", 1e-4);
  if (g_failures != 0) {
    std::printf("%d check(s) failed\n", g_failures);
    return 1;
  }
  std::printf("all checks passed\n");
  return 0;
}
