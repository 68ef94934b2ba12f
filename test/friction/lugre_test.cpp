// LuGre dynamic model: accuracy at 1 ms against an independent fine-step RK4
// reference of the same ODE, forward Euler shown to fail, and the model's limits
// (steady state, pre-sliding spring).
#include "ehctl/friction/lugre.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "ehctl/friction/lugre_steady.hpp"

namespace {

using ehctl::friction::Lugre;
using ehctl::friction::LugreParams;
using ehctl::friction::LugreSteady;

constexpr double kDt = 1e-3;  // sample period [s]

// Velocity trajectory [m/s], held over each 1 ms sample: a sine with reversals, a
// stick phase (v = 0), a slow triangle through zero (pre-sliding), a fast sweep up to
// ±0.2 m/s (b·h up to ~2400 with σ0 = 2e6 N/m) and slow breakaway ramps in both
// directions.
std::vector<double> test_trajectory() {
  std::vector<double> v;
  for (int k = 0; k < 800; ++k) v.push_back(0.05 * std::sin(2.0 * M_PI * k * kDt / 0.4));
  for (int k = 0; k < 150; ++k) v.push_back(0.0);
  for (int k = 0; k < 400; ++k) {  // triangle ±0.01 m/s, period 0.2 s
    const double phase = std::fmod(k * kDt, 0.2) / 0.2;
    v.push_back(0.01 * (phase < 0.5 ? 4.0 * phase - 1.0 : 3.0 - 4.0 * phase));
  }
  for (int k = 0; k < 100; ++k) v.push_back(0.2 * std::sin(2.0 * M_PI * k * kDt / 0.1));
  // Slow breakaway ramps from rest (0.005 m/s²): the force climbs to near F_s.
  for (int k = 0; k < 100; ++k) v.push_back(0.0);
  for (int k = 0; k < 600; ++k) v.push_back(0.005 * k * kDt);
  for (int k = 0; k < 100; ++k) v.push_back(0.0);
  for (int k = 0; k < 1000; ++k) v.push_back(-0.005 * k * kDt);
  for (int k = 0; k < 50; ++k) v.push_back(0.0);
  return v;
}

// Independent reference: the LuGre ODE written out here from paper B eqs. 1–4 and
// integrated with classical RK4 on sub-steps small against the local time constant
// (b·h_sub <= 0.01), velocity held over each sample. Returns F(t_k) for every k.
std::vector<double> reference_forces(const LugreParams<double>& p, const std::vector<double>& v) {
  std::vector<double> forces;
  double z = 0.0;
  bool positive = true;  // branch z was built under; σ0·z is continuous across a switch
  for (double vk : v) {
    const bool now_positive = vk > 0 ? true : (vk < 0 ? false : positive);
    if (now_positive != positive) {
      z *= (positive ? p.positive.sigma0 : p.negative.sigma0) /
           (now_positive ? p.positive.sigma0 : p.negative.sigma0);
      positive = now_positive;
    }
    const auto& b = positive ? p.positive : p.negative;
    const double g = b.f_c + (b.f_s - b.f_c) * std::exp(-(vk / b.v_s) * (vk / b.v_s));
    auto dz = [&](double zz) { return vk - b.sigma0 * std::abs(vk) * zz / g; };
    forces.push_back(b.sigma0 * z + b.sigma1 * dz(z) + b.sigma2 * vk);
    const double rate = b.sigma0 * std::abs(vk) / g;
    const int n = std::max(1, static_cast<int>(std::ceil(rate * kDt / 0.01)));
    const double h = kDt / n;
    for (int i = 0; i < n; ++i) {
      const double k1 = dz(z), k2 = dz(z + 0.5 * h * k1), k3 = dz(z + 0.5 * h * k2),
                   k4 = dz(z + h * k3);
      z += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
  }
  return forces;
}

template <typename Model>
double max_force_error(const Model& model, const std::vector<double>& v,
                       const std::vector<double>& reference) {
  using T = typename Model::Scalar;
  auto state = model.initial_state();
  double worst = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const double f = static_cast<double>(model.force(state, static_cast<T>(v[k])));
    const double err = std::abs(f - reference[k]);
    if (!(err <= worst)) worst = err;  // a NaN makes worst NaN
    model.step(state, static_cast<T>(v[k]), static_cast<T>(kDt));
  }
  return worst;
}

// The forward-Euler bristle update the issue rules out, for comparison.
struct ForwardEulerLugre {
  using Scalar = double;
  using State = Lugre<double>::State;
  Lugre<double> exact{LugreParams<double>{}};
  State initial_state() const { return {}; }
  double force(const State& s, double v) const { return exact.force(s, v); }
  void step(State& s, double v, double dt) const {
    const double rate = exact.bristle_rate(s, v);
    s.z = exact.deflection(s, v) + dt * rate;
    s.positive_branch = Lugre<double>::positive_branch(s, v);
  }
};

template <typename T>
class LugreTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(LugreTest, Scalars);

TYPED_TEST(LugreTest, ExactUpdateMatchesFineRk4WithinPointOnePercentOfFs) {
  const LugreParams<double> p;  // Table 2: σ0 = 2e6 N/m for v > 0
  const auto v = test_trajectory();
  const auto reference = reference_forces(p, v);
  const Lugre<TypeParam> model;
  ASSERT_TRUE(model.status());
  const double tolerance = 1e-3 * std::min(p.positive.f_s, p.negative.f_s);
  const double error = max_force_error(model, v, reference);
  EXPECT_LE(error, tolerance) << "max |F − F_ref| over " << v.size() << " samples";
  // The trajectory must actually exercise the friction: forces near ±F_s and zero.
  const auto [lo, hi] = std::minmax_element(reference.begin(), reference.end());
  EXPECT_GT(*hi, 0.85 * p.positive.f_s);
  EXPECT_LT(*lo, -0.85 * p.negative.f_s);
}

TEST(LugreEulerTest, ForwardEulerAtOneMillisecondFailsTheSameCriterion) {
  const LugreParams<double> p;
  const auto v = test_trajectory();
  const auto reference = reference_forces(p, v);
  const double tolerance = 1e-3 * std::min(p.positive.f_s, p.negative.f_s);
  const double error = max_force_error(ForwardEulerLugre{}, v, reference);
  EXPECT_FALSE(error <= tolerance) << "forward Euler error " << error;  // NaN counts as failing
}

TYPED_TEST(LugreTest, ConstantVelocityConvergesToSteadyStateForce) {
  using T = TypeParam;
  const Lugre<T> dynamic;
  const LugreSteady<T> steady;
  for (double vd : {0.001, 0.005, 0.02, 0.1, -0.003, -0.05}) {
    const T v = T(vd);
    auto state = dynamic.initial_state();
    for (int k = 0; k < 5000; ++k) dynamic.step(state, v, T(1e-3));
    // z → sgn(v)·g(v)/σ0, dz/dt → 0, F → F_ss(v).
    const T expected = steady.force({}, v);
    EXPECT_NEAR(dynamic.force(state, v), expected, std::abs(expected) * T(1e-5)) << "v=" << vd;
  }
}

TYPED_TEST(LugreTest, PresSlidingBehavesAsSpringOfStiffnessSigma0) {
  using T = TypeParam;
  const Lugre<T> model;
  // 1 µm of displacement at 1 mm/s: far below z_ss = g/σ0 ≈ 228 µm, so the bristle
  // deflects almost like the displacement and F ≈ σ0·x (+ σ1, σ2 terms after stop).
  auto state = model.initial_state();
  model.step(state, T(1e-3), T(1e-3));
  const T x = T(1e-6);
  EXPECT_NEAR(state.z, x, x * T(0.01));
  EXPECT_NEAR(model.force(state, T(0)), model.params().positive.sigma0 * state.z, T(1e-3));
  // At rest z is held: stuck, the force does not decay.
  const T z_before = state.z;
  for (int k = 0; k < 100; ++k) model.step(state, T(0), T(1e-3));
  EXPECT_EQ(state.z, z_before);
}

TYPED_TEST(LugreTest, BristleForceIsContinuousThroughAReversal) {
  using T = TypeParam;
  const Lugre<T> model;  // σ0 = 2e6 (v > 0) and 6e5 N/m (v < 0)
  auto state = model.initial_state();
  for (int k = 0; k < 500; ++k) model.step(state, T(-0.01), T(1e-3));  // slide negative
  const T at_rest = model.force(state, T(0));
  // Just after the reversal the force equals the bristle force at rest (plus the
  // σ1·dz/dt + σ2·v terms of 0.1 mm/s, < 0.2 N), not σ0+/σ0− = 3.3 times it.
  const T reversed = model.force(state, T(1e-4));
  EXPECT_NEAR(at_rest, -model.params().negative.g(T(-0.01)), T(0.01));
  EXPECT_NEAR(reversed, at_rest, T(0.2));
  model.step(state, T(1e-4), T(1e-3));
  EXPECT_TRUE(state.positive_branch);
  EXPECT_NEAR(model.params().positive.sigma0 * state.z, at_rest, T(1.0));
}

TYPED_TEST(LugreTest, RejectsNonPhysicalParameters) {
  using T = TypeParam;
  LugreParams<T> p;
  p.positive.sigma0 = T(-1);
  EXPECT_STREQ(p.validate().field(), "positive.sigma0");
  p = {};
  p.negative.f_s = T(100);  // below f_c = 194.73
  EXPECT_EQ(p.validate().code(), ehctl::StatusCode::kOrdering);
  EXPECT_STREQ(p.validate().field(), "negative.f_s");
  p = {};
  p.negative.v_s = T(0);
  EXPECT_STREQ(p.validate().field(), "negative.v_s");
}

// g(v) = f_c + (f_s − f_c)·exp(−(v/v_s)²) tends to f_c at speed: f_c = 0 lets it
// underflow (the force then ran to −1e58 N at 0.1 m/s, then inf and NaN), so f_c must
// be > 0 and at least f_s/1000.
TYPED_TEST(LugreTest, RejectsCoulombLevelThatLetsTheStribeckCurveVanish) {
  using T = TypeParam;
  LugreParams<T> p;
  p.positive.f_c = T(0);
  EXPECT_EQ(p.validate().code(), ehctl::StatusCode::kNotPositive);
  EXPECT_STREQ(p.validate().field(), "positive.f_c");
  p = {};
  p.negative.f_c = T(-1);
  EXPECT_EQ(p.validate().code(), ehctl::StatusCode::kNotPositive);
  EXPECT_STREQ(p.validate().field(), "negative.f_c");
  p = {};
  p.positive.f_c = p.positive.f_s / T(1001);
  EXPECT_EQ(p.validate().code(), ehctl::StatusCode::kOutOfRange);
  EXPECT_STREQ(p.validate().field(), "positive.f_c");
  p.positive.f_c = p.positive.f_s / T(999);
  EXPECT_TRUE(p.validate().is_ok());
}

// At the accepted limit f_c ≈ f_s/1000, a velocity ramp to 3 m/s keeps the force
// finite and within the steady-state envelope: the bristle force σ0·z settles to
// g(v) <= f_s, so |F| <= f_s + σ2·|v| plus the damping term σ1·dz/dt, which on a
// 1 mm/s-per-step ramp is under σ1·1 mm/s·(f_s/f_c) = 1000 N.
TYPED_TEST(LugreTest, ForceStaysBoundedAtTheSmallestAcceptedCoulombLevel) {
  using T = TypeParam;
  LugreParams<T> p;
  p.positive.f_c = p.positive.f_s / T(999);
  ASSERT_TRUE(p.validate().is_ok());
  Lugre<T> model(p);
  auto state = model.initial_state();
  const T bound = p.positive.f_s + p.positive.sigma2 * T(3) + T(1000);
  for (int k = 0; k <= 3000; ++k) {
    const T v = T(k) * T(1e-3);
    const T f = model.force(state, v);
    ASSERT_TRUE(std::isfinite(f)) << "v = " << v;
    ASSERT_LE(std::abs(f), bound) << "v = " << v;
    model.step(state, v, T(1e-3));
  }
}

}  // namespace
