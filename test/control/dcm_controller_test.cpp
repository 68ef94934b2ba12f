// The DC-motor servo's cascaded position controller: the pole placement against the
// characteristic polynomial it is meant to make, the first two steps computed by hand
// (filtered speed, P outer loop, PI inner loop), the at-rest friction compensation
// faded in by hand, the fault contract, a closed loop on the plant, and zero
// allocations over 10,000 steps.
#include "ehctl/control/dcm_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ehctl/plant/dcm_plant.hpp"
#include "ehctl/plant/dcm_sensors.hpp"
#include "malloc_counter.hpp"

namespace {

using Servo = ehctl::control::DcmPositionController<double>;
using ehctl::plant::DcmParams;

Servo::Params params(bool compensation) {
  auto p = Servo::Params::from_plant(DcmParams<double>{});
  p.friction_compensation = compensation;
  return p;
}

TEST(DcmControllerTest, PolePlacementPutsBothSpeedLoopPolesAtTheBandwidth) {
  const DcmParams<double> plant;
  const double w = 2 * M_PI * 30;
  const auto p = Servo::Params::from_plant(plant, w);
  // τ_m·s² + (1 + kp/k)·s + ki/k has a double root at −w: value and slope vanish.
  const double tau = plant.inertia() * plant.resistance /
                     (plant.torque_constant * plant.torque_constant);
  const double a1 = 1 + p.velocity.kp / plant.torque_constant;
  const double a0 = p.velocity.ki / plant.torque_constant;
  EXPECT_NEAR((tau * w * w - a1 * w + a0) / a0, 0, 1e-12);
  EXPECT_NEAR((-2 * tau * w + a1) / a1, 0, 1e-12);
  EXPECT_NEAR(p.position.kp, w / 4, 1e-12);
  EXPECT_EQ(p.velocity.output_max, 24.0);  // the plant's supply
  EXPECT_EQ(p.velocity.output_min, -24.0);
  EXPECT_EQ(p.compensator.positive.f_s, 6e-3);  // the plant's nominal friction
}

TEST(DcmControllerTest, FirstTwoStepsMatchHandComputation) {
  const auto p = params(false);
  const Servo servo(p);
  ASSERT_TRUE(servo.status());
  auto s = servo.initial_state();
  const double dt = 1e-3, kpp = p.position.kp, kp = p.velocity.kp, ki = p.velocity.ki;
  // Call 1: θ* = 1, θ = 0; the speed filter starts at rest: ω̂ = 0, ω* = kpp·1,
  // I = ki·ω*·dt, u = kp·ω* + I.
  auto out = servo.step(s, {1.0, 0.0, 0.5, dt});
  double w_ref = kpp * 1.0, integral = ki * w_ref * dt;
  EXPECT_NEAR(out.velocity, 0.0, 1e-15);
  EXPECT_NEAR(out.velocity_reference, w_ref, 1e-12);
  EXPECT_NEAR(out.command, kp * w_ref + integral, 1e-12);
  EXPECT_NEAR(out.torque, p.torque_constant * 0.5, 1e-15);
  EXPECT_EQ(out.estimate, 0.0);
  EXPECT_FALSE(out.fault);
  // Call 2: θ = 0.01 → ω̂ = (τ_v·0 + 0.01)/(τ_v + dt) = 5 rad/s.
  out = servo.step(s, {1.0, 0.01, 0.5, dt});
  const double w = 0.01 / (p.velocity_filter + dt);
  w_ref = kpp * 0.99;
  integral += ki * (w_ref - w) * dt;
  EXPECT_NEAR(out.velocity, w, 1e-12);
  EXPECT_NEAR(out.command, kp * (w_ref - w) + integral, 1e-12);
}

TEST(DcmControllerTest, AtRestTheCompensationIsFadedInAtTheSpeedReference) {
  const auto on = params(true);
  const Servo with(on), without(params(false));
  auto a = with.initial_state();
  auto b = without.initial_state();
  // θ* − θ = 0.02 rad: ω* = kpp·0.02 = 0.94 rad/s, inside the 2 rad/s band, at rest.
  const auto x = with.step(a, {0.02, 0.0, 0.0, 1e-3});
  const auto y = without.step(b, {0.02, 0.0, 0.0, 1e-3});
  const double w_ref = on.position.kp * 0.02;
  const auto& f = on.compensator.positive;
  const double tustin = f.f_c + (f.f_s - f.f_c) * std::exp(-w_ref / f.v_s) + f.f_v * w_ref;
  const double expected = w_ref / on.rest_band * tustin;
  EXPECT_NEAR(x.estimate, expected, 1e-15);
  // The estimate goes in as the voltage of its stall current, R/k·T̂.
  EXPECT_NEAR(x.command - y.command, expected * on.resistance / on.torque_constant, 1e-12);
}

TEST(DcmControllerTest, NonFiniteInputHoldsTheLastCommandAndInvalidParametersGiveZero) {
  const Servo servo(params(true));
  auto s = servo.initial_state();
  const double u = servo.step(s, {1.0, 0.0, 0.0, 1e-3}).command;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const Servo::Input bad : {Servo::Input{nan, 0.0, 0.0, 1e-3}, Servo::Input{1.0, nan, 0.0, 1e-3},
                                 Servo::Input{1.0, 0.0, nan, 1e-3}, Servo::Input{1.0, 0.0, 0.0, 0.0},
                                 Servo::Input{1.0, 0.0, 0.0, -1e-3}}) {
    const auto out = servo.step(s, bad);
    EXPECT_TRUE(out.fault);
    EXPECT_EQ(out.command, u);
  }
  EXPECT_EQ(s.fault_count, 5u);
  EXPECT_FALSE(servo.step(s, {1.0, 0.0, 0.0, 1e-3}).fault);  // the next good call clears it

  auto p = params(true);
  p.velocity_filter = -1;
  const Servo invalid(p);
  EXPECT_STREQ(invalid.status().field(), "velocity_filter");
  auto t = invalid.initial_state();
  const auto out = invalid.step(t, {1.0, 0.0, 0.0, 1e-3});
  EXPECT_TRUE(out.fault);
  EXPECT_EQ(out.command, 0.0);
  p = params(true);
  p.compensator.positive.f_s = 1e-3;  // below f_c: the compensator's own rule
  EXPECT_STREQ(Servo(p).status().field(), "positive.f_s");
}

TEST(DcmControllerTest, ClosesTheLoopOnThePlantAndHoldsTheTarget) {
  for (const bool compensation : {false, true}) {
    const ehctl::plant::DcmPlant<double> plant;
    ehctl::plant::DcmSensors<double> sensors;
    const Servo servo(params(compensation));
    auto ps = plant.initial_state();
    auto cs = servo.initial_state();
    double peak = 0;
    for (int k = 0; k < 600; ++k) {
      const auto m = sensors.sample(ps);
      plant.step(ps, servo.step(cs, {1.0, m.position, m.current, 1e-3}).command, 1e-3);
      peak = std::max(peak, ps.position);
    }
    // Held within a few encoder counts (3.1 mrad each) of the target, little overshoot.
    EXPECT_NEAR(ps.position, 1.0, 0.01) << compensation;
    EXPECT_LT(peak, 1.1) << compensation;
  }
}

template <typename T>
class DcmControllerTyped : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(DcmControllerTyped, Scalars);

TYPED_TEST(DcmControllerTyped, TenThousandStepsAllocateNothing) {
  using T = TypeParam;
  using S = ehctl::control::DcmPositionController<T>;
  for (const bool compensation : {false, true}) {
    auto p = S::Params::from_plant(DcmParams<T>{});
    p.friction_compensation = compensation;
    const S servo(p);
    ASSERT_TRUE(servo.status());
    auto s = servo.initial_state();
    T sum = 0;
    ehctl::test::AllocationCounter counter;
    for (int k = 0; k < 10000; ++k) {
      const T angle = T(0.003) * T(k % 400);
      sum += servo.step(s, {T(1), angle, T(0.1), T(1e-3)}).command;
    }
    EXPECT_EQ(counter.count(), 0u);
    EXPECT_TRUE(std::isfinite(sum));
  }
}

}  // namespace
