// The longitudinal vehicle, the regenerative limit, the blending and booster laws:
// against closed forms (uniform deceleration, v²/2a, the kinetic energy shared
// between the machine and the brakes) and hand-computed values of each formula.
#include <gtest/gtest.h>

#include <cmath>

#include "ehctl/control/brake_blending.hpp"
#include "ehctl/control/ehb_booster.hpp"
#include "ehctl/vehicle/longitudinal.hpp"
#include "ehctl/vehicle/regen_limit.hpp"

namespace {

using ehctl::vehicle::LongitudinalVehicle;
using ehctl::vehicle::RegenLimit;

template <typename T>
class VehicleTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(VehicleTest, Scalars);

// 2 MPa and 400 N·m of regeneration on the default car: a = (4.875e-4·2e6 + 400) /
// (0.31·1500) = 2.9570 m/s², held until the car stops: v0/a to stop, v0²/(2a) of
// distance, and the kinetic energy split between the two in proportion to torque.
TYPED_TEST(VehicleTest, UniformDecelerationToAStop) {
  using T = TypeParam;
  const LongitudinalVehicle<T> car;
  auto s = car.initial_state(T(20));
  const double a = (4.875e-4 * 2e6 + 400.0) / (0.31 * 1500.0);
  const double tol = std::is_same<T, float>::value ? 2e-3 : 1e-9;
  int ticks = 0;
  while (s.speed > T(0) && ticks < 100000) {
    car.step(s, T(2e6), T(400), T(1e-3));
    ++ticks;
    if (s.speed > T(0)) {
      EXPECT_NEAR(double(s.deceleration), a, a * tol);
    }
  }
  EXPECT_EQ(ticks, int(std::ceil(20.0 / a / 1e-3)));
  EXPECT_NEAR(double(s.distance), 20.0 * 20.0 / (2 * a), 20.0 * 20.0 / (2 * a) * tol);
  const double kinetic = 0.5 * 1500 * 20.0 * 20.0;
  EXPECT_NEAR(double(s.regen_energy + s.friction_energy), kinetic, kinetic * tol);
  EXPECT_NEAR(double(s.regen_energy / s.friction_energy), 400.0 / 975.0, tol);
  // Stopped, it stays stopped (the brakes hold, they do not drive it backwards).
  car.step(s, T(2e6), T(400), T(1e-3));
  EXPECT_EQ(s.speed, T(0));
  EXPECT_EQ(s.deceleration, T(0));
}

TYPED_TEST(VehicleTest, InvalidParamsAreReported) {
  using T = TypeParam;
  typename LongitudinalVehicle<T>::Params p;
  p.mass = T(0);
  EXPECT_STREQ(LongitudinalVehicle<T>(p).status().field(), "mass");
  typename RegenLimit<T>::Params r;
  r.full_speed = r.off_speed;
  EXPECT_STREQ(RegenLimit<T>(r).status().field(), "full_speed");
  EXPECT_EQ(RegenLimit<T>(r).max_wheel_torque(T(10), T(0.31)), T(0));
}

// T_max(v) = w(v)·min(1000 N·m, 50 kW·0.31 m / v), w from 0 at 1.5 m/s to 1 at 4 m/s.
TYPED_TEST(VehicleTest, RegenLimitFadesThenHoldsTorqueThenPower) {
  using T = TypeParam;
  const RegenLimit<T> regen;
  const T r = T(0.31);
  EXPECT_EQ(regen.max_wheel_torque(T(0), r), T(0));
  EXPECT_EQ(regen.max_wheel_torque(T(1.5), r), T(0));
  EXPECT_NEAR(double(regen.max_wheel_torque(T(2.75), r)), 500.0, 1e-3);  // half faded
  EXPECT_NEAR(double(regen.max_wheel_torque(T(10), r)), 1000.0, 1e-3);   // corner 15.5 m/s
  EXPECT_NEAR(double(regen.max_wheel_torque(T(20), r)), 50e3 * 0.31 / 20, 1e-3);
  EXPECT_NEAR(double(regen.max_wheel_torque(T(31), r)), 500.0, 1e-3);
}

TYPED_TEST(VehicleTest, BlendingGivesRegenFirstAndTheRestAsPressure) {
  using T = TypeParam;
  auto s = ehctl::control::blend_brakes(T(600), T(800), T(4.875e-4));
  EXPECT_EQ(s.regen_torque, T(600));
  EXPECT_EQ(s.friction_pressure, T(0));
  s = ehctl::control::blend_brakes(T(1500), T(800), T(4.875e-4));
  EXPECT_EQ(s.regen_torque, T(800));
  EXPECT_NEAR(double(s.friction_pressure), 700 / 4.875e-4, 1e-6 * 700 / 4.875e-4);
  s = ehctl::control::blend_brakes(T(-5), T(800), T(4.875e-4));
  EXPECT_EQ(s.regen_torque, T(0));
  EXPECT_EQ(s.friction_pressure, T(0));
  s = ehctl::control::blend_brakes(std::numeric_limits<T>::quiet_NaN(), T(800), T(4.875e-4));
  EXPECT_EQ(s.regen_torque, T(0));
  EXPECT_TRUE(std::isnan(s.friction_pressure));
}

TYPED_TEST(VehicleTest, BoosterMultipliesThePushRodForce) {
  using T = TypeParam;
  const ehctl::control::EhbBooster<T> booster({T(4), T(3.8777e-4)});
  EXPECT_NEAR(double(booster.pressure_request(T(340))), 4 * 340 / 3.8777e-4, 1.0);
  EXPECT_EQ(booster.pressure_request(T(-10)), T(0));
  const ehctl::control::EhbBooster<T> weak({T(0.5), T(3.8777e-4)});
  EXPECT_FALSE(weak.status());
  EXPECT_EQ(weak.pressure_request(T(340)), T(0));
}

}  // namespace
