// EHB plant against physics that does not come from the plant code: fluid volume
// conservation, static torque balance, the stiction threshold, the dead zone, the
// lumped pressure/angle gain. The circuit's modes and the energy balance are in
// ehb_circuit_test.cpp.
#include "ehctl/plant/ehb_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "ehctl/friction/lugre.hpp"
#include "malloc_counter.hpp"

namespace {

using ehctl::plant::EhbInput;
using ehctl::plant::EhbMode;
using ehctl::plant::EhbParams;
using ehctl::plant::EhbPlant;

template <typename T>
class EhbPlantTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(EhbPlantTest, Scalars);

TEST(EhbParamsTest, DefaultsAreConsistentForAPassengerCar) {
  const EhbParams<double> p;
  ASSERT_TRUE(p.validate());
  // 10 MPa load torque below half the peak torque: margin to accelerate.
  EXPECT_NEAR(p.load_torque(10e6), 0.002 * 10e6 * 3.8777e-4 / (2 * M_PI * 0.9), 1e-9);
  EXPECT_LT(p.load_torque(10e6), 0.5 * p.torque_limit);
  // Caliper volume at 10 MPa: 3.6 cm³ (catalogue-level), i.e. 9.3 mm of piston stroke.
  EXPECT_NEAR(p.wheel_compliance(0) * 10e6, 3.6e-6, 1e-8);
  // The brake's idle stroke, paper A §4.2's 2.8 mm, from the parts: 0.2 mm of pedal
  // cylinder port, 0.8 mm of master port, 0.1019 mm of pad clearance × A_w / A_m.
  EXPECT_NEAR(p.push_rod_idle_stroke(), 0.2e-3 + 0.8e-3 + 1.0191e-4 * 6.8487e-3 / 3.8777e-4, 1e-12);
  EXPECT_NEAR(p.push_rod_idle_stroke(), 2.8e-3, 1e-6);
  // Back-drive efficiency from the catalogue rule 2 − 1/η.
  EXPECT_NEAR(p.back_drive_efficiency, 2.0 - 1.0 / p.screw_efficiency, 1e-4);
  // Line time constant C_w/K_mw about a millisecond: pressure at the wheel lags by ~1 ms.
  const double tau_line = p.wheel_compliance(0) / p.laminar_coefficient(0);
  EXPECT_GT(tau_line, 2e-4);
  EXPECT_LT(tau_line, 5e-3);
}

TEST(EhbParamsTest, ValidationNamesTheField) {
  EhbParams<double> p;
  p.circuits[0].wheel_stiffness = -1.0;
  EXPECT_STREQ(p.validate().field(), "circuit.wheel_stiffness");
  p = {};
  p.idle_stroke = 0.05;
  EXPECT_STREQ(p.validate().field(), "idle_stroke");
  p = {};
  p.screw_efficiency = 1.2;
  EXPECT_STREQ(p.validate().field(), "screw_efficiency");
  p = {};
  p.back_drive_efficiency = 1.1;
  EXPECT_STREQ(p.validate().field(), "back_drive_efficiency");
  p = {};
  p.nc_valve.switching_time = 0.0;
  EXPECT_STREQ(p.validate().field(), "nc_valve.switching_time");
  p = {};
  p.simulator.soft_stiffness = -1.0;
  EXPECT_STREQ(p.validate().field(), "simulator.soft_stiffness");
  p = {};
  p.pedal_cylinder.port_stroke = 0.05;
  EXPECT_STREQ(p.validate().field(), "pedal_cylinder.port_stroke");
}

TYPED_TEST(EhbPlantTest, TorqueBelowBreakawayDoesNotMoveThePiston) {
  using T = TypeParam;
  const EhbPlant<T> plant;
  auto s = plant.initial_state();
  const T breakaway = plant.friction().breakaway_force(T(1));  // 0.20 N·m
  for (int k = 0; k < 100; ++k) plant.step(s, EhbInput<T>{breakaway * T(0.95)}, T(1e-3));
  EXPECT_EQ(s.theta, T(0));
  EXPECT_TRUE(s.stuck);
  for (int k = 0; k < 20; ++k) plant.step(s, EhbInput<T>{breakaway * T(1.1)}, T(1e-3));
  EXPECT_GT(s.theta, T(0));
}

TYPED_TEST(EhbPlantTest, NoPressureInsideTheIdleStroke) {
  using T = TypeParam;
  const EhbPlant<T> plant;
  auto s = plant.initial_state();
  while (s.piston_stroke < plant.params().idle_stroke * T(0.9) && s.time < T(1))
    plant.step(s, EhbInput<T>{T(0.5)}, T(1e-3));
  EXPECT_LT(s.time, T(1));
  EXPECT_EQ(s.master_pressure, T(0));
  EXPECT_EQ(s.wheel_pressure[0], T(0));
}

TEST(EhbPlantConservation, DisplacedVolumeEqualsCompressedPlusCaliperVolume) {
  const EhbPlant<double> plant;
  const auto& p = plant.params();
  auto s = plant.initial_state();
  // Fluid pushed past the port = caliper volume + compression of the chamber fluid.
  // The chamber's volume changes while it is compressed, so its share is the path
  // integral ∫ V_m/β dp_m, accumulated here tick by tick (trapezoid in V_m).
  double compressed = 0.0;
  auto chamber = [&](double stroke) {
    return (p.max_stroke - stroke) * p.piston_area + p.dead_volume;
  };
  for (int k = 0; k < 1500; ++k) {  // push to ~9 MPa and ring down
    const double p_before = s.master_pressure, x_before = s.piston_stroke;
    plant.step(s, EhbInput<double>{1.4}, 1e-3);
    compressed += 0.5 * (chamber(x_before) + chamber(s.piston_stroke)) / p.bulk_modulus *
                  (s.master_pressure - p_before);
  }
  const double displaced = (s.piston_stroke - p.idle_stroke) * p.piston_area;
  const double stored = p.circuits[0].volume(s.wheel_pressure[0]) + compressed;
  EXPECT_GT(s.master_pressure, 5e6);
  EXPECT_NEAR(stored / displaced, 1.0, 2e-4);
}

TEST(EhbPlantStatics, AtRestTheTorqueBalancesPressureWithinTheStictionBand) {
  const EhbPlant<double> plant;
  const auto& p = plant.params();
  auto s = plant.initial_state();
  const double torque = 1.2;
  for (int k = 0; k < 3000; ++k) plant.step(s, EhbInput<double>{torque}, 1e-3);
  ASSERT_EQ(s.omega, 0.0);
  // The piston's thrust F = p·A_m + return spring (low chamber vented) holds the rotor
  // within the breakaway band in both directions, each with its own efficiency:
  // T_m − k·F/η_f <= f_s(+) and T_m − k·F·η_b >= −f_s(−).
  const double k = p.stroke_per_rad();
  const double thrust = s.master_pressure * p.piston_area + p.return_preload +
                        p.return_stiffness * s.piston_stroke;
  EXPECT_LE(torque - k * thrust / p.screw_efficiency, plant.friction().breakaway_force(1.0) + 1e-9);
  EXPECT_GE(torque - k * thrust * p.back_drive_efficiency,
            -plant.friction().breakaway_force(-1.0) - 1e-9);
  EXPECT_NEAR(s.contact_force, thrust, 1.0);                  // piston at rest on the nut
  EXPECT_NEAR(s.wheel_pressure[0], s.master_pressure, 1.0);  // no flow at rest
}

TEST(EhbPlantKinematics, PressurePerMotorAngleMatchesTheLumpedGain) {
  const EhbPlant<double> plant;
  const auto& p = plant.params();
  auto s = plant.initial_state();
  // Slow push (quasi-static): dp_m/dθ → K_h, the control-oriented model's gain.
  double p1 = 0, th1 = 0;
  for (int k = 0; k < 4000; ++k) {
    plant.step(s, EhbInput<double>{0.3 + 0.0004 * k}, 1e-3);
    if (s.master_pressure > 2e6 && p1 == 0) {
      p1 = s.master_pressure;
      th1 = s.theta;
    }
    if (s.master_pressure > 6e6 && p1 != 0) break;
  }
  ASSERT_GT(p1, 0);
  const double gain = (s.master_pressure - p1) / (s.theta - th1);
  EXPECT_NEAR(gain / p.hydraulic_gain(), 1.0, 0.02);
}

TYPED_TEST(EhbPlantTest, TorqueIsSaturatedAndNaNCommandsAreIgnored) {
  using T = TypeParam;
  const EhbPlant<T> plant;
  EXPECT_EQ(plant.saturate_torque(T(10), T(0)), plant.params().torque_limit);
  EXPECT_EQ(plant.saturate_torque(T(-10), T(0)), -plant.params().torque_limit);
  EXPECT_NEAR(plant.saturate_torque(T(10), T(375)), plant.params().torque_limit / T(2), T(1e-4));
  EXPECT_EQ(plant.saturate_torque(std::numeric_limits<T>::quiet_NaN(), T(0)), T(0));
}

TEST(EhbPlantFriction, RunsWithLugreAsTheTrueFriction) {
  using Lugre = ehctl::friction::Lugre<double>;
  typename Lugre::Params lp;
  // LuGre in torque units on piston speed: levels as the default Tustin, σ0 giving
  // 0.2 N·m at 20 µm of pre-sliding.
  for (auto* b : {&lp.positive, &lp.negative}) {
    b->f_c = 0.12; b->f_s = 0.20; b->v_s = 0.01; b->sigma0 = 1e4; b->sigma1 = 5; b->sigma2 = 0.5;
  }
  const EhbPlant<double, Lugre> plant(EhbParams<double>{}, Lugre(lp));
  ASSERT_TRUE(plant.status());
  auto s = plant.initial_state();
  for (int k = 0; k < 300; ++k) plant.step(s, EhbInput<double>{1.0}, 1e-3);
  EXPECT_GT(s.master_pressure, 3e6);
  EXPECT_TRUE(std::isfinite(s.master_pressure));
}

TEST(EhbPlantAllocation, TenThousandTicksAllocateNothing) {
  const EhbPlant<double> plant;
  auto s = plant.initial_state();
  ehctl::test::AllocationCounter counter;
  for (int k = 0; k < 10000; ++k)
    plant.step(s, EhbInput<double>{1.0 + 0.5 * std::sin(k * 0.01)}, 1e-3);
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
