// The control-oriented model against the full plant it is derived from (the check of
// paper A §5.1, Fig. 10, with the full model in place of the rig).
#include "ehctl/plant/ehb_control_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "ehctl/core/random.hpp"
#include "ehctl/plant/ehb_plant.hpp"

namespace {

using ehctl::plant::EhbControlModel;
using ehctl::plant::EhbInput;
using ehctl::plant::EhbParams;
using ehctl::plant::EhbPlant;

TEST(EhbControlModelTest, DerivationMatchesTheFullModelsParameters) {
  const EhbParams<double> p;
  const auto model = EhbControlModel<double>::from_plant(p);
  ASSERT_TRUE(model.status());
  EXPECT_NEAR(model.params().load_torque_per_pa, 0.002 * 3.8777e-4 / (2 * M_PI * 0.9), 1e-15);
  // Pressure starts where the pads bite: 0.8 mm of port + 1.8 mm of pad clearance.
  EXPECT_NEAR(model.params().idle_angle, 2.6e-3 / (0.002 / (2 * M_PI)), 1e-3);
  EXPECT_NEAR(model.params().back_drive_torque_per_pa, 0.002 * 3.8777e-4 * 0.8889 / (2 * M_PI),
              1e-15);
  // Hand value of the derivative: θ past idle, ω = 100, p = 5 MPa, T_m = 1.5, T_f = 0.15.
  EhbControlModel<double>::Vector x(20.0, 100.0, 5e6);
  const auto dx = model.derivative(x, 1.5, 0.15);
  EXPECT_DOUBLE_EQ(dx(0), 100.0);
  EXPECT_NEAR(dx(1), (1.5 - 0.15 - model.params().load_torque_per_pa * 5e6 - 1e-4 * 100) / 1.8e-4,
              1e-9);
  EXPECT_NEAR(dx(2), p.hydraulic_gain() * 100.0, 1e-6);
}

TEST(EhbControlModelTest, TracksTheFullPlantUnderARandomTorqueSequence) {
  // Paper A §5.1 drives the rig with a limited random motor current and compares the
  // measured pressure with the model's; here the full plant stands in for the rig and
  // the model gets the same torque and the plant's friction torque.
  const EhbPlant<double> plant;
  const auto model = EhbControlModel<double>::from_plant(plant.params());
  auto s = plant.initial_state();
  auto x = model.initial_state();
  ehctl::Random random(11);
  double torque = 1.0, worst = 0.0, peak = 0.0;
  for (int k = 0; k < 1500; ++k) {
    if (k % 50 == 0) torque = 0.6 + 1.2 * random.uniform();  // 0.6..1.8 N·m, 50 ms holds
    plant.step(s, EhbInput<double>{torque}, 1e-3);
    model.step(x, torque, s.friction_torque, 1e-3);
    if (s.master_pressure > 1e6) {
      worst = std::max(worst, std::abs(x(2) - s.master_pressure));
      peak = std::max(peak, s.master_pressure);
    }
  }
  ASSERT_GT(peak, 8e6);
  // Quasi-static hydraulics: the model misses the line lag (p_m leads p_w by ~1 ms),
  // the chamber's changing volume, the piston's return spring (30–70 N, ≈0.15 MPa of
  // load) and the low-pressure chamber's vent flow when the piston retracts; within
  // 4.5 % of the pressure range over 1.5 s.
  EXPECT_LT(worst / peak, 0.045);
}

}  // namespace
