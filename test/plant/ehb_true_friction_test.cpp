// The EHB plant with the selectable true friction (plant/ehb_actuator_friction.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "ehctl/plant/ehb_actuator_friction.hpp"
#include "ehctl/plant/ehb_plant.hpp"
#include "malloc_counter.hpp"

namespace {

using ehctl::plant::EhbInput;
using ehctl::plant::EhbPlant;
using ehctl::plant::EhbTrueFriction;

EhbTrueFriction<double> true_friction(bool tustin) {
  EhbTrueFriction<double>::Params p;
  p.use_second = tustin;
  p.first = ehctl::plant::default_ehb_actuator_friction<double>();
  p.second = ehctl::plant::default_ehb_friction<double>();
  return EhbTrueFriction<double>(p);
}

// Torque profile that sticks, breaks away, reverses and builds pressure.
double torque_at(int k) { return 1.2 * std::sin(k * 0.004) + 0.3 * std::sin(k * 0.05); }

TEST(EhbTrueFriction, TustinChoiceIsThePlainTustinPlantExactly) {
  const EhbPlant<double> plain;  // Tustin truth with the Karnopp stick test
  const EhbPlant<double, EhbTrueFriction<double>> chosen({}, true_friction(true));
  auto a = plain.initial_state();
  auto b = chosen.initial_state();
  for (int k = 0; k < 3000; ++k) {
    EhbInput<double> in;
    in.motor_torque = torque_at(k);
    plain.step(a, in, 1e-3);
    chosen.step(b, in, 1e-3);
    ASSERT_EQ(a.theta, b.theta) << k;
    ASSERT_EQ(a.master_pressure, b.master_pressure) << k;
    ASSERT_EQ(a.stuck, b.stuck) << k;
  }
}

TEST(EhbTrueFriction, LoadedLugrePlantPreSlidesBelowBreakawayAndStepsWithoutAllocating) {
  const EhbPlant<double, EhbTrueFriction<double>> plant({}, true_friction(false));
  ASSERT_TRUE(plant.status());
  auto s = plant.initial_state();
  // 0.02 N·m is below f_c = 0.031 N·m: the rotor creeps only by the bristle
  // deflection, z ≈ T/σ0 = 0.02/3000 = 6.7 µm of piston (plus damping losses).
  EhbInput<double> in;
  in.motor_torque = 0.02;
  for (int k = 0; k < 500; ++k) plant.step(s, in, 1e-3);
  EXPECT_GT(s.piston_stroke, 1e-6);
  EXPECT_LT(s.piston_stroke, 2e-5);
  // At rest the motor torque is balanced by friction and the screw's load (the
  // piston's return spring through the nut contact, forward efficiency).
  const double screw = plant.params().stroke_per_rad() * s.contact_force /
                       plant.params().screw_efficiency;
  EXPECT_NEAR(s.friction_torque + screw, 0.02, 2e-3);
  ehctl::test::AllocationCounter counter;
  for (int k = 0; k < 2000; ++k) {
    in.motor_torque = torque_at(k);
    plant.step(s, in, 1e-3);
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(std::isfinite(s.master_pressure));
}

}  // namespace
