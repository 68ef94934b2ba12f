// The acceptance rules of both receivers and the watchdog, without LCM.
#include "message_gate.hpp"

#include <gtest/gtest.h>

namespace ehctl::bridge {
namespace {

TEST(IncreasingSequence, AcceptsIncreasingRejectsDuplicateAndStale) {
  IncreasingSequence s;
  EXPECT_EQ(s.check(7), Verdict::kAccept);  // the first one may start anywhere
  s.accept(7);
  EXPECT_EQ(s.check(7), Verdict::kDuplicate);
  EXPECT_EQ(s.check(3), Verdict::kStale);
  EXPECT_EQ(s.check(9), Verdict::kAccept);  // gaps are fine (a lost sample)
  s.accept(9);
  EXPECT_EQ(s.last(), 9);
}

TEST(CommandSlot, OnlyTheEchoOfTheTickInFlight) {
  CommandSlot slot;
  EXPECT_EQ(slot.check(0, 0), Verdict::kOutOfOrder);  // nothing published yet
  slot.expect(5, 5000);
  EXPECT_EQ(slot.check(4, 4000), Verdict::kStale);
  EXPECT_EQ(slot.check(6, 6000), Verdict::kOutOfOrder);
  EXPECT_EQ(slot.check(5, 4999), Verdict::kInvalid);  // right seq, wrong utime echo
  EXPECT_EQ(slot.check(5, 5000), Verdict::kAccept);
  slot.accept();
  EXPECT_TRUE(slot.received());
  EXPECT_EQ(slot.check(5, 5000), Verdict::kDuplicate);
  slot.expect(6, 6000);
  EXPECT_FALSE(slot.received());
  EXPECT_EQ(slot.check(5, 5000), Verdict::kStale);
}

TEST(Watchdog, TripsAfterLimitMissedTicksAndRecovers) {
  Watchdog w(5);
  for (int i = 0; i < 4; ++i) EXPECT_FALSE(w.tick(false));
  EXPECT_FALSE(w.tripped());
  EXPECT_TRUE(w.tick(false));  // 5th tick without a command
  EXPECT_TRUE(w.tripped());
  EXPECT_EQ(w.trips(), 1);
  EXPECT_FALSE(w.tick(false));  // stays tripped, no second trip
  EXPECT_EQ(w.trips(), 1);
  EXPECT_TRUE(w.tick(true));  // a valid command: back to active
  EXPECT_FALSE(w.tripped());
  EXPECT_EQ(w.ticks_since_command(), 0);
  EXPECT_FALSE(w.tick(true));
}

TEST(RejectCounts, CountsEachVerdict) {
  RejectCounts c;
  for (Verdict v : {Verdict::kGarbage, Verdict::kStale, Verdict::kDuplicate, Verdict::kOutOfOrder,
                    Verdict::kInvalid, Verdict::kAccept})
    c.count(v);
  EXPECT_EQ(c.total(), 5);
}

}  // namespace
}  // namespace ehctl::bridge
