// The EHS plant and controller nodes over memq:// (in-process LCM, nothing on the
// network): a lockstep run equal to `ehctl sim ehs-* --scalar float`, the fail-safe
// (valve centre) on a silent controller and its end, and non-finite samples never
// reaching the valve command.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "ehs_controller_node.hpp"
#include "ehs_plant_node.hpp"
#include "pump.hpp"
#include "rt_util.hpp"

namespace ehctl::bridge {
namespace {

using ehctl_lcm::lcmt_ehs_command;
using ehctl_lcm::lcmt_ehs_sensors;

sim::EhsScenarioOptions sine(control::EhsControllerType type,
                             control::EhsFrictionCompensation compensation) {
  sim::EhsScenarioOptions o;
  o.scenario = "ehs-sine";
  o.seed = 4;
  o.scalar = sim::Scalar::kFloat;
  o.duration_s = 6;  // one period (one maximum): shorter than the scenario, the same code
  o.controller.type = type;
  o.controller.compensation = compensation;
  return o;
}

using test::pump;

TEST(EhsLockstep, BothNodesOverMemqEqualTheOfflineSimulation) {
  for (const auto type : {control::EhsControllerType::kPid, control::EhsControllerType::kFuzzy,
                          control::EhsControllerType::kSlidingMode}) {
    Lcm lcm("memq://");
    EhsPlantNodeOptions po;
    po.scenario = sine(type, control::EhsFrictionCompensation::kDynamic);
    po.wait_controller_s = 0;
    EhsPlantNode plant(lcm, po);
    EhsControllerNode controller(lcm, po.scenario);
    std::string error;
    ASSERT_TRUE(plant.run(error)) << error;
    const auto offline = sim::run_ehs_scenario(po.scenario).metrics;
    const auto& hil = plant.metrics();
    EXPECT_EQ(plant.stats().ticks, 6001);
    EXPECT_EQ(plant.stats().deadline_misses, 0);
    EXPECT_EQ(hil.rmse_n, offline.rmse_n);
    EXPECT_EQ(hil.error_at_max_force_n, offline.error_at_max_force_n);
    EXPECT_EQ(hil.max_abs_error_n, offline.max_abs_error_n);
  }
}

TEST(EhsPlantNode, SilentControllerCentresTheValveAndTheNextCommandResumes) {
  Lcm lcm("memq://");
  EhsPlantNodeOptions po;
  po.scenario = sine(control::EhsControllerType::kPid, control::EhsFrictionCompensation::kSteady);
  po.watchdog_ticks = 5;
  EhsPlantNode plant(lcm, po);
  const auto answer = [&](std::int64_t k, double u) {
    test::answer(lcm, kEhsCommandChannel, k, &lcmt_ehs_command::valve_command, u);
  };
  // held 0.3, then centred; NaN is not a valid command; -0.2 resumes
  test::expect_watchdog_cycle(
      plant, po.watchdog_ticks, answer, [&] { return plant.applied_valve_command(); }, 0.3, 0.0,
      std::numeric_limits<double>::quiet_NaN(), -0.2);
}

TEST(EhsControllerNode, NonFiniteSampleGivesValveCentreAndAFaultAndIsCounted) {
  Lcm lcm("memq://");
  const auto options =
      sine(control::EhsControllerType::kFuzzy, control::EhsFrictionCompensation::kDynamic);
  EhsControllerNode node(lcm, options);
  test::Recorded<lcmt_ehs_command> recorded(lcm, kEhsCommandChannel);
  const auto& commands = recorded.messages;
  test::NumberedSender<lcmt_ehs_sensors> sender(lcm, kEhsSensorsChannel);
  const auto& bad = sender.refused;
  const auto send = [&](const lcmt_ehs_sensors& m, bool is_bad) { sender.send(m, is_bad); };
  lcmt_ehs_sensors good{};
  good.force_command_n = 2000;
  good.p1_pa = 6e6;
  good.p2_pa = 3e6;
  good.supply_pressure_pa = 10e6;
  good.encoder_counts = 120;
  good.load_cell_n = 1900;
  sender.send_non_finite_fields(
      good, {&lcmt_ehs_sensors::force_command_n, &lcmt_ehs_sensors::force_command_rate_n_s,
             &lcmt_ehs_sensors::p1_pa, &lcmt_ehs_sensors::p2_pa,
             &lcmt_ehs_sensors::supply_pressure_pa, &lcmt_ehs_sensors::load_cell_n});
  auto far = good;
  far.p1_pa = 1e12;  // beyond the transducer's range
  send(far, true);
  send(good, false);
  pump(lcm);
  ASSERT_EQ(commands.size(), bad.size());
  for (std::size_t i = 0; i < commands.size(); ++i) {
    const auto& c = commands[i];
    EXPECT_EQ(c.seq, std::int64_t(i));
    EXPECT_TRUE(std::isfinite(c.valve_command)) << i;
    EXPECT_LE(std::abs(c.valve_command), 1.0) << i;
    EXPECT_TRUE(std::isfinite(c.friction_estimate_n)) << i;
    EXPECT_EQ(bool(c.fault), bool(bad[i])) << i;
    if (bad[i]) {
      EXPECT_EQ(c.valve_command, 0.0) << i;
    }
  }
  EXPECT_EQ(node.fault_count(), 19);
  EXPECT_NE(commands.back().valve_command, 0.0);  // the good samples still drive the valve

  // stale, duplicate and garbage samples: counted, not answered
  auto old = good;
  old.seq = 3;
  test::publish(lcm, kEhsSensorsChannel, old);
  old.seq = sender.next_seq - 1;
  test::publish(lcm, kEhsSensorsChannel, old);
  const char junk[] = "garbage";
  lcm.publish(kEhsSensorsChannel, junk, sizeof junk);
  pump(lcm);
  EXPECT_EQ(commands.size(), bad.size());
  EXPECT_EQ(node.rejected().stale, 1);
  EXPECT_EQ(node.rejected().duplicate, 1);
  EXPECT_EQ(node.rejected().garbage, 1);
}

}  // namespace
}  // namespace ehctl::bridge
