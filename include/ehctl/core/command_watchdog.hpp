#pragma once
/// @file
/// A receiver's watchdog over a periodic command stream: `limit` consecutive ticks
/// without a usable command trip it, the next usable command resets it. Counting ticks
/// (not wall time) makes a lockstep run and a realtime run trip on the same tick.
///
/// @code
///   ehctl::CommandWatchdog watchdog(5);
///   if (watchdog.tick(command_arrived)) { /* tripped or recovered this tick */ }
/// @endcode
#include <cstdint>

namespace ehctl {

class CommandWatchdog {
 public:
  /// `limit` < 1 counts as 1.
  explicit CommandWatchdog(int limit) : limit_(limit < 1 ? 1 : limit) {}

  /// One tick ended; `usable` whether its command arrived and may be applied. Returns
  /// true when this tick changed the tripped state.
  bool tick(bool usable) {
    if (usable) {
      since_ = 0;
      if (tripped_) {
        tripped_ = false;
        return true;
      }
      return false;
    }
    if (since_ < kSinceCap) ++since_;
    if (!tripped_ && since_ >= limit_) {
      tripped_ = true;
      ++trips_;
      return true;
    }
    return false;
  }
  bool tripped() const { return tripped_; }
  /// Ticks since the last usable command (saturates at 2^30).
  int ticks_since_command() const { return since_; }
  std::int64_t trips() const { return trips_; }
  int limit() const { return limit_; }

 private:
  static constexpr int kSinceCap = 1 << 30;
  int limit_;
  int since_ = 0;
  bool tripped_ = false;
  std::int64_t trips_ = 0;
};

}  // namespace ehctl
