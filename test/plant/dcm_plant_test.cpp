// DC-motor servo plant against physics that does not come from the plant code: the
// closed-form response of the linear motor (viscous friction only) to a voltage step,
// the stall current and Karnopp sticking below the breakaway torque, the steady speed
// where motor torque equals the Tustin friction (found by bisection here), the
// catalogue consistency of the parameters, the sensors' quanta, the validation
// messages, and zero allocations over 10,000 ticks.
#include "ehctl/plant/dcm_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ehctl/friction/coulomb_viscous.hpp"
#include "ehctl/friction/lugre.hpp"
#include "ehctl/plant/dcm_sensors.hpp"
#include "eigen_heap_guard.hpp"
#include "malloc_counter.hpp"
#include "pure_viscous.hpp"

namespace {

using ehctl::plant::DcmParams;
using ehctl::plant::DcmPlant;
using ehctl::plant::DcmSensorParams;
using ehctl::plant::DcmSensors;
using Viscous = ehctl::friction::CoulombViscous<double>;

TEST(DcmParamsTest, CatalogueFiguresAreConsistent) {
  const DcmParams<double> p;
  ASSERT_TRUE(p.validate());
  EXPECT_NEAR(p.no_load_speed() * 60 / (2 * M_PI), 9753, 1);  // 24 V / 23.5 mV·s/rad
  EXPECT_NEAR(p.stall_torque(), 0.2452, 1e-4);                // k·U/R
  EXPECT_NEAR(p.mechanical_time_constant(), 4.48e-6 * 2.3 / (0.0235 * 0.0235), 1e-12);
  EXPECT_NEAR(p.electrical_time_constant(), 1.04e-4, 1e-6);
  // The aluminium disc Ø40 × 5 mm: m = ρ·π·r²·t, J = m·r²/2.
  const double m = 2700 * M_PI * 0.02 * 0.02 * 0.005;
  EXPECT_NEAR(p.load_inertia, m * 0.02 * 0.02 / 2, 0.01e-6);
}

TEST(DcmParamsTest, ValidationNamesTheField) {
  DcmParams<double> p;
  p.resistance = 0;
  EXPECT_STREQ(p.validate().field(), "resistance");
  p = {};
  p.inductance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_STREQ(p.validate().field(), "inductance");
  EXPECT_EQ(p.validate().code(), ehctl::StatusCode::kNotFinite);
  p = {};
  p.load_inertia = -1e-6;
  EXPECT_STREQ(p.validate().field(), "load_inertia");
  p = {};
  p.substeps = 0;
  EXPECT_STREQ(p.validate().field(), "substeps");
  p.substeps = 100000;  // decides a step's work: bounded above too
  EXPECT_STREQ(p.validate().field(), "substeps");
  DcmSensorParams<double> s;
  s.current_bits = 30;
  EXPECT_STREQ(s.validate().field(), "current_bits");
  s = {};
  s.encoder_counts_per_rev = 0;
  EXPECT_STREQ(s.validate().field(), "encoder_counts_per_rev");
  s = {};
  s.current_range = -1;
  EXPECT_STREQ(s.validate().rule(), "must be > 0");
  // An invalid plant says so through its status.
  DcmParams<double> bad;
  bad.torque_constant = -1;
  EXPECT_FALSE(DcmPlant<double>(bad).status());
}

// With friction b·ω only, the motor is linear: L·J·s² + (R·J + L·b)·s + (R·b + k²) is
// the characteristic polynomial of (ω, i), both poles real. From rest under a step u:
//   ω(t) = ω_ss·[1 + (λ2·e^{λ1 t} − λ1·e^{λ2 t})/(λ1 − λ2)],  ω_ss = k·u/(R·b + k²),
//   i(t) = (J·ω' + b·ω)/k,  θ(t) = ∫ω.
TEST(DcmPlantTest, LinearMotorFollowsTheClosedFormStepResponse) {
  const double b = 2e-5, u = 6.0;
  DcmParams<double> p;
  const double J = p.inertia(), R = p.resistance, L = p.inductance, k = p.torque_constant;
  const double a2 = L * J, a1 = R * J + L * b, a0 = R * b + k * k;
  const double disc = std::sqrt(a1 * a1 - 4 * a2 * a0);
  const double l1 = (-a1 + disc) / (2 * a2), l2 = (-a1 - disc) / (2 * a2);  // slow, fast
  const double w_ss = k * u / a0;
  auto omega = [&](double t) {
    return w_ss * (1 + (l2 * std::exp(l1 * t) - l1 * std::exp(l2 * t)) / (l1 - l2));
  };
  auto omega_dot = [&](double t) {
    return w_ss * l1 * l2 * (std::exp(l1 * t) - std::exp(l2 * t)) / (l1 - l2);
  };
  auto theta = [&](double t) {
    return w_ss * (t + (l2 / l1 * (std::exp(l1 * t) - 1) - l1 / l2 * (std::exp(l2 * t) - 1)) /
                           (l1 - l2));
  };
  struct Worst {
    double w = 0, i = 0, theta = 0, final_w = 0;
  };
  auto run = [&](int substeps) {
    p.substeps = substeps;
    const DcmPlant<double, Viscous> plant(p, ehctl_test::pure_viscous(b));
    auto s = plant.initial_state();
    Worst e;
    for (int n = 1; n <= 200; ++n) {
      plant.step(s, u, 1e-3);
      const double t = n * 1e-3;
      e.w = std::max(e.w, std::abs(s.velocity - omega(t)));
      e.i = std::max(e.i, std::abs(s.current - (J * omega_dot(t) + b * omega(t)) / k));
      e.theta = std::max(e.theta, std::abs(s.position - theta(t)));
    }
    e.final_w = s.velocity;
    return e;
  };
  const Worst coarse = run(10);  // the default: h·|λ_fast| ≈ 0.96
  EXPECT_LT(coarse.w, 1e-6 * w_ss);
  EXPECT_LT(coarse.i, 2e-5 * u / R);  // RK4's error on the armature mode at h·|λ| ≈ 1
  EXPECT_LT(coarse.theta, 1e-7);
  EXPECT_NEAR(coarse.final_w, w_ss, 1e-3 * w_ss);  // 200 ms ≈ 10 τ_m: at steady speed
  const Worst fine = run(40);  // fourth order: a quarter of the step, 1/256 of the error
  EXPECT_LT(fine.i, coarse.i / 100);
}

TEST(DcmPlantTest, BelowTheBreakawayTorqueTheShaftSticksAndTheCurrentIsTheStallCurrent) {
  const DcmPlant<double> plant;  // Tustin, breakaway 6 mN·m
  const double u = 0.5;          // stall torque k·u/R = 5.1 mN·m
  ASSERT_LT(plant.params().torque_constant * u / plant.params().resistance, 6e-3);
  auto s = plant.initial_state(0.25);
  for (int n = 0; n < 100; ++n) plant.step(s, u, 1e-3);
  EXPECT_EQ(s.position, 0.25);
  EXPECT_EQ(s.velocity, 0.0);
  EXPECT_TRUE(s.stuck);
  EXPECT_NEAR(s.current, u / plant.params().resistance, 1e-9);
  EXPECT_NEAR(s.friction_torque, plant.params().torque_constant * s.current, 1e-9);
  for (int n = 0; n < 100; ++n) plant.step(s, -u, 1e-3);  // the other way: stuck too
  EXPECT_EQ(s.position, 0.25);
}

// Steady speed above breakaway: k·(u − k·ω)/R = f_c + (f_s − f_c)·e^{−ω/v_s} + f_v·ω.
TEST(DcmPlantTest, SteadySpeedBalancesMotorTorqueAndTustinFriction) {
  const DcmPlant<double> plant;
  const auto& p = plant.params();
  const auto f = ehctl::plant::default_dcm_friction<double>().positive;
  const double u = 3.0;
  auto excess = [&](double w) {
    return p.torque_constant * (u - p.torque_constant * w) / p.resistance -
           (f.f_c + (f.f_s - f.f_c) * std::exp(-w / f.v_s) + f.f_v * w);
  };
  double lo = 0, hi = u / p.torque_constant;  // excess(lo) > 0 > excess(hi)
  for (int i = 0; i < 200; ++i) (excess((lo + hi) / 2) > 0 ? lo : hi) = (lo + hi) / 2;
  auto s = plant.initial_state();
  for (int n = 0; n < 400; ++n) plant.step(s, u, 1e-3);
  EXPECT_NEAR(s.velocity, lo, 1e-6 * lo);
  for (int n = 0; n < 400; ++n) plant.step(s, -u, 1e-3);  // symmetric friction
  EXPECT_NEAR(s.velocity, -lo, 1e-6 * lo);
}

TEST(DcmPlantTest, CoastingShaftStopsAndStaysStoppedWithoutChattering) {
  const DcmPlant<double> plant;
  auto s = plant.initial_state();
  for (int n = 0; n < 100; ++n) plant.step(s, 12.0, 1e-3);
  ASSERT_GT(s.velocity, 100.0);
  int sign_changes = 0;
  double last = s.velocity;
  for (int n = 0; n < 500; ++n) {
    plant.step(s, 0.0, 1e-3);  // 0 V: back-EMF braking through R, then friction
    if (s.velocity * last < 0) ++sign_changes;
    if (s.velocity != 0) last = s.velocity;
  }
  EXPECT_EQ(sign_changes, 0);
  EXPECT_EQ(s.velocity, 0.0);
  EXPECT_TRUE(s.stuck);
}

TEST(DcmPlantTest, CommandIsSaturatedAndANonFiniteOneGivesZeroVolts) {
  const DcmPlant<double> plant;
  auto s = plant.initial_state();
  plant.step(s, 100.0, 1e-3);
  EXPECT_EQ(s.voltage, 24.0);
  plant.step(s, -100.0, 1e-3);
  EXPECT_EQ(s.voltage, -24.0);
  plant.step(s, std::numeric_limits<double>::quiet_NaN(), 1e-3);
  EXPECT_EQ(s.voltage, 0.0);
  EXPECT_TRUE(std::isfinite(s.current) && std::isfinite(s.velocity));
}

TEST(DcmPlantTest, CarriesAStatefulFrictionModel) {
  // LuGre in shaft units: the plant steps its bristle state, no Karnopp test.
  ehctl::friction::LugreParams<double> lp;
  lp.positive = {4e-3, 6e-3, 2.0, 1.0, 1e-3, 2e-6};
  lp.negative = lp.positive;
  const DcmPlant<double, ehctl::friction::Lugre<double>> plant(DcmParams<double>{},
                                                               ehctl::friction::Lugre<double>(lp));
  ASSERT_TRUE(plant.status());
  auto s = plant.initial_state();
  for (int n = 0; n < 300; ++n) plant.step(s, 3.0, 1e-3);
  EXPECT_GT(s.velocity, 10.0);
  EXPECT_FALSE(s.stuck);
}

TEST(DcmSensorsTest, EncoderCountsAndCurrentQuanta) {
  DcmSensorParams<double> sp;
  sp.current_noise = 0;
  DcmSensors<double> sensors(sp);
  EXPECT_NEAR(sp.encoder_resolution(), 2 * M_PI / 2000, 1e-15);
  EXPECT_NEAR(sp.current_quantum(), 24.0 / 4096, 1e-15);
  DcmPlant<double>::State s;
  s.position = 1.0;  // 1 rad = 318.31 counts: floor → 318
  s.current = 1.0;   // 1 A = 170.67 LSB above mid-scale → rounds to 171 LSB
  const auto m = sensors.sample(s);
  EXPECT_EQ(m.encoder_counts, 318);
  EXPECT_NEAR(m.position, 318 * 2 * M_PI / 2000, 1e-15);
  EXPECT_NEAR(m.current, 171 * 24.0 / 4096, 1e-12);
  s.position = -1e-6;  // just below 0: count −1
  s.current = -50;     // beyond the range: clamped at −12 A
  const auto n = sensors.sample(s);
  EXPECT_EQ(n.encoder_counts, -1);
  EXPECT_NEAR(n.current, -12.0, 1e-12);
}

template <typename T>
class DcmPlantTyped : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(DcmPlantTyped, Scalars);

TYPED_TEST(DcmPlantTyped, TenThousandTicksAllocateNothingAndStayFinite) {
  using T = TypeParam;
  const DcmPlant<T> plant;
  DcmSensors<T> sensors;
  auto s = plant.initial_state();
  T sum = 0;
  ehctl::test::AllocationCounter counter;
  {
    ehctl::test::ForbidEigenHeap no_eigen_heap;
    for (int k = 0; k < 10000; ++k) {
      plant.step(s, T(6) * std::sin(T(k) * T(0.004)), T(1e-3));
      sum += sensors.sample(s).current;
    }
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_TRUE(std::isfinite(s.position) && std::isfinite(s.velocity));
}

}  // namespace
