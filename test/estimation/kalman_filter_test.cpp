// Kalman filter: a hand-computed first step, the steady-state gain against the
// α–β (Kalata) closed form and the scalar DARE root, time-varying → steady-state
// convergence, noise reduction on a ramp, non-finite inputs, validation, and zero
// allocation over 10,000 steps.
#include "ehctl/estimation/estimation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "malloc_counter.hpp"

namespace {

using ehctl::StatusCode;
using ehctl::estimation::KalmanFilter;
using ehctl::estimation::KalmanFilterParams;
using ehctl::estimation::PedalStrokeFilter;
using ehctl::estimation::PedalStrokeFilterParams;
using ehctl::estimation::steady_state_gain;
using ehctl::estimation::SteadyStateKalmanFilter;
using ehctl::estimation::SteadyStatePedalStrokeFilter;

template <typename T>
class KalmanTypedTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(KalmanTypedTest, Scalars);

// Relative tolerance for results computed in T.
template <typename T>
double tol() {
  return std::is_same<T, float>::value ? 2e-5 : 1e-12;
}

// The worked example below.
template <typename T>
KalmanFilterParams<T, 2, 1, 1> hand_params() {
  KalmanFilterParams<T, 2, 1, 1> p;
  p.F << T(1), T(0.1), T(0), T(1);
  p.B << T(0.005), T(0.1);
  p.H << T(1), T(0);
  p.Q << T(0.01), T(0), T(0), T(0.04);
  p.R << T(0.25);
  p.x0 << T(0), T(1);
  p.P0.setIdentity();
  return p;
}

TYPED_TEST(KalmanTypedTest, FirstPredictAndUpdateMatchHandComputation) {
  using T = TypeParam;
  using KF = KalmanFilter<T, 2, 1, 1>;
  const KF kf(hand_params<T>());
  ASSERT_TRUE(kf.status()) << kf.status().field();
  auto s = kf.initial_state();
  // Predict with u = 2:
  //   x⁻ = F·x0 + B·u = [0 + 0.1·1 + 0.005·2, 1 + 0.1·2] = [0.11, 1.2]
  //   F·P0·Fᵀ = [[1.01, 0.1], [0.1, 1]];  P⁻ = that + Q = [[1.02, 0.1], [0.1, 1.04]]
  EXPECT_TRUE(kf.predict(s, typename KF::InputVector(T(2))));
  EXPECT_NEAR(s.x(0), 0.11, 0.11 * tol<T>());
  EXPECT_NEAR(s.x(1), 1.2, 1.2 * tol<T>());
  EXPECT_NEAR(s.P(0, 0), 1.02, 1.02 * tol<T>());
  EXPECT_NEAR(s.P(0, 1), 0.1, 0.1 * tol<T>());
  EXPECT_NEAR(s.P(1, 0), 0.1, 0.1 * tol<T>());
  EXPECT_NEAR(s.P(1, 1), 1.04, 1.04 * tol<T>());
  // Update with y = 0.5:
  //   S = 1.02 + 0.25 = 1.27;  K = [1.02, 0.1]/1.27 = [0.8031496063, 0.0787401575]
  //   innovation 0.5 − 0.11 = 0.39;  x = [0.11 + 0.3132283465, 1.2 + 0.0307086614]
  //   P = P⁻ − K·S·Kᵀ: P11 = 1.02·0.25/1.27 = 0.2007874016,
  //   P12 = 0.1·0.25/1.27 = 0.0196850394, P22 = 1.04 − 0.01/1.27 = 1.0321259843
  const auto K = kf.gain(s);
  EXPECT_NEAR(K(0), 0.8031496063, 1e-9 + 0.8 * tol<T>());
  EXPECT_NEAR(K(1), 0.0787401575, 1e-9 + 0.08 * tol<T>());
  EXPECT_TRUE(kf.update(s, typename KF::OutputVector(T(0.5))));
  EXPECT_NEAR(s.x(0), 0.4232283465, 1e-9 + 0.5 * tol<T>());
  EXPECT_NEAR(s.x(1), 1.2307086614, 1e-9 + 1.2 * tol<T>());
  EXPECT_NEAR(s.P(0, 0), 0.2007874016, 1e-9 + 0.2 * tol<T>());
  EXPECT_NEAR(s.P(0, 1), 0.0196850394, 1e-9 + 0.02 * tol<T>());
  EXPECT_EQ(s.P(0, 1), s.P(1, 0));  // re-symmetrised exactly
  EXPECT_NEAR(s.P(1, 1), 1.0321259843, 1e-9 + 1.0 * tol<T>());
}

TYPED_TEST(KalmanTypedTest, StepIsPredictThenUpdate) {
  using T = TypeParam;
  using KF = KalmanFilter<T, 2, 1, 1>;
  const KF kf(hand_params<T>());
  auto a = kf.initial_state(), b = kf.initial_state();
  EXPECT_TRUE(kf.step(a, typename KF::InputVector(T(2)), typename KF::OutputVector(T(0.5))));
  kf.predict(b, typename KF::InputVector(T(2)));
  kf.update(b, typename KF::OutputVector(T(0.5)));
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.P, b.P);
}

// α–β tracker closed form for the constant-velocity model with piecewise-constant
// white acceleration (Kalata 1984; Bar-Shalom, Li & Kirubarajan 2001, §6.5.3):
//   λ = σ_a·T²/σ_y,  α = −(λ² + 8λ − (λ + 4)·sqrt(λ² + 8λ))/8,
//   β = (λ² + 4λ − λ·sqrt(λ² + 8λ))/4,  K = [α, β/T],
//   P⁻11 = σ_y²·α/(1 − α),  P⁻12 = σ_y²·β/((1 − α)·T),
//   P⁺22 = σ_y²·β·(α − β/2)/((1 − α)·T²),  P⁻22 = P⁺22 + σ_a²·T².
// Evaluated in long double; no Riccati iteration involved.
struct AlphaBeta {
  long double alpha, beta, k_v, p11, p12, p22;
};
AlphaBeta alpha_beta(long double T, long double sigma_a, long double sigma_y) {
  const long double lam = sigma_a * T * T / sigma_y;
  const long double r = std::sqrt(lam * lam + 8 * lam);
  AlphaBeta ab{};
  ab.alpha = -(lam * lam + 8 * lam - (lam + 4) * r) / 8;
  ab.beta = (lam * lam + 4 * lam - lam * r) / 4;
  ab.k_v = ab.beta / T;
  const long double v = sigma_y * sigma_y;
  ab.p11 = v * ab.alpha / (1 - ab.alpha);
  ab.p12 = v * ab.beta / ((1 - ab.alpha) * T);
  ab.p22 =
      v * ab.beta * (ab.alpha - ab.beta / 2) / ((1 - ab.alpha) * T * T) + sigma_a * sigma_a * T * T;
  // The closed form's own consistency: β²/(1 − α) = λ² (Kalata's defining relation).
  EXPECT_NEAR(double(ab.beta * ab.beta / (1 - ab.alpha) / (lam * lam)), 1.0, 1e-15);
  return ab;
}

void expect_rel(double actual, long double expected, double rel, const char* what) {
  EXPECT_NEAR(actual, double(expected), rel * std::abs(double(expected))) << what;
}

TEST(SteadyStateGainTest, RiccatiMatchesAlphaBetaClosedFormPedalDefaults) {
  const PedalStrokeFilterParams<double> pp;  // Ts 1 ms, σ_a 2 m/s², σ_y 38.1 µm
  const auto sol = steady_state_gain(pp.kalman_params());
  ASSERT_TRUE(sol.status) << sol.status.rule();
  const AlphaBeta ab = alpha_beta(1e-3L, 2.0L, pp.measurement_noise_std);
  expect_rel(sol.K(0), ab.alpha, 1e-9, "alpha");
  expect_rel(sol.K(1), ab.k_v, 1e-9, "beta/T");
  expect_rel(sol.P_prior(0, 0), ab.p11, 1e-9, "P11");
  expect_rel(sol.P_prior(0, 1), ab.p12, 1e-9, "P12");
  expect_rel(sol.P_prior(1, 1), ab.p22, 1e-9, "P22");
  // Independent figures for the report: α = 0.27646, β = 0.044632.
  EXPECT_NEAR(sol.K(0), 0.27646, 1e-5);
  EXPECT_NEAR(sol.K(1) * 1e-3, 0.044632, 1e-6);
  EXPECT_LT(sol.iterations, 1000);
}

TEST(SteadyStateGainTest, RiccatiMatchesAlphaBetaClosedFormLargeTrackingIndex) {
  // λ = 3·0.01/0.02 = 1.5: a fast, lightly smoothed tracker — a different regime.
  PedalStrokeFilterParams<double> pp;
  pp.sample_time = 0.1;
  pp.acceleration_noise_std = 3.0;
  pp.measurement_noise_std = 0.02;
  const auto sol = steady_state_gain(pp.kalman_params());
  ASSERT_TRUE(sol.status);
  const AlphaBeta ab = alpha_beta(0.1L, 3.0L, 0.02L);
  expect_rel(sol.K(0), ab.alpha, 1e-9, "alpha");
  expect_rel(sol.K(1), ab.k_v, 1e-9, "beta/T");
  expect_rel(sol.P_prior(0, 0), ab.p11, 1e-9, "P11");
  expect_rel(sol.P_prior(0, 1), ab.p12, 1e-9, "P12");
  expect_rel(sol.P_prior(1, 1), ab.p22, 1e-9, "P22");
  // Posterior covariance is (I − K·H)·P⁻: P⁺11 = σ_y²·α.
  expect_rel(sol.P_posterior(0, 0), 0.02L * 0.02L * ab.alpha, 1e-9, "P+11");
}

TEST(SteadyStateGainTest, ScalarRandomWalkMatchesQuadraticRoot) {
  // x_{k+1} = x_k + w, y = x + v: P⁻ = P⁺ + q, P⁺ = P⁻·r/(P⁻ + r)
  // ⇒ P⁻² − q·P⁻ − q·r = 0 ⇒ P⁻ = (q + sqrt(q² + 4·q·r))/2, K = P⁻/(P⁻ + r).
  KalmanFilterParams<double, 1, 1, 1> p;
  const double q = 0.3, r = 2.0;
  p.Q << q;
  p.R << r;
  const auto sol = steady_state_gain(p);
  ASSERT_TRUE(sol.status);
  const double P = (q + std::sqrt(q * q + 4 * q * r)) / 2;
  EXPECT_NEAR(sol.P_prior(0, 0), P, 1e-12 * P);
  EXPECT_NEAR(sol.K(0, 0), P / (P + r), 1e-12);
}

TEST(SteadyStateGainTest, FloatRiccatiConvergesNearTheClosedForm) {
  const PedalStrokeFilterParams<float> pp;
  const auto sol = steady_state_gain(pp.kalman_params());
  ASSERT_TRUE(sol.status) << sol.status.rule();
  const AlphaBeta ab = alpha_beta(1e-3L, 2.0L, pp.measurement_noise_std);
  expect_rel(double(sol.K(0)), ab.alpha, 1e-4, "alpha");
  expect_rel(double(sol.K(1)), ab.k_v, 1e-4, "beta/T");
}

TEST(SteadyStateGainTest, ReportsNotConverged) {
  const PedalStrokeFilterParams<double> pp;
  const auto few = steady_state_gain(pp.kalman_params(), 3);
  EXPECT_EQ(few.status.code(), StatusCode::kNotConverged);
  EXPECT_EQ(few.iterations, 3);
  // An unstable, unobserved state driven by noise: P grows without bound.
  KalmanFilterParams<double, 2, 1, 1> p;
  p.F << 1, 0, 0, 1.5;
  p.H << 1, 0;
  const auto diverging = steady_state_gain(p);
  EXPECT_EQ(diverging.status.code(), StatusCode::kNotConverged);
  EXPECT_EQ(steady_state_gain(pp.kalman_params(), 0).status.field(), std::string("max_iterations"));
  EXPECT_EQ(steady_state_gain(pp.kalman_params(), 10, -1.0).status.field(),
            std::string("tolerance"));
}

TYPED_TEST(KalmanTypedTest, TimeVaryingGainConvergesToSteadyStateGain) {
  using T = TypeParam;
  const PedalStrokeFilterParams<T> pp;
  const KalmanFilter<T, 2, 1, 1> kf(pp.kalman_params());
  const auto sol = steady_state_gain(pp.kalman_params().template cast<double>());
  ASSERT_TRUE(sol.status);
  auto s = kf.initial_state();
  using In = typename KalmanFilter<T, 2, 1, 1>::InputVector;
  using Out = typename KalmanFilter<T, 2, 1, 1>::OutputVector;
  const auto first = [&] {
    auto s1 = s;
    kf.predict(s1, In(T(0)));
    return kf.gain(s1);
  }();
  // The initial gain is far from steady (P0 = diag(1 mm², (0.1 m/s)²) ≫ P⁻∞).
  EXPECT_GT(std::abs(double(first(0)) - sol.K(0)), 0.5);
  for (int k = 0; k < 3000; ++k) kf.step(s, In(T(0)), Out(T(0.01) * T(k) * T(1e-3)));
  kf.predict(s, In(T(0)));
  const auto K = kf.gain(s);
  const double rel = std::is_same<T, float>::value ? 2e-3 : 1e-9;
  EXPECT_NEAR(double(K(0)), sol.K(0), rel * sol.K(0));
  EXPECT_NEAR(double(K(1)), sol.K(1), rel * sol.K(1));
}

TYPED_TEST(KalmanTypedTest, FilteringANoisyRampReducesRmsError) {
  using T = TypeParam;
  const PedalStrokeFilter<T> tv;
  const SteadyStatePedalStrokeFilter<T> ss;
  ASSERT_TRUE(tv.status());
  ASSERT_TRUE(ss.status()) << ss.status().rule();
  auto s_tv = tv.initial_state();
  auto s_ss = ss.initial_state();
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, double(tv.params().measurement_noise_std));
  double se_raw = 0, se_tv = 0, se_ss = 0, se_v = 0;
  int n = 0;
  for (int k = 0; k < 2000; ++k) {  // 2 s, pedal pressed at 0.05 m/s
    const double t = k * 1e-3, truth = 0.05 * t;
    const double y = truth + noise(rng);
    tv.step(s_tv, T(y));
    ss.step(s_ss, T(y));
    if (k < 200) continue;  // past the initial transient
    se_raw += (y - truth) * (y - truth);
    se_tv += (double(tv.stroke(s_tv)) - truth) * (double(tv.stroke(s_tv)) - truth);
    se_ss += (double(ss.stroke(s_ss)) - truth) * (double(ss.stroke(s_ss)) - truth);
    se_v += (double(ss.velocity(s_ss)) - 0.05) * (double(ss.velocity(s_ss)) - 0.05);
    ++n;
  }
  const double raw = std::sqrt(se_raw / n), f_tv = std::sqrt(se_tv / n),
               f_ss = std::sqrt(se_ss / n);
  // α–β theory for α = 0.276, β = 0.0446: σ_filtered/σ_y = 0.467.
  EXPECT_LT(f_tv, 0.6 * raw);
  EXPECT_GT(f_tv, 0.35 * raw);  // not "too good": the model must not be cheating
  EXPECT_LT(f_ss, 0.6 * raw);
  // Velocity: α–β theory gives ~2.5 mm/s rms here; raw differencing would give ~54 mm/s.
  EXPECT_LT(std::sqrt(se_v / n), 0.01);
}

TYPED_TEST(KalmanTypedTest, NonFiniteMeasurementSkipsTheUpdate) {
  using T = TypeParam;
  using KF = KalmanFilter<T, 2, 1, 1>;
  const KF kf(hand_params<T>());
  for (T bad : {std::numeric_limits<T>::quiet_NaN(), std::numeric_limits<T>::infinity()}) {
    auto s = kf.initial_state();
    auto predicted = s;
    kf.predict(predicted, typename KF::InputVector(T(2)));
    EXPECT_FALSE(kf.step(s, typename KF::InputVector(T(2)), typename KF::OutputVector(bad)));
    EXPECT_TRUE(s.x.allFinite());
    EXPECT_TRUE(s.P.allFinite());
    EXPECT_EQ(s.x, predicted.x);  // the prediction stands
    EXPECT_EQ(s.P, predicted.P);
    // And the filter goes on normally afterwards.
    EXPECT_TRUE(kf.step(s, typename KF::InputVector(T(0)), typename KF::OutputVector(T(0.3))));
    EXPECT_TRUE(s.x.allFinite());
  }
  // A non-finite input: treated as 0 (acceleration becomes process noise), reported.
  auto s = kf.initial_state();
  EXPECT_FALSE(kf.predict(s, typename KF::InputVector(std::numeric_limits<T>::quiet_NaN())));
  EXPECT_NEAR(s.x(0), 0.1, 1e-6);  // F·x0 only
  EXPECT_TRUE(s.x.allFinite());

  const SteadyStatePedalStrokeFilter<T> ss;
  auto x = ss.initial_state();
  ss.step(x, T(0.01));
  const auto before = x;
  EXPECT_FALSE(ss.step(x, std::numeric_limits<T>::quiet_NaN()));
  EXPECT_TRUE(x.x.allFinite());
  EXPECT_NEAR(double(x.x(0)), double(before.x(0) + T(1e-3) * before.x(1)), 1e-9);
  const PedalStrokeFilter<T> tv;
  auto y = tv.initial_state();
  EXPECT_FALSE(tv.step(y, std::numeric_limits<T>::quiet_NaN()));
  EXPECT_TRUE(y.x.allFinite() && y.P.allFinite());
}

TYPED_TEST(KalmanTypedTest, ValidationNamesTheField) {
  using T = TypeParam;
  using P = KalmanFilterParams<T, 2, 1, 1>;
  EXPECT_TRUE(P{}.validate());
  auto field = [](const P& p) { return std::string(p.validate().field()); };
  P p = hand_params<T>();
  EXPECT_TRUE(p.validate());
  p.F(0, 1) = std::numeric_limits<T>::quiet_NaN();
  EXPECT_EQ(field(p), "F");
  p = hand_params<T>();
  p.B(1) = std::numeric_limits<T>::infinity();
  EXPECT_EQ(field(p), "B");
  p = hand_params<T>();
  p.Q(0, 1) = T(0.001);  // asymmetric
  EXPECT_EQ(field(p), "Q");
  EXPECT_EQ(p.validate().rule(), std::string("must be symmetric"));
  p = hand_params<T>();
  p.Q << T(0.01), T(0.05), T(0.05), T(0.04);  // symmetric, eigenvalue < 0
  EXPECT_EQ(field(p), "Q");
  EXPECT_EQ(p.validate().code(), StatusCode::kOutOfRange);
  p = hand_params<T>();
  p.Q.setZero();  // PSD is enough for Q
  EXPECT_TRUE(p.validate());
  p.R << T(0);  // R must be positive definite
  EXPECT_EQ(field(p), "R");
  EXPECT_EQ(p.validate().code(), StatusCode::kNotPositive);
  p = hand_params<T>();
  p.P0(1, 1) = T(-1);
  EXPECT_EQ(field(p), "P0");
  p = hand_params<T>();
  p.x0(0) = std::numeric_limits<T>::quiet_NaN();
  EXPECT_EQ(field(p), "x0");
  EXPECT_FALSE((KalmanFilter<T, 2, 1, 1>(p).status()));

  PedalStrokeFilterParams<T> pp;
  pp.sample_time = T(0);
  EXPECT_EQ(std::string(PedalStrokeFilter<T>(pp).status().field()), "sample_time");
  pp = {};
  pp.measurement_noise_std = T(-1);
  EXPECT_EQ(std::string(SteadyStatePedalStrokeFilter<T>(pp).status().field()),
            "measurement_noise_std");
}

TEST(PedalStrokeFilterTest, DefaultNoiseFollowsTheSensorDerivation) {
  // 12 bit over 0.6 rad on a 0.25 m arm: q = 36.62 µm; sqrt(1/12 + 1)·q = 38.116 µm.
  EXPECT_NEAR(PedalStrokeFilterParams<double>{}.measurement_noise_std, 3.8116443e-5, 1e-11);
  EXPECT_NEAR(ehctl::estimation::pedal_sensor_noise_std(1.0, 0, 0.0, 1.0), std::sqrt(1.0 / 12),
              1e-15);
  // The stroke LSB is the angle LSB times the arm: 0.5 rad / 2 · 0.2 m = 0.05 m.
  EXPECT_NEAR(ehctl::estimation::pedal_sensor_noise_std(0.5, 1, 1.0, 0.2),
              0.05 * std::sqrt(1.0 / 12 + 1.0), 1e-15);
  const auto kp = PedalStrokeFilterParams<double>{}.kalman_params();
  EXPECT_DOUBLE_EQ(kp.F(0, 1), 1e-3);
  EXPECT_DOUBLE_EQ(kp.B(0), 0.5e-6);
  EXPECT_DOUBLE_EQ(kp.Q(1, 1), 4.0 * 1e-6);  // σ_a²·Ts²
  EXPECT_DOUBLE_EQ(kp.H(0, 1), 0.0);
}

TEST(PedalStrokeFilterTest, FloatSteadyFilterUsesTheDoubleGain) {
  const SteadyStatePedalStrokeFilter<float> f;
  const SteadyStatePedalStrokeFilter<double> d;
  // The float filter's parameters are rounded to float, then the Riccati runs in
  // double: its gain differs from the double filter's only by that rounding (~1e-7),
  // far less than a Riccati iterated in float would (FloatRiccati… allows 1e-4).
  EXPECT_NEAR(double(f.gain()(0)), d.gain()(0), 1e-6 * d.gain()(0));
  EXPECT_NEAR(double(f.gain()(1)), d.gain()(1), 1e-6 * d.gain()(1));
}

TEST(SteadyStateKalmanFilterTest, ExplicitGainIsUsedAsGiven) {
  using KF = SteadyStateKalmanFilter<double, 2, 1, 1>;
  KF::GainMatrix K;
  K << 0.5, 10.0;
  const KF kf(hand_params<double>(), K);
  ASSERT_TRUE(kf.status());
  auto s = kf.initial_state();
  // x⁻ = [0.11, 1.2] (as above), innovation 0.39: x = [0.11 + 0.195, 1.2 + 3.9].
  kf.step(s, KF::InputVector(2.0), KF::OutputVector(0.5));
  EXPECT_NEAR(s.x(0), 0.305, 1e-12);
  EXPECT_NEAR(s.x(1), 5.1, 1e-12);
  K(0) = std::nan("");
  EXPECT_EQ(std::string(KF(hand_params<double>(), K).status().field()), "K");
}

TYPED_TEST(KalmanTypedTest, TenThousandStepsAllocateNothing) {
  using T = TypeParam;
  const PedalStrokeFilter<T> tv;
  const SteadyStatePedalStrokeFilter<T> ss;
  const KalmanFilter<T, 2, 1, 1> kf(hand_params<T>());
  const SteadyStateKalmanFilter<T, 2, 1, 1> skf(hand_params<T>());
  auto a = tv.initial_state();
  auto b = ss.initial_state();
  auto c = kf.initial_state();
  auto d = skf.initial_state();
  using In = typename KalmanFilter<T, 2, 1, 1>::InputVector;
  using Out = typename KalmanFilter<T, 2, 1, 1>::OutputVector;
  ehctl::test::AllocationCounter counter;
  for (int k = 0; k < 10000; ++k) {
    const T y = T(0.05) * std::sin(T(k) * T(1e-3));
    tv.step(a, y);
    ss.step(b, y);
    kf.step(c, In(T(0)), Out(y));
    skf.step(d, In(T(0)), Out(y));
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(a.x.allFinite() && b.x.allFinite() && c.x.allFinite() && d.x.allFinite());
}

}  // namespace
