#pragma once
/// @file
/// The receivers' acceptance rules, free of LCM so they can be tested alone.
///
/// Controller side (sensor messages): a message is accepted when its seq is above the
/// last accepted one; equal is a duplicate, below is out of order (stale).
/// Plant side (commands): only a command echoing the tick now in flight is applied;
/// an older seq is stale, a second one for the same tick a duplicate, a seq the plant
/// has not published yet out of order. The watchdog counts ticks without a valid
/// command and trips to the fail-safe (EhbMode::kBackup) after `limit` of them.
/// Before any of these, an authenticated run drops what fails the MAC or the
/// freshness check (message_auth.hpp): a forged message never reaches a gate.
#include <cstdint>

#include "ehctl/core/command_watchdog.hpp"

namespace ehctl::bridge {

enum class Verdict {
  kAccept,
  kGarbage,          ///< undecodable
  kUnauthenticated,  ///< the MAC does not match (forged, corrupted, another run's key)
  kReplayed,         ///< authentic but not fresh: a copy of an earlier message
  kStale,
  kDuplicate,
  kOutOfOrder,
  kInvalid
};

struct RejectCounts {
  std::int64_t garbage = 0, unauthenticated = 0, replayed = 0, stale = 0, duplicate = 0,
               out_of_order = 0, invalid = 0;
  void count(Verdict v) {
    switch (v) {
      case Verdict::kGarbage: ++garbage; break;
      case Verdict::kUnauthenticated: ++unauthenticated; break;
      case Verdict::kReplayed: ++replayed; break;
      case Verdict::kStale: ++stale; break;
      case Verdict::kDuplicate: ++duplicate; break;
      case Verdict::kOutOfOrder: ++out_of_order; break;
      case Verdict::kInvalid: ++invalid; break;
      case Verdict::kAccept: break;
    }
  }
  std::int64_t total() const {
    return garbage + unauthenticated + replayed + stale + duplicate + out_of_order + invalid;
  }
};

/// Increasing sequence numbers (controller side). A seq at most kMaxStep above the last
/// accepted one is accepted (gaps are lost samples); the same one is a duplicate, a
/// lower one stale, and one further ahead out of order — one injected jump must not
/// lock the real stream out. A restarted plant counts from 0 again: kResyncRun rejected
/// seqs in a row, each one above the previous, are a real stream, and the gate follows it.
class IncreasingSequence {
 public:
  static constexpr std::int64_t kMaxStep = 1000;  ///< 1 s of samples at 1 kHz
  static constexpr int kResyncRun = 20;           ///< 20 ms of a new stream at 1 kHz

  Verdict check(std::int64_t seq) const {
    if (!any_ || (seq > last_ && seq - last_ <= kMaxStep)) return Verdict::kAccept;
    if (run_ >= kResyncRun - 1 && seq == run_last_ + 1) return Verdict::kAccept;
    if (seq == last_) return Verdict::kDuplicate;
    return seq < last_ ? Verdict::kStale : Verdict::kOutOfOrder;
  }
  void accept(std::int64_t seq) {
    last_ = seq;
    any_ = true;
    run_ = 0;
  }
  /// Record a seq that check() refused (the run a resync needs).
  void reject(std::int64_t seq) {
    run_ = run_ > 0 && seq == run_last_ + 1 ? run_ + 1 : 1;
    run_last_ = seq;
  }
  std::int64_t last() const { return any_ ? last_ : -1; }

 private:
  std::int64_t last_ = -1, run_last_ = 0;
  int run_ = 0;
  bool any_ = false;
};

/// The freshness value of one channel as its receiver sees it: the sender's
/// CLOCK_MONOTONIC at publish [ns] (one clock for every process on the host). Fresh is
/// strictly above the last accepted value and within `kWindowNs` of the receiver's own
/// clock: a copy of an earlier message is refused while the receiver runs (not above)
/// and after it restarts (too old).
class FreshnessCheck {
 public:
  static constexpr std::int64_t kWindowNs = 2000000000;  ///< lockstep's 1 s timeout, twice

  bool fresh(std::int64_t freshness_ns, std::int64_t now_ns) const {
    return freshness_ns > last_ && freshness_ns >= now_ns - kWindowNs &&
           freshness_ns <= now_ns + kWindowNs;
  }
  void accept(std::int64_t freshness_ns) { last_ = freshness_ns; }

 private:
  std::int64_t last_ = INT64_MIN;
};

/// The sender's side: CLOCK_MONOTONIC, made strictly increasing.
class FreshnessSource {
 public:
  std::int64_t next(std::int64_t now_ns) {
    last_ = now_ns > last_ ? now_ns : last_ + 1;
    return last_;
  }

 private:
  std::int64_t last_ = INT64_MIN;
};

/// The one command the plant waits for: the echo of the tick in flight.
class CommandSlot {
 public:
  /// A new sensor message `seq` with `utime` went out: expect its echo.
  void expect(std::int64_t seq, std::int64_t utime) {
    seq_ = seq;
    utime_ = utime;
    received_ = false;
  }
  Verdict check(std::int64_t seq, std::int64_t utime) const {
    if (seq_ < 0 || seq > seq_) return Verdict::kOutOfOrder;
    if (seq < seq_) return Verdict::kStale;
    if (received_) return Verdict::kDuplicate;
    if (utime != utime_) return Verdict::kInvalid;  // right seq, not our message's echo
    return Verdict::kAccept;
  }
  void accept() { received_ = true; }
  bool received() const { return received_; }
  std::int64_t seq() const { return seq_; }

 private:
  std::int64_t seq_ = -1, utime_ = 0;
  bool received_ = false;
};

/// No valid command for `limit` consecutive ticks → tripped (fail-safe) until the
/// next valid command (the library's, shared with the EHB fail-safe supervisor).
using Watchdog = ::ehctl::CommandWatchdog;

}  // namespace ehctl::bridge
