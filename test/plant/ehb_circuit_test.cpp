// The circuit of paper A Fig. 1 in the EHB plant: each mode's valve state matters
// (each test fails if the plant ignored it), the nut pushes but does not pull the
// piston, the backup relation, and the energy balance with each leg's efficiency.
// The expectations come from the parts' own static equations (simulator springs,
// areas, the backup relation's separate integration), not from the plant's ODE.
#include <gtest/gtest.h>

#include <cmath>

#include "ehctl/plant/ehb_backup_relation.hpp"
#include "ehctl/plant/ehb_plant.hpp"
#include "malloc_counter.hpp"

namespace {

using ehctl::plant::EhbBackupRelation;
using ehctl::plant::EhbInput;
using ehctl::plant::EhbMode;
using ehctl::plant::EhbParams;
using ehctl::plant::EhbPlant;
using Plant = EhbPlant<double>;

constexpr double kTick = 1e-3;

Plant::State in_mode(const Plant& plant, EhbMode mode) {
  auto s = plant.initial_state();
  plant.set_mode(s, mode);
  plant.settle_valves(s);
  return s;
}

// Drive `ticks` ticks with the foot ramping to `stroke` in the first half.
void run(const Plant& plant, Plant::State& s, double torque, double stroke, int ticks,
         double driver_force = 0.0) {
  EhbInput<double> in;
  in.motor_torque = torque;
  in.driver_force = driver_force;
  const double start = s.foot_target;
  for (int k = 1; k <= ticks; ++k) {
    in.push_rod_stroke = start + (stroke - start) * std::min(1.0, 2.0 * k / ticks);
    plant.step(s, in, kTick);
  }
}

// The pedal's static force–travel curve of the simulator alone, from its springs and
// the pedal return spring (rod force [N] at rod stroke x [m]).
double simulator_curve(const EhbParams<double>& p, double x) {
  const auto& c = p.pedal_cylinder;
  const double travel = (x - c.port_stroke) * c.area / p.simulator.area;
  return p.simulator.spring_force(travel) * c.area / p.simulator.area + c.return_force(x);
}

TEST(EhbCircuitBrakeByWire, PedalFollowsTheSimulatorWhateverTheMasterPressure) {
  const Plant plant;
  const auto& p = plant.params();
  for (const double torque : {0.0, 1.2}) {
    auto s = in_mode(plant, EhbMode::kBrakeByWire);
    run(plant, s, torque, 0.020, 3000);
    if (torque > 0) {
      EXPECT_GT(s.master_pressure, 7e6);
    } else {
      EXPECT_EQ(s.master_pressure, 0.0);
    }
    // Pedal feel: the rod force is the simulator's, at the rod's actual stroke.
    EXPECT_NEAR(s.driver_force, simulator_curve(p, s.push_rod_stroke), 0.01 * s.driver_force)
        << "torque " << torque;
    EXPECT_NEAR(s.simulator_travel, s.push_rod_stroke - p.pedal_cylinder.port_stroke, 1e-4);
    EXPECT_NEAR(s.low_chamber_pressure, 0.0, 1e3);  // vented, not the pedal's
  }
}

TEST(EhbCircuitBrakeByWire, ValveSwitchingTakesItsTime) {
  const Plant plant;
  auto s = plant.initial_state();  // active: NC closed
  ASSERT_EQ(s.nc_opening, 0.0);
  plant.set_mode(s, EhbMode::kBrakeByWire);
  const double t_switch = plant.params().nc_valve.switching_time;
  for (int k = 0; k < 2; ++k) plant.step(s, EhbInput<double>{}, kTick);
  EXPECT_NEAR(s.nc_opening, 2e-3 / t_switch, 1e-9);
  EXPECT_EQ(s.no_opening, 0.0);
  for (int k = 0; k < 10; ++k) plant.step(s, EhbInput<double>{}, kTick);
  EXPECT_EQ(s.nc_opening, 1.0);
}

TEST(EhbCircuitBackup, PressureFollowsTheBackupRelationWithTheMotorOff) {
  const Plant plant;
  const EhbBackupRelation<double> relation(plant.params());
  auto s = in_mode(plant, EhbMode::kBackup);
  run(plant, s, 0.0, 0.008, 2000);
  EXPECT_EQ(s.theta, 0.0);           // the nut stays home: the piston left it
  EXPECT_EQ(s.contact_force, 0.0);
  EXPECT_GT(s.master_pressure, 3e6);
  EXPECT_NEAR(s.master_pressure, relation.pressure_at_push_rod(s.push_rod_stroke),
              0.01 * s.master_pressure);
  EXPECT_NEAR(s.master_pressure, relation.pressure_at_force(s.driver_force),
              0.01 * s.master_pressure);
}

TEST(EhbCircuitBackup, NoValveForcedShutBuildsNoPressure) {
  const Plant plant;
  auto s = in_mode(plant, EhbMode::kBackup);
  s.valves.no_open = false;  // a stuck-shut NO valve
  plant.settle_valves(s);
  run(plant, s, 0.0, 0.008, 2000);
  EXPECT_LT(s.master_pressure, 1e4);
  EXPECT_LT(s.piston_stroke, 1e-4);
  EXPECT_GT(s.pedal_pressure, 5e6);  // the driver stands on a locked pedal
}

TEST(EhbCircuitBackup, TheNutCannotPullThePistonBack) {
  const Plant plant;
  auto s = in_mode(plant, EhbMode::kBackup);
  run(plant, s, 0.0, 0.008, 1500);
  const double p_driver = s.master_pressure;
  run(plant, s, -1.0, 0.008, 500);  // motor pulls the nut home: nothing to pull
  EXPECT_EQ(s.theta, 0.0);
  EXPECT_NEAR(s.master_pressure, p_driver, 0.01 * p_driver);
}

TEST(EhbCircuitBackup, PressureBackDrivesTheUnpoweredMotorAndReleases) {
  // The stuck brake of a decoupled nut: after a 10 MPa active apply the controller
  // dies (backup, motor off); the pressure must push the piston and nut home.
  const Plant plant;
  auto s = plant.initial_state();
  run(plant, s, 1.5, 0.0, 400);
  ASSERT_GT(s.master_pressure, 9e6);
  plant.set_mode(s, EhbMode::kBackup);
  run(plant, s, 0.0, 0.0, 300);
  EXPECT_LT(s.master_pressure, 0.05e6);
  EXPECT_LT(s.theta * plant.params().stroke_per_rad(), plant.params().idle_stroke);
}

TEST(EhbCircuitActive, ThePedalIsIsolatedFromTheMasterCylinder) {
  const Plant plant;
  auto quiet = plant.initial_state();
  auto pushed = plant.initial_state();
  run(plant, quiet, 1.0, 0.0, 1000);
  run(plant, pushed, 1.0, 0.010, 1000);
  EXPECT_NEAR(pushed.master_pressure, quiet.master_pressure, 1e3);
  EXPECT_LT(pushed.push_rod_stroke, 1e-3);  // locked pedal: the driver cannot add fluid
  EXPECT_GT(pushed.pedal_pressure, 1e6);
}

TEST(EhbCircuitBoost, TheDriversPressureAddsToTheMotors) {
  const Plant plant;
  const auto& p = plant.params();
  const double force = 2000.0;  // force-driven driver [N at the rod]
  auto active = plant.initial_state();
  auto boost = in_mode(plant, EhbMode::kBoost);
  run(plant, active, 0.8, 0.0, 1500, force);
  run(plant, boost, 0.8, 0.0, 1500, force);
  // The driver's pedal pressure acts on A_l: Δp_m ≈ (F − F_r)/A_c·A_l/A_m, less what
  // the stiction band (±f_s through the screw, ≈1.5 MPa) leaves open.
  const double expected =
      (force - p.pedal_cylinder.return_force(boost.push_rod_stroke)) / p.pedal_cylinder.area *
      p.low_chamber_area / p.piston_area;
  EXPECT_GT(boost.master_pressure - active.master_pressure, expected - 1.6e6);
  EXPECT_NEAR(boost.low_chamber_pressure, boost.pedal_pressure, 1e4);
}

TEST(EhbCircuitEnergy, ApplyReleaseCycleBalancesWithEachLegsEfficiency) {
  const Plant plant;
  const auto& p = plant.params();
  auto s = plant.initial_state();
  run(plant, s, 1.5, 0.0, 400);  // apply to ~10 MPa, hold
  ASSERT_GT(s.master_pressure, 9e6);
  run(plant, s, 0.0, 0.0, 600);  // release: the pressure back-drives the motor home
  ASSERT_EQ(s.master_pressure, 0.0);
  ASSERT_EQ(s.omega, 0.0);
  ASSERT_EQ(s.piston_speed, 0.0);
  const auto& e = s.energy;
  // Each leg with its efficiency: driving, the nut passes η_f of the rotor's work;
  // back-driven, the rotor receives η_b of the nut's (never more than it got).
  EXPECT_NEAR(e.screw_forward_out / e.screw_forward_in, p.screw_efficiency, 1e-3);
  EXPECT_NEAR(e.screw_back_out / e.screw_back_in, p.back_drive_efficiency, 1e-3);
  EXPECT_GT(e.screw_back_in, 0.5 * e.screw_forward_out);  // a real back-driven leg
  // Round trip, at rest again: the motor's work went into friction, damping, the
  // screw, the contact, the fluid and the stops; springs and masses hold nothing.
  const double spent =
      e.friction + e.damping + e.screw_loss() + e.contact + e.fluid + e.stops;
  EXPECT_GT(e.motor, 1.0);
  EXPECT_NEAR(spent / e.motor, 1.0, 0.02);
  EXPECT_GT(e.fluid, 0.0);  // the lines dissipate
}

TEST(EhbCircuitEnergy, BackupCycleTheDriverPaysForTheFluid) {
  const Plant plant;
  auto s = in_mode(plant, EhbMode::kBackup);
  run(plant, s, 0.0, 0.008, 1500);
  run(plant, s, 0.0, 0.0, 1500);  // the driver lets go
  EXPECT_LT(s.master_pressure, 0.05e6);
  EXPECT_EQ(s.energy.motor, 0.0);
  EXPECT_GT(s.energy.driver, 0.1);
}

TEST(EhbCircuitAllocation, TicksWithValvesAndSimulatorAllocateNothing) {
  const Plant plant;
  auto s = in_mode(plant, EhbMode::kBrakeByWire);
  ehctl::test::AllocationCounter counter;
  EhbInput<double> in;
  for (int k = 0; k < 5000; ++k) {
    in.motor_torque = 1.0 + 0.5 * std::sin(k * 0.01);
    in.push_rod_stroke = 0.01 * (1.0 + std::sin(k * 0.003));
    if (k == 2500) plant.set_mode(s, EhbMode::kBackup);
    plant.step(s, in, kTick);
  }
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
