// The DC-motor servo's plant and controller nodes over memq:// (in-process LCM, nothing
// on the network): a lockstep run equal to `ehctl sim dcm-step --scalar float`, the
// fail-safe (0 V) on a silent controller and its end, and corrupted samples never
// reaching the voltage command.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "dcm_controller_node.hpp"
#include "dcm_plant_node.hpp"
#include "pump.hpp"
#include "rt_util.hpp"

namespace ehctl::bridge {
namespace {

using ehctl_lcm::lcmt_dcm_command;
using ehctl_lcm::lcmt_dcm_sensors;

sim::DcmScenarioOptions step(bool compensation) {
  sim::DcmScenarioOptions o;
  o.seed = 5;
  o.scalar = sim::Scalar::kFloat;
  o.controller.friction_compensation = compensation;
  return o;
}

using test::pump;

TEST(DcmLockstep, BothNodesOverMemqEqualTheOfflineSimulation) {
  for (const bool compensation : {true, false}) {
    Lcm lcm("memq://");
    DcmPlantNodeOptions po;
    po.scenario = step(compensation);
    po.wait_controller_s = 0;
    DcmPlantNode plant(lcm, po);
    DcmControllerNode controller(lcm, po.scenario);
    std::string error;
    ASSERT_TRUE(plant.run(error)) << error;
    const auto offline = sim::run_dcm_scenario(po.scenario).metrics;
    const auto hil = plant.metrics();
    EXPECT_EQ(plant.stats().ticks, 2501);
    EXPECT_EQ(plant.stats().deadline_misses, 0);
    EXPECT_EQ(hil.rmse_rad, offline.rmse_rad);
    EXPECT_EQ(hil.rmse_total_rad, offline.rmse_total_rad);
    EXPECT_EQ(hil.max_abs_error_rad, offline.max_abs_error_rad);
    EXPECT_EQ(hil.time_to_target_s, offline.time_to_target_s);
    EXPECT_EQ(hil.overshoot_rad, offline.overshoot_rad);
    EXPECT_EQ(hil.steady_state_error_rad, offline.steady_state_error_rad);
  }
}

TEST(DcmPlantNode, SilentControllerGivesZeroVoltsAndTheNextCommandResumes) {
  Lcm lcm("memq://");
  DcmPlantNodeOptions po;
  po.scenario = step(true);
  po.watchdog_ticks = 5;
  DcmPlantNode plant(lcm, po);
  const auto answer = [&](std::int64_t k, double u) {
    test::answer(lcm, kDcmCommandChannel, k, &lcmt_dcm_command::voltage_v, u);
  };
  // held 3 V, then 0 V; 30 V is beyond the 24 V supply and refused; -2 V resumes
  test::expect_watchdog_cycle(
      plant, po.watchdog_ticks, answer, [&] { return plant.applied_voltage(); }, 3.0, 0.0, 30.0,
      -2.0);
}

TEST(DcmControllerNode, CorruptedSampleGivesZeroVoltsAndAFaultAndIsCounted) {
  Lcm lcm("memq://");
  DcmControllerNode node(lcm, step(true));
  test::Recorded<lcmt_dcm_command> recorded(lcm, kDcmCommandChannel);
  const auto& commands = recorded.messages;
  test::NumberedSender<lcmt_dcm_sensors> sender(lcm, kDcmSensorsChannel);
  const auto& bad = sender.refused;
  const auto send = [&](const lcmt_dcm_sensors& m, bool is_bad) { sender.send(m, is_bad); };
  lcmt_dcm_sensors good{};
  good.position_reference_rad = 1.0;
  good.encoder_counts = 100;
  good.current_a = 0.2;
  sender.send_non_finite_fields(
      good, {&lcmt_dcm_sensors::position_reference_rad, &lcmt_dcm_sensors::current_a});
  auto far = good;
  far.current_a = 500;  // beyond the sensor's ±12 A
  send(far, true);
  far = good;
  far.encoder_counts = std::int64_t(1) << 50;  // not a word the encoder makes
  send(far, true);
  send(good, false);
  pump(lcm);
  ASSERT_EQ(commands.size(), bad.size());
  for (std::size_t i = 0; i < commands.size(); ++i) {
    const auto& c = commands[i];
    EXPECT_EQ(c.seq, std::int64_t(i));
    EXPECT_TRUE(std::isfinite(c.voltage_v)) << i;
    EXPECT_LE(std::abs(c.voltage_v), 24.0) << i;
    EXPECT_EQ(bool(c.fault), bool(bad[i])) << i;
    if (bad[i]) {
      EXPECT_EQ(c.voltage_v, 0.0) << i;
    }
  }
  EXPECT_EQ(node.fault_count(), 8);
  EXPECT_GT(commands.back().voltage_v, 0.0);  // the good samples still drive the motor
}

}  // namespace
}  // namespace ehctl::bridge
