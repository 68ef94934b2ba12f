// The node loops allocate nothing per tick: 10,000 lockstep ticks of each plant with
// its controller, both on an in-process fake bus (no LCM, no network), authenticated,
// with the heap counted over the whole run.
#include <gtest/gtest.h>

#include <string>
#include <tuple>

#include "../../test/support/malloc_counter.hpp"
#include "controller_node.hpp"
#include "dcm_controller_node.hpp"
#include "dcm_plant_node.hpp"
#include "ehs_controller_node.hpp"
#include "ehs_plant_node.hpp"
#include "fake_bus.hpp"
#include "plant_node.hpp"
#include "test_auth.hpp"

namespace ehctl::bridge {
namespace {

using test::test_auth;

// Runs `plant` against `controller` for its ticks; returns the allocations counted.
std::size_t allocations_of_run(PlantLoop& plant, ControllerLoop& controller) {
  controller.publish_status();  // the heartbeat the plant waits for
  std::string error;
  std::size_t count = 0;
  bool ok = false;
  {
    ehctl::test::AllocationCounter counter;
    ok = plant.run(error);
    count = counter.count();
  }
  EXPECT_TRUE(ok) << error;
  return count;
}

// The counter sees an allocation of the kind this test is about: a std::string of a
// channel name (longer than the small-string buffer), as each publish made before.
TEST(AllocationFreeLoops, CounterSeesAChannelNameString) {
  std::size_t count = 0;
  {
    ehctl::test::AllocationCounter counter;
    const std::string channel(kEhsPlantStatusChannel);
    count = counter.count();
    EXPECT_FALSE(channel.empty());
  }
  EXPECT_GE(count, 1u);
}

TEST(AllocationFreeLoops, EhbPlantAndControllerLoops10000Ticks) {
  test::FakeBus bus;
  PlantNodeOptions o;
  o.scenario.scenario = "ehb-rect";
  o.scenario.scalar = sim::Scalar::kFloat;
  o.duration_s = 10;
  o.wait_controller_s = 1;
  o.auth = test_auth();
  ControllerNode controller(bus, o.scenario, o.auth);
  PlantNode plant(bus, o);
  EXPECT_EQ(allocations_of_run(plant, controller), 0u);
  EXPECT_EQ(plant.stats().ticks, 10000);
  EXPECT_EQ(plant.stats().commands_applied, 10000);
  EXPECT_EQ(plant.stats().rejected.total(), 0);
  EXPECT_EQ(controller.commands_sent(), 10000);
  EXPECT_EQ(bus.dropped(), 0);
}

TEST(AllocationFreeLoops, EhsPlantAndControllerLoops10000Ticks) {
  test::FakeBus bus;
  EhsPlantNodeOptions o;
  o.scenario.scenario = "ehs-square";
  o.scenario.scalar = sim::Scalar::kFloat;
  o.duration_s = 9.999;  // t = 0 … 9.999 s: 10,000 samples
  o.wait_controller_s = 1;
  o.auth = test_auth();
  EhsControllerNode controller(bus, o.scenario, o.auth);
  EhsPlantNode plant(bus, o);
  EXPECT_EQ(allocations_of_run(plant, controller), 0u);
  EXPECT_EQ(plant.stats().ticks, 10000);
  EXPECT_EQ(plant.stats().commands_applied, 10000);
  EXPECT_EQ(plant.stats().rejected.total(), 0);
  EXPECT_EQ(bus.dropped(), 0);
}

TEST(AllocationFreeLoops, DcmPlantAndControllerLoops10000Ticks) {
  test::FakeBus bus;
  DcmPlantNodeOptions o;
  o.scenario.scalar = sim::Scalar::kFloat;
  o.duration_s = 9.999;  // t = 0 … 9.999 s: 10,000 samples (the 2.5 s scenario repeated)
  o.wait_controller_s = 1;
  o.auth = test_auth();
  DcmControllerNode controller(bus, o.scenario, o.auth);
  DcmPlantNode plant(bus, o);
  EXPECT_EQ(allocations_of_run(plant, controller), 0u);
  EXPECT_EQ(plant.stats().ticks, 10000);
  EXPECT_EQ(plant.stats().commands_applied, 10000);
  EXPECT_EQ(plant.stats().rejected.total(), 0);
  EXPECT_EQ(bus.dropped(), 0);
}

// Lockstep over a lossy bus: a lost command and a lost sample each cost one resend of
// the sample (after kLockstepResendNs), not the tick; the metrics are those of the
// loss-free run.
TEST(LockstepResend, ALostCommandOrSampleIsSentAgainAndTheResultIsUnchanged) {
  const auto run = [](const char* lose_channel, int nth) {
    test::FakeBus bus;
    PlantNodeOptions o;
    o.scenario.scenario = "ehb-rect";
    o.scenario.scalar = sim::Scalar::kFloat;
    o.wait_controller_s = 1;
    o.auth = test_auth();
    if (lose_channel != nullptr) bus.lose(lose_channel, nth);
    ControllerNode controller(bus, o.scenario, o.auth);
    PlantNode plant(bus, o);
    controller.publish_status();
    std::string error;
    EXPECT_TRUE(plant.run(error)) << error;
    EXPECT_EQ(plant.stats().deadline_misses, 0);
    EXPECT_EQ(bus.lost(), lose_channel != nullptr ? 1 : 0);
    EXPECT_EQ(plant.stats().rejected.total(), 0);
    return std::make_tuple(plant.metrics().rmse_total_mpa, plant.stats().samples_resent,
                           controller.commands_resent());
  };
  const auto [rmse, resent, answered_again] = run(nullptr, 0);
  EXPECT_EQ(resent, 0);
  EXPECT_EQ(answered_again, 0);
  const auto lost_command = run(kEhbCommandChannel, 300);
  EXPECT_EQ(std::get<0>(lost_command), rmse);
  EXPECT_EQ(std::get<1>(lost_command), 1);
  EXPECT_EQ(std::get<2>(lost_command), 1);  // the controller answered the repeat
  const auto lost_sample = run(kEhbSensorsChannel, 300);
  EXPECT_EQ(std::get<0>(lost_sample), rmse);
  EXPECT_EQ(std::get<1>(lost_sample), 1);
  EXPECT_EQ(std::get<2>(lost_sample), 0);  // the controller saw it first time then
}

}  // namespace
}  // namespace ehctl::bridge
