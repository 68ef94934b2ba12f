// The EHB's fail-safe supervisor: each kind of unhealthy command (missing, non-finite
// or out of range, fault flag) puts the plant into backup on the 5th bad tick in a
// row, hand-counted; what it applies meanwhile; recovery; and its effect on the
// plant's valves (the NO valve opens, the NC valve closes, the motor gets nothing).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ehctl/plant/ehb_failsafe.hpp"
#include "ehctl/plant/ehb_plant.hpp"
#include "malloc_counter.hpp"

namespace {

using ehctl::plant::EhbCommandHealth;
using ehctl::plant::EhbFailSafe;
using ehctl::plant::EhbFailSafeParams;
using ehctl::plant::EhbMode;

template <typename T>
class EhbFailSafeTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(EhbFailSafeTest, Scalars);

TYPED_TEST(EhbFailSafeTest, ClassifiesEachKindOfCommand) {
  using T = TypeParam;
  using F = EhbFailSafe<T>;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  const T inf = std::numeric_limits<T>::infinity();
  EXPECT_EQ(F::classify(true, T(1.5), false, T(3)), EhbCommandHealth::kHealthy);
  EXPECT_EQ(F::classify(true, T(-3), false, T(3)), EhbCommandHealth::kHealthy);
  EXPECT_EQ(F::classify(false, T(1.5), false, T(3)), EhbCommandHealth::kMissing);
  EXPECT_EQ(F::classify(true, nan, false, T(3)), EhbCommandHealth::kUnusable);
  EXPECT_EQ(F::classify(true, inf, false, T(3)), EhbCommandHealth::kUnusable);
  EXPECT_EQ(F::classify(true, T(3.1), false, T(3)), EhbCommandHealth::kUnusable);
  EXPECT_EQ(F::classify(true, nan, true, T(3)), EhbCommandHealth::kUnusable);
  EXPECT_EQ(F::classify(true, T(0), true, T(3)), EhbCommandHealth::kFaultFlag);
}

// Tick by tick, counted by hand: 3 healthy ticks at 1.0, 1.5, 2.0 N·m, then the bad
// kind from tick 4 on. Bad ticks 1..4 (ticks 4..7) hold 2.0 N·m (or give 0 for a flagged
// command), the 5th (tick 8) is backup with 0, and it stays there.
template <typename T>
void expect_backup_on_fifth_bad_tick(EhbCommandHealth bad, T held) {
  const EhbFailSafe<T> supervisor;
  auto s = supervisor.initial_state();
  const T good[] = {T(1.0), T(1.5), T(2.0)};
  for (T torque : good) {
    const auto out = supervisor.step(s, EhbCommandHealth::kHealthy, torque);
    EXPECT_EQ(out.motor_torque, torque);
    EXPECT_FALSE(out.backup);
    EXPECT_FALSE(out.changed);
  }
  for (int i = 1; i <= 4; ++i) {
    const auto out = supervisor.step(s, bad, T(0.7));
    EXPECT_FALSE(out.backup) << i;
    EXPECT_FALSE(out.changed) << i;
    EXPECT_EQ(out.motor_torque, held) << i;
  }
  auto out = supervisor.step(s, bad, T(0.7));
  EXPECT_TRUE(out.backup);
  EXPECT_TRUE(out.changed);
  EXPECT_EQ(out.motor_torque, T(0));
  EXPECT_EQ(s.watchdog.trips(), 1);
  for (int i = 0; i < 100; ++i) {
    out = supervisor.step(s, bad, T(0.7));
    EXPECT_TRUE(out.backup);
    EXPECT_FALSE(out.changed);
    EXPECT_EQ(out.motor_torque, T(0));
  }
}

TYPED_TEST(EhbFailSafeTest, MissingCommandsHoldTheLastTorqueThenBackup) {
  expect_backup_on_fifth_bad_tick<TypeParam>(EhbCommandHealth::kMissing, TypeParam(2.0));
}

TYPED_TEST(EhbFailSafeTest, NonFiniteCommandsHoldTheLastTorqueThenBackup) {
  expect_backup_on_fifth_bad_tick<TypeParam>(EhbCommandHealth::kUnusable, TypeParam(2.0));
}

TYPED_TEST(EhbFailSafeTest, FlaggedCommandsGiveNoTorqueThenBackup) {
  expect_backup_on_fifth_bad_tick<TypeParam>(EhbCommandHealth::kFaultFlag, TypeParam(0));
}

// Only consecutive bad ticks count: 4 bad, 1 good, 4 bad never trips.
TYPED_TEST(EhbFailSafeTest, AGoodCommandRestartsTheCount) {
  using T = TypeParam;
  const EhbFailSafe<T> supervisor;
  auto s = supervisor.initial_state();
  for (int round = 0; round < 10; ++round) {
    for (int i = 0; i < 4; ++i)
      EXPECT_FALSE(supervisor.step(s, EhbCommandHealth::kFaultFlag, T(0)).backup);
    EXPECT_FALSE(supervisor.step(s, EhbCommandHealth::kHealthy, T(1)).backup);
  }
  EXPECT_EQ(s.watchdog.trips(), 0);
}

TYPED_TEST(EhbFailSafeTest, AHealthyCommandEndsBackup) {
  using T = TypeParam;
  const EhbFailSafe<T> supervisor(EhbFailSafeParams{2});
  auto s = supervisor.initial_state();
  supervisor.step(s, EhbCommandHealth::kMissing, T(0));
  EXPECT_TRUE(supervisor.step(s, EhbCommandHealth::kMissing, T(0)).backup);
  const auto out = supervisor.step(s, EhbCommandHealth::kHealthy, T(0.25));
  EXPECT_FALSE(out.backup);
  EXPECT_TRUE(out.changed);
  EXPECT_EQ(out.motor_torque, T(0.25));
}

TYPED_TEST(EhbFailSafeTest, InvalidLimitBacksUpAtOnce) {
  using T = TypeParam;
  const EhbFailSafe<T> supervisor(EhbFailSafeParams{0});
  EXPECT_FALSE(supervisor.status());
  EXPECT_STREQ(supervisor.status().field(), "limit_ticks");
  auto s = supervisor.initial_state();
  EXPECT_TRUE(supervisor.step(s, EhbCommandHealth::kMissing, T(0)).backup);
}

// On the plant: the supervisor's backup commands the valves' unpowered state (NO open,
// NC and vent shut) and the motor torque it hands over is 0; a healthy command
// returns the plant to its working mode (brake-by-wire: NO shut, NC open).
TEST(EhbFailSafePlant, BackupOpensTheNoValveAndClosesTheNcValve) {
  const ehctl::plant::EhbPlant<double> plant;
  auto ps = plant.initial_state();
  plant.set_mode(ps, EhbMode::kBrakeByWire);
  plant.settle_valves(ps);
  ASSERT_FALSE(ps.valves.no_open);
  ASSERT_TRUE(ps.valves.nc_open);

  const EhbFailSafe<double> supervisor;
  auto s = supervisor.initial_state();
  ehctl::plant::EhbInput<double> in;
  ehctl::test::AllocationCounter counter;
  for (int k = 0; k < 5; ++k) {
    const auto out = supervisor.step(s, EhbCommandHealth::kUnusable, 0.0);
    supervisor.apply(plant, ps, out, EhbMode::kBrakeByWire);
    in.motor_torque = out.motor_torque;
    plant.step(ps, in, 1e-3);
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(ps.mode, EhbMode::kBackup);
  EXPECT_TRUE(ps.valves.no_open);
  EXPECT_FALSE(ps.valves.nc_open);
  EXPECT_FALSE(ps.valves.vent_open);
  EXPECT_EQ(ps.motor_torque, 0.0);

  const auto out = supervisor.step(s, EhbCommandHealth::kHealthy, 0.1);
  supervisor.apply(plant, ps, out, EhbMode::kBrakeByWire);
  EXPECT_EQ(ps.mode, EhbMode::kBrakeByWire);
  EXPECT_FALSE(ps.valves.no_open);
  EXPECT_TRUE(ps.valves.nc_open);
}

}  // namespace
