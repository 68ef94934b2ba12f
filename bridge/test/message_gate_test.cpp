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

TEST(IncreasingSequence, AnInjectedJumpIsRefusedAndARestartedStreamIsFollowed) {
  IncreasingSequence s;
  s.accept(100);
  EXPECT_EQ(s.check(100 + IncreasingSequence::kMaxStep), Verdict::kAccept);
  EXPECT_EQ(s.check(101 + IncreasingSequence::kMaxStep), Verdict::kOutOfOrder);
  s.reject(101 + IncreasingSequence::kMaxStep);
  EXPECT_EQ(s.check(101), Verdict::kAccept);  // the real stream goes on
  s.accept(101);
  // A plant restarted from 0: refused until kResyncRun seqs in a row, then followed.
  for (std::int64_t seq = 0; seq < IncreasingSequence::kResyncRun - 1; ++seq) {
    EXPECT_EQ(s.check(seq), Verdict::kStale) << seq;
    s.reject(seq);
  }
  EXPECT_EQ(s.check(IncreasingSequence::kResyncRun - 1), Verdict::kAccept);
  s.accept(IncreasingSequence::kResyncRun - 1);
  EXPECT_EQ(s.check(3), Verdict::kStale);
  // A run broken by a gap does not resync.
  IncreasingSequence t;
  t.accept(500);
  for (std::int64_t seq = 0; seq < 40; seq += 2) {
    EXPECT_NE(t.check(seq), Verdict::kAccept) << seq;
    t.reject(seq);
  }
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
  for (Verdict v : {Verdict::kGarbage, Verdict::kUnauthenticated, Verdict::kReplayed,
                    Verdict::kReplayed, Verdict::kStale, Verdict::kDuplicate,
                    Verdict::kOutOfOrder, Verdict::kInvalid, Verdict::kAccept})
    c.count(v);
  EXPECT_EQ(c.total(), 8);
  EXPECT_EQ(c.unauthenticated, 1);
  EXPECT_EQ(c.replayed, 2);
}

}  // namespace
}  // namespace ehctl::bridge
