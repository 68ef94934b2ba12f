#include "ehctl/control/sliding_mode.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ehctl/friction/coulomb_viscous.hpp"
#include "ehctl/plant/ehb_plant.hpp"
#include "malloc_counter.hpp"

namespace {

using ehctl::control::SlidingModePressureController;
using CvSmc = SlidingModePressureController<double, ehctl::friction::CoulombViscous<double>>;

CvSmc::Params hand_params() {
  CvSmc::Params p;
  p.inertia = 2e-4;
  p.damping = 1e-4;
  p.hydraulic_gain = 3e5;
  p.load_torque_per_pa = 1.5e-7;
  p.stroke_per_rad = 3e-4;
  p.lambda = 50;
  p.reaching_rate = 100;
  p.switching_gain = 0.5;
  p.boundary_layer = 2e6;
  p.torque_limit = 3;
  return p;
}

ehctl::friction::CoulombViscous<double> hand_compensator() {
  ehctl::friction::CoulombViscous<double>::Params f;
  f.positive = {0.1, 0.5};
  f.negative = {0.1, 0.5};
  return ehctl::friction::CoulombViscous<double>(f);
}

TEST(SlidingModeTest, CommandMatchesTheControlLawComputedByHand) {
  const CvSmc smc(hand_params(), hand_compensator());
  ASSERT_TRUE(smc.status());
  auto state = smc.initial_state();
  // p = 4.9 MPa, p_des = 5 MPa rising at 1 MPa/s, ω = 10 rad/s.
  // e = −1e5; ė = 3e5·10 − 1e6 = 2e6; s = 2e6 + 50·(−1e5) = −3e6 (outside Φ → sat = −1)
  // T_eq = 1.5e-7·4.9e6 + 1e-4·10 + (2e-4/3e5)·(0 − 50·2e6 − 100·(−3e6)) = 0.735 + 0.001 + 0.13333…
  // T̂_f at v = 10·3e-4 = 3 mm/s: 0.1 + 0.5·0.003 = 0.1015;  −K·sat = +0.5
  const double expected = 0.735 + 0.001 + 2e-4 / 3e5 * (-50 * 2e6 + 100 * 3e6) + 0.1015 + 0.5;
  const double torque = smc.step(state, {5e6, 1e6, 0, 4.9e6, 10, 1e-3}).command;
  EXPECT_NEAR(torque, expected, 1e-12);
  EXPECT_NEAR(state.surface, -3e6, 1e-6);
  // Inside the boundary layer sat(s/Φ) = s/Φ: p = 5 MPa, ω = 3.4 rad/s → s = 2e4.
  const double t2 = smc.step(state, {5e6, 1e6, 0, 5e6, 3.4, 1e-3}).command;
  const double e_dot = 3e5 * 3.4 - 1e6;
  const double s2 = e_dot;
  const double expected2 = 1.5e-7 * 5e6 + 1e-4 * 3.4 + 2e-4 / 3e5 * (-50 * e_dot - 100 * s2) +
                           (0.1 + 0.5 * 3.4 * 3e-4) - 0.5 * s2 / 2e6;
  EXPECT_NEAR(t2, expected2, 1e-12);
}

TEST(SlidingModeTest, RetractingTheLoadTermUsesTheBackDrivenScrew) {
  auto params = hand_params();
  params.back_drive_torque_per_pa = 1.2e-7;
  params.friction_compensation = false;
  const CvSmc smc(params, hand_compensator());
  auto state = smc.initial_state();
  // Retracting at ω = −10 rad/s: the pressure drives the screw, c_b·p is its load.
  // e = 1e5; ė = 3e5·(−10) + 1e6 = −2e6; s = −2e6 + 50·1e5 = 3e6 (sat = +1).
  const double e_dot = -2e6, s = 3e6;
  const double expected = 1.2e-7 * 5e6 + 1e-4 * -10 + 2e-4 / 3e5 * (-50 * e_dot - 100 * s) - 0.5;
  EXPECT_NEAR(smc.step(state, {4.9e6, -1e6, 0, 5e6, -10, 1e-3}).command, expected, 1e-12);
}

TEST(SlidingModeTest, AtRestCompensatesTowardsTheMotionTheSurfaceAsksFor) {
  const CvSmc smc(hand_params(), hand_compensator());
  auto state = smc.initial_state();
  // needs more pressure: push forward
  EXPECT_GT(smc.step(state, {6e6, 0, 0, 5e6, 0, 1e-3}).estimate, 0.09);
  // needs less: retract
  EXPECT_LT(smc.step(state, {4e6, 0, 0, 5e6, 0, 1e-3}).estimate, -0.09);
}

TEST(SlidingModeTest, CompensationOffRemovesTheFrictionTerm) {
  auto params = hand_params();
  const CvSmc with(params, hand_compensator());
  params.friction_compensation = false;
  const CvSmc without(params, hand_compensator());
  auto a = with.initial_state();
  auto b = without.initial_state();
  const double ta = with.step(a, {5e6, 1e6, 0, 4.9e6, 10, 1e-3}).command;
  const double tb = without.step(b, {5e6, 1e6, 0, 4.9e6, 10, 1e-3}).command;
  EXPECT_NEAR(ta - tb, 0.1015, 1e-12);
}

TEST(SlidingModeTest, NonFiniteInputHoldsTheLastCommandAndRaisesFault) {
  const CvSmc smc(hand_params(), hand_compensator());
  auto state = smc.initial_state();
  const double first = smc.step(state, {5e6, 0, 0, 4e6, 0, 1e-3}).command;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(smc.step(state, {5e6, 0, 0, nan, 0, 1e-3}).command, first);
  EXPECT_EQ(smc.step(state, {5e6, 0, 0, 4e6, std::numeric_limits<double>::infinity(), 1e-3}).command, first);
  EXPECT_TRUE(smc.step(state, {5e6, 0, 0, nan, 0, 1e-3}).fault);
  EXPECT_EQ(state.fault_count, 3u);
  EXPECT_FALSE(smc.step(state, {5e6, 0, 0, 4e6, 0, 1e-3}).fault);
  EXPECT_TRUE(std::isfinite(smc.step(state, {5e6, 0, 0, 4.5e6, 0, 1e-3}).command));
}

TEST(SlidingModeTest, CommandIsClampedToTheTorqueLimit) {
  const CvSmc smc(hand_params(), hand_compensator());
  auto state = smc.initial_state();
  EXPECT_EQ(smc.step(state, {20e6, 0, 0, 0, 0, 1e-3}).command, 3.0);
  EXPECT_EQ(smc.step(state, {0, 0, 0, 20e6, 0, 1e-3}).command, -3.0);
}

TEST(SlidingModeTest, ValidationNamesTheField) {
  auto p = hand_params();
  p.boundary_layer = 0;
  EXPECT_STREQ(p.validate().field(), "boundary_layer");
  p = hand_params();
  p.lambda = std::numeric_limits<double>::quiet_NaN();
  EXPECT_STREQ(p.validate().field(), "lambda");
}

template <typename T>
class SmcClosedLoopTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(SmcClosedLoopTest, Scalars);

// Closed loop on the full plant (double) with the controller on T, as on the DSP:
// a 10 MPa request reaches the 2 % band within paper A's 200 ms and settles within
// 0.1 MPa; the controller step allocates nothing.
TYPED_TEST(SmcClosedLoopTest, TenMegapascalRequestWithinTwoHundredMilliseconds) {
  using T = TypeParam;
  using Smc = SlidingModePressureController<T>;
  const ehctl::plant::EhbPlant<double> plant;
  const Smc smc(Smc::Params::from_plant(ehctl::plant::EhbParams<T>{}),
                ehctl::friction::FourLine<T>(ehctl::plant::default_ehb_compensator<T>()));
  ASSERT_TRUE(smc.status());
  auto s = plant.initial_state();
  auto c = smc.initial_state();
  double previous_theta = 0, time_to_target = -1, worst_late_error = 0;
  ehctl::test::AllocationCounter counter;
  std::size_t controller_allocations = 0;
  for (int k = 0; k < 600; ++k) {
    const double omega = (s.theta - previous_theta) / 1e-3;
    previous_theta = s.theta;
    const std::size_t before = counter.count();
    const T torque = smc.step(c, {T(10e6), T(0), T(0), T(s.master_pressure), T(omega), T(1e-3)}).command;
    controller_allocations += counter.count() - before;
    plant.step(s, ehctl::plant::EhbInput<double>{double(torque)}, 1e-3);
    if (time_to_target < 0 && std::abs(s.master_pressure - 10e6) <= 0.02 * 10e6) time_to_target = s.time;
    if (s.time > 0.4) worst_late_error = std::max(worst_late_error, std::abs(s.master_pressure - 10e6));
  }
  EXPECT_GT(time_to_target, 0.0);
  EXPECT_LE(time_to_target, 0.200);
  EXPECT_LT(worst_late_error, 0.1e6);
  EXPECT_EQ(controller_allocations, 0u);
}

}  // namespace
