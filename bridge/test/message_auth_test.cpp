// Authenticated messages: the MAC against an independent HMAC-SHA-256 (Python's hmac),
// forged, replayed and out-of-range messages counted and dropped without moving a
// gate, and the key file's rules.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "controller_node.hpp"
#include "ehs_plant_node.hpp"
#include "errors.hpp"
#include "message_auth.hpp"
#include "plant_node.hpp"
#include "pump.hpp"

namespace ehctl::bridge {
namespace {

MessageAuth::Key counting_key(std::uint8_t offset = 0) {
  MessageAuth::Key key{};
  for (std::size_t i = 0; i < key.size(); ++i) key[i] = static_cast<std::uint8_t>(i + offset);
  return key;
}

using test::pump;

// HMAC-SHA-256(key = 00 01 … 1f, "ehctl message body") truncated to 16 bytes, from
// Python: hmac.new(bytes(range(32)), b"ehctl message body", hashlib.sha256).
TEST(MessageAuth, MacIsTruncatedHmacSha256OfEverythingBeforeIt) {
  const char body[] = "ehctl message body";
  std::vector<std::uint8_t> msg(body, body + std::strlen(body));
  msg.resize(msg.size() + MessageAuth::kMacBytes);
  const MessageAuth auth(counting_key());
  auth.sign(msg.data(), int(msg.size()));
  const std::uint8_t expected[16] = {0x23, 0x36, 0x28, 0x08, 0x36, 0x44, 0x60, 0x43,
                                     0x31, 0x9c, 0x40, 0xd6, 0xe4, 0x04, 0x76, 0x89};
  EXPECT_EQ(0, std::memcmp(msg.data() + msg.size() - 16, expected, 16));
  EXPECT_TRUE(auth.verify(msg.data(), int(msg.size())));
  for (std::size_t i = 0; i < msg.size(); ++i) {  // any flipped bit fails
    msg[i] ^= 0x10;
    EXPECT_FALSE(auth.verify(msg.data(), int(msg.size()))) << i;
    msg[i] ^= 0x10;
  }
  EXPECT_FALSE(MessageAuth(counting_key(1)).verify(msg.data(), int(msg.size())));
}

sim::EhbScenarioOptions float_rect() {
  sim::EhbScenarioOptions o;
  o.scenario = "ehb-rect";
  o.scalar = sim::Scalar::kFloat;
  return o;
}

EhbSensorsMessage signed_sample(std::int64_t seq) {
  EhbSensorsMessage m{};
  m.utime = seq * 1000;
  m.seq = seq;
  m.pressure_request_pa = 2e6;
  m.master_pressure_pa = 1e6;
  m.circuit_count = 2;
  return m;
}

// A forged sample (another key) far ahead in the window neither gets an answer nor moves
// the sequence: the real next sample is answered with no gap; an exact copy of a real
// sample is replayed, not answered.
TEST(MessageAuth, ControllerDropsForgedAndReplayedSamplesWithoutMovingTheGate) {
  Lcm lcm("memq://");
  const MessageAuth auth(counting_key()), forger(counting_key(9));
  ControllerNode node(lcm, float_rect(), auth);
  int answered = 0;
  lcm.subscribe(kEhbCommandChannel, [&](const void*, int) { ++answered; });
  FreshnessSource fresh, forged_fresh;
  std::vector<std::uint8_t> buf;
  auto m = signed_sample(0);
  publish_signed(lcm, kEhbSensorsChannel, m, auth, fresh, buf);
  pump(lcm);
  const std::vector<std::uint8_t> copy(buf.begin(), buf.begin() + m.getEncodedSize());
  auto jump = signed_sample(500);
  publish_signed(lcm, kEhbSensorsChannel, jump, forger, forged_fresh, buf);
  lcm.publish(kEhbSensorsChannel, copy.data(), int(copy.size()));
  pump(lcm);
  auto next = signed_sample(1);
  publish_signed(lcm, kEhbSensorsChannel, next, auth, fresh, buf);
  pump(lcm);
  EXPECT_EQ(answered, 2);
  EXPECT_EQ(node.rejected().unauthenticated, 1);
  EXPECT_EQ(node.rejected().replayed, 1);
  EXPECT_EQ(node.missed_samples(), 0);
}

// A lockstep plant whose command was lost sends the sample again (re-stamped): the
// controller answers with the same command, without stepping its controller again.
TEST(MessageAuth, ARepeatedSampleGetsTheSameCommandAgainWithoutAStep) {
  Lcm lcm("memq://");
  const MessageAuth auth(counting_key());
  ControllerNode node(lcm, float_rect(), auth);
  std::vector<EhbCommandMessage> commands;
  lcm.subscribe(kEhbCommandChannel, [&](const void* d, int n) {
    EhbCommandMessage c;
    ASSERT_TRUE(decode_message(d, n, c));
    ASSERT_TRUE(auth.verify(static_cast<const std::uint8_t*>(d), n));
    commands.push_back(c);
  });
  FreshnessSource fresh;
  std::vector<std::uint8_t> buf;
  auto m = signed_sample(7);
  m.master_pressure_pa = 3e5;
  publish_signed(lcm, kEhbSensorsChannel, m, auth, fresh, buf);
  pump(lcm);
  const int size = m.getEncodedSize();
  restamp(buf.data(), size, auth, fresh);
  EhbSensorsMessage again;
  ASSERT_TRUE(decode_message(buf.data(), size, again));
  EXPECT_GT(again.freshness_ns, m.freshness_ns);
  EXPECT_EQ(again.master_pressure_pa, m.master_pressure_pa);
  lcm.publish(kEhbSensorsChannel, buf.data(), size);
  pump(lcm);
  ASSERT_EQ(commands.size(), 2u);
  EXPECT_EQ(commands[1].seq, 7);
  EXPECT_EQ(commands[1].motor_torque_nm, commands[0].motor_torque_nm);
  EXPECT_GT(commands[1].freshness_ns, commands[0].freshness_ns);
  EXPECT_EQ(node.commands_sent(), 1);
  EXPECT_EQ(node.commands_resent(), 1);
  EXPECT_EQ(node.rejected().total(), 0);
}

// A message older than the freshness window is replayed even for a receiver that has
// accepted nothing yet (a restarted node).
TEST(MessageAuth, FreshnessRefusesOldAndFutureValues) {
  FreshnessCheck check;
  const std::int64_t now = 10 * FreshnessCheck::kWindowNs;
  EXPECT_FALSE(check.fresh(now - FreshnessCheck::kWindowNs - 1, now));
  EXPECT_FALSE(check.fresh(now + FreshnessCheck::kWindowNs + 1, now));
  EXPECT_TRUE(check.fresh(now, now));
  check.accept(now);
  EXPECT_FALSE(check.fresh(now, now));
  EXPECT_TRUE(check.fresh(now + 1, now));
  FreshnessSource source;
  EXPECT_EQ(source.next(5), 5);
  EXPECT_EQ(source.next(5), 6);  // strictly increasing on an unchanged clock
}

// Commands beyond the actuator's physical range are refused (invalid), not clipped;
// a forged command echoing the tick in flight is unauthenticated and the tick misses.
TEST(MessageAuth, PlantRefusesForgedAndOutOfRangeCommands) {
  Lcm lcm("memq://");
  const MessageAuth auth(counting_key()), forger(counting_key(3));
  PlantNodeOptions o;
  o.scenario = float_rect();
  o.auth = auth;
  PlantNode plant(lcm, o);
  FreshnessSource fresh, forged_fresh;
  std::vector<std::uint8_t> buf;
  const double limit = o.scenario.plant.torque_limit;
  const auto answer = [&](std::int64_t k, double torque, const MessageAuth& key,
                          FreshnessSource& f) {
    EhbCommandMessage c{};
    c.seq = k;
    c.utime = k * 1000;
    c.motor_torque_nm = torque;
    publish_signed(lcm, kEhbCommandChannel, c, key, f, buf);
    pump(lcm);
  };
  std::int64_t k = 0;
  for (double torque : {1e300, -1.01 * limit, 1.01 * limit}) {
    plant.publish_sample(k);
    answer(k, torque, auth, fresh);
    plant.finish_tick(k++);
  }
  EXPECT_EQ(plant.stats().rejected.invalid, 3);
  plant.publish_sample(k);
  answer(k, 2.0, forger, forged_fresh);
  plant.finish_tick(k++);
  EXPECT_EQ(plant.stats().rejected.unauthenticated, 1);
  EXPECT_EQ(plant.stats().commands_applied, 0);
  plant.publish_sample(k);
  answer(k, -limit, auth, fresh);  // at the limit: applied
  plant.finish_tick(k++);
  EXPECT_EQ(plant.stats().commands_applied, 1);
}

TEST(MessageAuth, EhsPlantRefusesAValveCommandBeyondItsTravel) {
  Lcm lcm("memq://");
  const MessageAuth auth(counting_key());
  EhsPlantNodeOptions o;
  o.scenario.scenario = "ehs-sine";
  o.scenario.scalar = sim::Scalar::kFloat;
  o.auth = auth;
  EhsPlantNode plant(lcm, o);
  FreshnessSource fresh;
  std::vector<std::uint8_t> buf;
  std::int64_t k = 0;
  for (double u : {1.0001, -1.5, 1.0}) {
    plant.publish_sample(k);
    EhsCommandMessage c{};
    c.seq = k;
    c.utime = k * 1000;
    c.valve_command = u;
    publish_signed(lcm, kEhsCommandChannel, c, auth, fresh, buf);
    pump(lcm);
    plant.finish_tick(k++);
  }
  EXPECT_EQ(plant.stats().rejected.invalid, 2);
  EXPECT_EQ(plant.stats().commands_applied, 1);
  EXPECT_EQ(plant.applied_valve_command(), 1.0);
}

TEST(MessageAuth, KeyFileMustBeOwnerOnlyAndExactlyOneKey) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("ehctl-key-test-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const auto write = [&](const char* name, std::size_t bytes, mode_t mode) {
    const fs::path p = dir / name;
    std::ofstream(p, std::ios::binary) << std::string(bytes, 'k');
    chmod(p.c_str(), mode);
    return p.string();
  };
  const auto good = write("good", 32, 0600);
  const MessageAuth::Key key = read_key_file(good);
  EXPECT_EQ(key[0], 'k');
  EXPECT_THROW(read_key_file(write("shared", 32, 0640)), cli::InputError);
  EXPECT_THROW(read_key_file(write("short", 31, 0600)), cli::InputError);
  EXPECT_THROW(read_key_file((dir / "missing").string()), cli::InputError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ehctl::bridge
