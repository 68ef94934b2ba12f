// The E2E receiver's rules (ehctl/can/e2e_receiver.hpp) and the request fall-back
// (brake_request_fallback.hpp), frame by frame, with hand-written expectations.
#include "ehctl/can/e2e_receiver.hpp"

#include <gtest/gtest.h>

#include <array>

#include "ehctl/can/brake_request_fallback.hpp"
#include "malloc_counter.hpp"

namespace ehctl::can {
namespace {

constexpr std::uint16_t kDataId = 0x0101;
constexpr std::int64_t kPeriod = 10000;  // µs

using Frame = std::array<std::uint8_t, 8>;

Frame frame(std::uint8_t counter, std::uint8_t payload = 0x42) {
  Frame f{0, 0x90, payload, 0x13, 0, 0, 0, 0};
  e2e_protect(kDataId, counter, f.data(), 8);
  return f;
}

E2eReceiver receiver() { return E2eReceiver(E2eConfig{kDataId, 8, 2, 50000}); }

TEST(E2eReceiver, FirstFrameOnlySynchronises) {
  auto rx = receiver();
  EXPECT_TRUE(rx.timed_out(0));
  EXPECT_EQ(rx.check(frame(7).data(), 8, 0), E2eStatus::kInitial);
  EXPECT_TRUE(rx.timed_out(0));  // nothing usable yet
  EXPECT_EQ(rx.check(frame(8).data(), 8, kPeriod), E2eStatus::kOk);
  EXPECT_FALSE(rx.timed_out(kPeriod));
}

TEST(E2eReceiver, CounterWrapsAfter14AndRejects15) {
  auto rx = receiver();
  std::int64_t t = 0;
  EXPECT_EQ(rx.check(frame(12).data(), 8, t), E2eStatus::kInitial);
  EXPECT_EQ(rx.check(frame(13).data(), 8, t += kPeriod), E2eStatus::kOk);
  EXPECT_EQ(rx.check(frame(14).data(), 8, t += kPeriod), E2eStatus::kOk);
  EXPECT_EQ(rx.check(frame(15).data(), 8, t += kPeriod), E2eStatus::kInvalidCounter);
  EXPECT_EQ(rx.last_counter(), 14);
  EXPECT_EQ(rx.check(frame(0).data(), 8, t), E2eStatus::kOk);  // 14 -> 0 is one step
  EXPECT_EQ(rx.check(frame(1).data(), 8, t += kPeriod), E2eStatus::kOk);
  // 14 -> 1 is two steps (one lost): still usable
  auto rx2 = receiver();
  rx2.check(frame(14).data(), 8, 0);
  EXPECT_EQ(rx2.check(frame(1).data(), 8, kPeriod), E2eStatus::kOkSomeLost);
}

TEST(E2eReceiver, RepeatedAndSkippedCounters) {
  auto rx = receiver();
  rx.check(frame(3).data(), 8, 0);
  EXPECT_EQ(rx.check(frame(4).data(), 8, 1 * kPeriod), E2eStatus::kOk);
  EXPECT_EQ(rx.check(frame(4).data(), 8, 2 * kPeriod), E2eStatus::kRepeated);
  EXPECT_EQ(rx.check(frame(6).data(), 8, 3 * kPeriod), E2eStatus::kOkSomeLost);  // 5 lost
  EXPECT_EQ(rx.check(frame(9).data(), 8, 4 * kPeriod), E2eStatus::kWrongSequence);  // 7, 8 lost
  // re-synchronised on 9: 10 is usable again
  EXPECT_EQ(rx.check(frame(10).data(), 8, 5 * kPeriod), E2eStatus::kOk);
  // a counter that went backwards is a jump of 14 forward
  EXPECT_EQ(rx.check(frame(9).data(), 8, 6 * kPeriod), E2eStatus::kWrongSequence);
}

TEST(E2eReceiver, WrongCrcAndLengthLeaveStateAlone) {
  auto rx = receiver();
  rx.check(frame(0).data(), 8, 0);
  rx.check(frame(1).data(), 8, kPeriod);
  Frame bad = frame(2);
  bad[0] ^= 0x01;
  EXPECT_EQ(rx.check(bad.data(), 8, 2 * kPeriod), E2eStatus::kWrongCrc);
  bad = frame(2);
  bad[3] ^= 0x80;  // one payload bit flipped
  EXPECT_EQ(rx.check(bad.data(), 8, 2 * kPeriod), E2eStatus::kWrongCrc);
  EXPECT_EQ(rx.check(frame(2).data(), 7, 2 * kPeriod), E2eStatus::kWrongLength);
  EXPECT_EQ(rx.check(frame(2).data(), 0, 2 * kPeriod), E2eStatus::kWrongLength);
  EXPECT_EQ(rx.last_counter(), 1);
  EXPECT_EQ(rx.check(frame(2).data(), 8, 2 * kPeriod), E2eStatus::kOk);
  // another data ID gives another CRC: a frame of another message is rejected
  Frame other = frame(3);
  e2e_protect(0x0201, 3, other.data(), 8);
  EXPECT_EQ(rx.check(other.data(), 8, 3 * kPeriod), E2eStatus::kWrongCrc);
}

TEST(E2eReceiver, TimeoutEdges) {
  auto rx = receiver();
  rx.check(frame(0).data(), 8, 0);
  rx.check(frame(1).data(), 8, 1000);  // last usable at 1000 µs
  EXPECT_FALSE(rx.timed_out(1000 + 50000));  // exactly the timeout: not yet
  EXPECT_TRUE(rx.timed_out(1000 + 50001));
  // a frame within the window continues the sequence
  EXPECT_EQ(rx.check(frame(2).data(), 8, 1000 + 50000), E2eStatus::kOk);
  // one later than the window synchronises afresh and is not used
  EXPECT_EQ(rx.check(frame(3).data(), 8, 1000 + 50000 + 50001), E2eStatus::kInitial);
  EXPECT_TRUE(rx.timed_out(1000 + 50000 + 50001));
  EXPECT_EQ(rx.check(frame(4).data(), 8, 1000 + 50000 + 50001 + kPeriod), E2eStatus::kOk);
}

TEST(E2eReceiver, RejectedFramesDoNotRefreshTheTimeout) {
  auto rx = receiver();
  rx.check(frame(0).data(), 8, 0);
  rx.check(frame(1).data(), 8, 0);
  for (std::int64_t t = kPeriod; t <= 50000; t += kPeriod)
    EXPECT_EQ(rx.check(frame(1).data(), 8, t), E2eStatus::kRepeated);
  EXPECT_TRUE(rx.timed_out(50001));
  // a sender stuck on one counter: after the window it synchronises, then repeats again
  EXPECT_EQ(rx.check(frame(1).data(), 8, 60000), E2eStatus::kInitial);
  EXPECT_EQ(rx.check(frame(1).data(), 8, 70000), E2eStatus::kRepeated);
  EXPECT_TRUE(rx.timed_out(70000));
}

TEST(E2eReceiver, NoAllocationPerFrame) {
  auto rx = receiver();
  BrakeRequestFallback<float> fb;
  Frame f = frame(0);
  test::AllocationCounter allocations;
  for (int k = 0; k < 1000; ++k) {
    e2e_protect(kDataId, std::uint8_t(k % 15), f.data(), 8);
    if (usable(rx.check(f.data(), 8, k * kPeriod))) fb.request(5e6f);
    fb.update(k * kPeriod, rx.timed_out(k * kPeriod));
  }
  EXPECT_EQ(allocations.count(), 0u);
  EXPECT_EQ(fb.mode(), BrakeRequestFallback<float>::Mode::kFollowing);
}

TEST(BrakeRequestFallback, FollowsThenRampsAtTheStatedRateThenDrops) {
  BrakeRequestFallback<double> fb;  // 20 MPa/s
  fb.request(10e6);
  EXPECT_EQ(fb.update(0, false), 10e6);
  EXPECT_EQ(fb.mode(), BrakeRequestFallback<double>::Mode::kFollowing);
  // a rejected frame changes nothing: the request holds until the timeout
  EXPECT_EQ(fb.update(40000, false), 10e6);
  // timed out at 51 ms: the ramp starts there, from 10 MPa
  EXPECT_EQ(fb.update(51000, true), 10e6);
  EXPECT_EQ(fb.mode(), BrakeRequestFallback<double>::Mode::kRampDown);
  EXPECT_NEAR(fb.update(52000, true), 10e6 - 20e6 * 1e-3, 1e-6);
  EXPECT_NEAR(fb.update(301000, true), 10e6 - 20e6 * 0.25, 1e-3);
  EXPECT_TRUE(fb.active());
  // 10 MPa / 20 MPa/s = 0.5 s after the ramp began: gone, driver pedal only
  EXPECT_NEAR(fb.update(550000, true), 20e6 * 1e-3, 1e-3);
  EXPECT_EQ(fb.update(551000, true), 0.0);
  EXPECT_EQ(fb.mode(), BrakeRequestFallback<double>::Mode::kNone);
  EXPECT_FALSE(fb.active());
  // the stream comes back: a new usable request is followed at once
  fb.request(3e6);
  EXPECT_EQ(fb.update(600000, false), 3e6);
}

TEST(BrakeRequestFallback, ReleaseEndsTheRequestAtOnce) {
  BrakeRequestFallback<double> fb;
  fb.request(8e6);
  fb.update(0, false);
  fb.request(0);
  EXPECT_EQ(fb.update(10000, false), 0.0);
  EXPECT_FALSE(fb.active());
}

TEST(BrakeRequestFallback, AStaleTargetIsNotResumedAfterATimeout) {
  BrakeRequestFallback<double> fb;
  fb.request(8e6);
  fb.update(0, false);
  fb.update(60000, true);  // ramping
  // the receiver is satisfied again but no new request frame was handed over yet
  EXPECT_EQ(fb.update(61000, false), 0.0);
}

}  // namespace
}  // namespace ehctl::can
