// Both nodes over memq:// (in-process LCM, nothing on the network): decoding,
// rejection counting, the safe command, and a lockstep run equal to `ehctl sim`.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "controller_node.hpp"
#include "plant_node.hpp"
#include "pump.hpp"
#include "rt_util.hpp"
#include "test_auth.hpp"

namespace ehctl::bridge {
namespace {

using ehctl_lcm::lcmt_ehb_command;
using ehctl_lcm::lcmt_ehb_plant_status;
using ehctl_lcm::lcmt_ehb_sensors;

sim::EhbScenarioOptions rect() {
  sim::EhbScenarioOptions o;
  o.scenario = "ehb-rect";
  o.seed = 3;
  o.scalar = sim::Scalar::kFloat;
  return o;
}

using test::publish;
using test::pump;

lcmt_ehb_sensors sample(std::int64_t seq, double pressure = 1e6) {
  lcmt_ehb_sensors m{};
  m.utime = seq * 1000;
  m.seq = seq;
  m.request_source = 0;
  m.pressure_request_pa = 2e6;
  m.master_pressure_pa = pressure;
  m.encoder_counts = 100;
  m.circuit_count = 2;
  return m;
}

struct CommandSink {
  test::Recorded<lcmt_ehb_command> recorded;
  std::vector<lcmt_ehb_command>& commands = recorded.messages;
  explicit CommandSink(LcmInterface& lcm) : recorded(lcm, kEhbCommandChannel) {}
};

TEST(ControllerNode, AnswersEachSampleEchoingSeqAndCountsRejects) {
  Lcm lcm("memq://");
  ControllerNode node(lcm, rect());
  CommandSink sink(lcm);
  publish(lcm, kEhbSensorsChannel, sample(10));
  pump(lcm);
  ASSERT_EQ(sink.commands.size(), 1u);
  EXPECT_EQ(sink.commands[0].seq, 10);
  EXPECT_EQ(sink.commands[0].utime, 10000);
  EXPECT_FALSE(sink.commands[0].fault);

  publish(lcm, kEhbSensorsChannel, sample(10));  // duplicate
  publish(lcm, kEhbSensorsChannel, sample(4));   // out of order
  const char garbage[] = "not an lcm message at all";
  lcm.publish(kEhbSensorsChannel, garbage, sizeof garbage);
  std::vector<std::uint8_t> buf;
  const auto good = sample(11);
  buf.resize(static_cast<std::size_t>(good.getEncodedSize()));
  good.encode(buf.data(), 0, static_cast<int>(buf.size()));
  lcm.publish(kEhbSensorsChannel, buf.data(), static_cast<int>(buf.size()) - 3);  // truncated
  publish(lcm, kEhbSensorsChannel, lcmt_ehb_plant_status{});  // foreign fingerprint
  pump(lcm);
  EXPECT_EQ(sink.commands.size(), 1u);
  EXPECT_EQ(node.rejected().duplicate, 1);
  EXPECT_EQ(node.rejected().stale, 1);
  EXPECT_EQ(node.rejected().garbage, 3);

  publish(lcm, kEhbSensorsChannel, sample(11));
  pump(lcm);
  ASSERT_EQ(sink.commands.size(), 2u);
  EXPECT_EQ(sink.commands[1].seq, 11);
}

// The DSP's view of the DAQ: seq 0, 1, 4, 5 arrive (2 and 3 never do); rejected
// samples are neither gaps nor intervals.
TEST(ControllerNode, CountsSamplesThatNeverArrivedAndTheirArrivalIntervals) {
  Lcm lcm("memq://");
  ControllerNode node(lcm, rect());
  for (std::int64_t seq : {0, 1, 1, 4, 3, 5}) {
    publish(lcm, kEhbSensorsChannel, sample(seq));
    pump(lcm);
  }
  EXPECT_EQ(node.commands_sent(), 4);
  EXPECT_EQ(node.missed_samples(), 2);
  ASSERT_EQ(node.sample_intervals_ns().size(), 3u);
  for (double gap : node.sample_intervals_ns()) EXPECT_GE(gap, 0.0);
}

// A plant restarted under a running controller counts from 0 again: after kResyncRun
// samples in a row the controller answers it; an injected far-future seq on the way is
// refused and does not lock the stream out.
TEST(ControllerNode, FollowsARestartedPlantAndRefusesAnInjectedJump) {
  Lcm lcm("memq://");
  ControllerNode node(lcm, rect());
  CommandSink sink(lcm);
  for (std::int64_t seq = 0; seq < 50; ++seq) publish(lcm, kEhbSensorsChannel, sample(seq));
  publish(lcm, kEhbSensorsChannel, sample(1000000000));  // injected
  publish(lcm, kEhbSensorsChannel, sample(50));
  pump(lcm);
  ASSERT_EQ(sink.commands.size(), 51u);
  EXPECT_EQ(sink.commands.back().seq, 50);
  for (std::int64_t seq = 0; seq < 30; ++seq) publish(lcm, kEhbSensorsChannel, sample(seq));
  pump(lcm);
  const auto resync = std::size_t(IncreasingSequence::kResyncRun - 1);
  ASSERT_EQ(sink.commands.size(), 51u + 30u - resync);
  EXPECT_EQ(sink.commands[51].seq, std::int64_t(resync));
  EXPECT_EQ(node.missed_samples(), 0);
}

TEST(ControllerNode, NonFiniteOrOutOfRangeSampleGivesTheSafeCommandAndAFault) {
  Lcm lcm("memq://");
  ControllerNode node(lcm, rect());
  CommandSink sink(lcm);
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity(), -1e9, 1e12};
  std::int64_t seq = 0;
  publish(lcm, kEhbSensorsChannel, sample(seq++));
  for (double p : bad) {
    publish(lcm, kEhbSensorsChannel, sample(seq++, p));
    publish(lcm, kEhbSensorsChannel, sample(seq++));
  }
  pump(lcm);
  ASSERT_EQ(sink.commands.size(), 9u);
  for (std::size_t i = 0; i < sink.commands.size(); ++i) {
    const auto& c = sink.commands[i];
    EXPECT_TRUE(std::isfinite(c.motor_torque_nm)) << i;
    EXPECT_TRUE(std::isfinite(c.pressure_desired_pa)) << i;
    EXPECT_EQ(c.fault, i % 2 == 1) << i;
    if (c.fault) {
      EXPECT_EQ(c.motor_torque_nm, 0.0);
    }
  }
  EXPECT_EQ(node.fault_count(), 4);
}

TEST(PlantNode, RejectsStaleDuplicateFutureAndGarbageCommands) {
  Lcm lcm("memq://");
  PlantNodeOptions po;
  po.scenario = rect();
  PlantNode plant(lcm, po);
  plant.publish_sample(0);
  lcmt_ehb_command c{};
  c.seq = 0;
  c.utime = 0;
  c.motor_torque_nm = 0.1;
  publish(lcm, kEhbCommandChannel, c);
  publish(lcm, kEhbCommandChannel, c);  // duplicate
  auto future = c;
  future.seq = 5;
  publish(lcm, kEhbCommandChannel, future);
  auto nan = c;
  nan.motor_torque_nm = std::numeric_limits<double>::quiet_NaN();
  pump(lcm);
  EXPECT_TRUE(plant.slot().received());
  plant.finish_tick(0);
  plant.publish_sample(1);
  publish(lcm, kEhbCommandChannel, c);  // now stale
  nan.seq = 1;
  nan.utime = 1000;
  publish(lcm, kEhbCommandChannel, nan);  // non-finite: invalid, not applied
  const char junk[3] = {1, 2, 3};
  lcm.publish(kEhbCommandChannel, junk, 3);
  pump(lcm);
  EXPECT_FALSE(plant.slot().received());
  const auto& r = plant.stats().rejected;
  EXPECT_EQ(r.duplicate, 1);
  EXPECT_EQ(r.out_of_order, 1);
  EXPECT_EQ(r.stale, 1);
  EXPECT_EQ(r.invalid, 1);
  EXPECT_EQ(r.garbage, 1);
}

// realtime: the echo of tick k handled after tick k's deadline is a miss and stale; the
// plant holds the last command and applies none.
TEST(PlantNode, CommandHandledAfterItsDeadlineIsAMissNotApplied) {
  Lcm lcm("memq://");
  PlantNodeOptions po;
  po.scenario = rect();
  PlantNode plant(lcm, po);
  lcmt_ehb_command c{};
  c.motor_torque_nm = 0.1;
  plant.set_deadline_ns(monotonic_ns() + 1000000000);  // 1 s ahead: in time
  plant.publish_sample(0);
  publish(lcm, kEhbCommandChannel, c);
  pump(lcm);
  EXPECT_TRUE(plant.slot().received());
  plant.finish_tick(0);
  plant.set_deadline_ns(monotonic_ns() - 1);  // already past
  plant.publish_sample(1);
  c.seq = 1;
  c.utime = 1000;
  publish(lcm, kEhbCommandChannel, c);
  pump(lcm);
  EXPECT_FALSE(plant.slot().received());
  plant.finish_tick(1);
  EXPECT_EQ(plant.stats().deadline_misses, 1);
  EXPECT_EQ(plant.stats().commands_applied, 1);
  EXPECT_EQ(plant.stats().rejected.stale, 1);
  EXPECT_EQ(plant.stats().rtt_us.size(), 1u);  // the late one has no round trip
}

// realtime with the run's key: on time means *sent* by the deadline (the command's
// authenticated freshness value). Sent before it but handled after it (the plant was
// held up) is applied; sent after it is stale and a miss.
TEST(PlantNode, AuthenticatedCommandSentByItsDeadlineIsAppliedEvenIfHandledLater) {
  Lcm lcm("memq://");
  PlantNodeOptions po;
  po.scenario = rect();
  po.auth = test::test_auth();
  po.mode = TimingMode::kRealtime;
  PlantNode plant(lcm, po);
  FreshnessSource controller_clock;
  std::vector<std::uint8_t> buf;
  lcmt_ehb_command c{};
  c.motor_torque_nm = 0.1;
  plant.set_deadline_ns(std::numeric_limits<std::int64_t>::max());
  plant.publish_sample(0);
  publish_signed(lcm, kEhbCommandChannel, c, po.auth, controller_clock, buf);
  plant.set_deadline_ns(monotonic_ns());  // after the send, before the plant handles it
  pump(lcm);
  EXPECT_TRUE(plant.slot().received());
  plant.finish_tick(0);
  plant.publish_sample(1);
  plant.set_deadline_ns(monotonic_ns() - 1);  // past before the controller sends
  c.seq = 1;
  c.utime = 1000;
  publish_signed(lcm, kEhbCommandChannel, c, po.auth, controller_clock, buf);
  pump(lcm);
  EXPECT_FALSE(plant.slot().received());
  plant.finish_tick(1);
  EXPECT_EQ(plant.stats().commands_applied, 1);
  EXPECT_EQ(plant.stats().deadline_misses, 1);
  EXPECT_EQ(plant.stats().rejected.stale, 1);
  ASSERT_EQ(plant.stats().missed_windows.size(), 1u);
  EXPECT_EQ(plant.stats().missed_windows[0][0], 1);
}

TEST(PlantNode, WatchdogFallsBackToBackupAndRecovers) {
  Lcm lcm("memq://");
  PlantNodeOptions po;
  po.scenario = rect();
  po.watchdog_ticks = 5;
  PlantNode plant(lcm, po);
  std::int64_t k = 0;
  for (; k < 5; ++k) {
    plant.publish_sample(k);
    plant.finish_tick(k);
    EXPECT_EQ(plant.mode(), k < 4 ? plant::EhbMode::kActive : plant::EhbMode::kBackup) << k;
  }
  plant.publish_sample(k);
  lcmt_ehb_command c{};
  c.seq = k;
  c.utime = k * 1000;
  publish(lcm, kEhbCommandChannel, c);
  pump(lcm);
  plant.finish_tick(k);
  EXPECT_EQ(plant.mode(), plant::EhbMode::kActive);
}

// Issue 11: commands that arrive but must not be applied trip the fail-safe as missing
// ones do. Before the supervisor, 50 zero-torque commands with fault = true kept the
// plant active and the watchdog never tripped.
void expect_backup_from_commands(const lcmt_ehb_command& bad, std::int64_t rejected_invalid) {
  Lcm lcm("memq://");
  PlantNodeOptions po;
  po.scenario = rect();
  po.watchdog_ticks = 5;
  PlantNode plant(lcm, po);
  for (std::int64_t k = 0; k < 50; ++k) {
    plant.publish_sample(k);
    lcmt_ehb_command c = bad;
    c.seq = k;
    c.utime = k * 1000;
    publish(lcm, kEhbCommandChannel, c);
    pump(lcm);
    plant.finish_tick(k);
    EXPECT_EQ(plant.mode(), k < 4 ? plant::EhbMode::kActive : plant::EhbMode::kBackup) << k;
  }
  EXPECT_EQ(plant.stats().rejected.invalid, rejected_invalid);
  // A healthy command ends it.
  plant.publish_sample(50);
  lcmt_ehb_command good{};
  good.seq = 50;
  good.utime = 50000;
  publish(lcm, kEhbCommandChannel, good);
  pump(lcm);
  plant.finish_tick(50);
  EXPECT_EQ(plant.mode(), plant::EhbMode::kActive);
  EXPECT_EQ(plant.watchdog().trips(), 1);
}

TEST(PlantNode, FaultFlaggedCommandsPutThePlantIntoBackupWithin5Ticks) {
  lcmt_ehb_command c{};
  c.motor_torque_nm = 0.0;
  c.fault = true;
  expect_backup_from_commands(c, 0);  // accepted, then refused by the supervisor
}

TEST(PlantNode, NonFiniteCommandsPutThePlantIntoBackupWithin5Ticks) {
  lcmt_ehb_command c{};
  c.motor_torque_nm = std::numeric_limits<double>::quiet_NaN();
  expect_backup_from_commands(c, 50);
}

// The plant scores only the ticks whose command it applied. A controller silent over
// the whole end of a hold leaves that hold with no steady-state error: undefined
// (steady_scored false, `null` in the summary), not a NaN that the summary takes for a
// diverged run (fresh-clone CI: plant_node exit 1 beside a stalled Python client).
TEST(PlantNode, HoldWithNoAppliedTickAtItsEndHasNoSteadyStateErrorOnly) {
  // Plant and controller on two buses, joined by the test until the controller goes
  // silent (a node cannot unsubscribe).
  Lcm plant_bus("memq://"), controller_bus("memq://");
  bool linked = true;
  auto forward = [&linked](LcmInterface& from, LcmInterface& to, const char* channel) {
    from.subscribe(channel, [&linked, &to, channel](const void* d, int n) {
      if (linked) to.publish(channel, d, n);
    });
  };
  forward(plant_bus, controller_bus, kEhbSensorsChannel);
  forward(plant_bus, controller_bus, kEhbPlantStatusChannel);
  forward(controller_bus, plant_bus, kEhbCommandChannel);
  forward(controller_bus, plant_bus, kControllerStatusChannel);
  PlantNodeOptions po;
  po.scenario = rect();
  po.wait_controller_s = 0;
  PlantNode plant(plant_bus, po);
  ControllerNode controller(controller_bus, po.scenario);
  for (std::int64_t k = 0; k < 1500; ++k) {
    // The release hold is [1.1, 1.5) s; its last 20 % is [1.42, 1.5) s.
    if (k == 1400) linked = false;
    plant.publish_sample(k);
    pump(plant_bus);
    pump(controller_bus);
    pump(plant_bus);
    plant.finish_tick(k);
  }
  const auto& m = plant.metrics();
  EXPECT_EQ(plant.watchdog().trips(), 1);
  EXPECT_FALSE(m.steady_scored);
  EXPECT_TRUE(std::isnan(m.steady_state_error_mpa));
  EXPECT_TRUE(m.target_reached);
  EXPECT_TRUE(std::isfinite(m.time_to_target_s));
  EXPECT_TRUE(std::isfinite(m.rmse_mpa));
  EXPECT_TRUE(std::isfinite(m.overshoot_mpa));
}

TEST(Lockstep, BothNodesOverMemqEqualTheOfflineSimulation) {
  Lcm lcm("memq://");
  PlantNodeOptions po;
  po.scenario = rect();
  po.wait_controller_s = 0;
  PlantNode plant(lcm, po);
  ControllerNode controller(lcm, po.scenario);
  std::string error;
  ASSERT_TRUE(plant.run(error)) << error;
  const auto offline = sim::run_ehb_scenario(po.scenario).metrics;
  const auto& hil = plant.metrics();
  EXPECT_EQ(plant.stats().deadline_misses, 0);
  EXPECT_EQ(hil.rmse_mpa, offline.rmse_mpa);
  EXPECT_EQ(hil.rmse_total_mpa, offline.rmse_total_mpa);
  EXPECT_EQ(hil.max_abs_error_mpa, offline.max_abs_error_mpa);
  EXPECT_EQ(hil.time_to_target_s, offline.time_to_target_s);
  EXPECT_EQ(hil.rise_time_10_90_s, offline.rise_time_10_90_s);
  EXPECT_EQ(hil.overshoot_mpa, offline.overshoot_mpa);
  EXPECT_EQ(hil.steady_state_error_mpa, offline.steady_state_error_mpa);
}

}  // namespace
}  // namespace ehctl::bridge
