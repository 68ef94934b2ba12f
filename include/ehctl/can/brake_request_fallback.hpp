#pragma once
/// @file
/// What the brake ECU does with an external (ACC/AEB/ESC) pressure request whose
/// frames stop being usable, in three stages:
///   1. a rejected frame (E2eReceiver, or a signal out of range) is ignored: the last
///      usable request stays in force;
///   2. once the request stream has timed out (E2eConfig::timeout_us without a usable
///      frame), the active request is ramped down at ramp_rate_pa_per_s from the value
///      it had, starting at the first update() that sees the timeout;
///   3. when the ramp reaches zero the request is dropped: the driver's pedal alone
///      commands the brake, until usable request frames arrive again.
/// A usable frame with target zero (request type None) ends a request at once; the
/// ramp exists for the case where the requester can no longer be heard. Stage 3 is
/// reached at most timeout_us + p / ramp_rate + one update period after the last
/// usable frame, p being the pressure then requested.
#include <cstdint>

namespace ehctl::can {

template <typename T>
class BrakeRequestFallback {
 public:
  enum class Mode : std::uint8_t {
    kNone,       ///< no external request: driver pedal only
    kFollowing,  ///< following the latest usable request
    kRampDown,   ///< request stream timed out: ramping the last request down
  };
  struct Config {
    /// 20 MPa/s: a 10 MPa emergency request is gone 0.5 s after the timeout, slow
    /// enough not to release an emergency stop in one jolt, fast enough that a
    /// requester that died leaves no phantom braking beyond a second.
    T ramp_rate_pa_per_s = T(20e6);
  };

  explicit BrakeRequestFallback(const Config& config = Config{}) : config_(config) {}

  /// A usable request frame asking for `target_pa` [Pa] (0: release).
  void request(T target_pa) { target_ = target_pa; }

  /// Once per control step at `now_us` [µs]; `timed_out` from the frame's
  /// E2eReceiver. Returns the pressure request in force [Pa].
  T update(std::int64_t now_us, bool timed_out) {
    if (!timed_out) {
      output_ = target_;
      mode_ = target_ > T(0) ? Mode::kFollowing : Mode::kNone;
    } else if (mode_ == Mode::kFollowing) {
      mode_ = Mode::kRampDown;  // starts from output_, now
    } else if (mode_ == Mode::kRampDown) {
      output_ -= config_.ramp_rate_pa_per_s * T(now_us - last_us_) * T(1e-6);
      if (output_ <= T(0)) {
        output_ = T(0);
        mode_ = Mode::kNone;
      }
    }
    if (timed_out) target_ = T(0);  // a stream heard again starts from a new frame
    last_us_ = now_us;
    return output_;
  }

  Mode mode() const { return mode_; }
  /// An external request is in force (following or ramping down).
  bool active() const { return mode_ != Mode::kNone; }
  T pressure_request() const { return output_; }
  const Config& config() const { return config_; }

 private:
  Config config_;
  Mode mode_ = Mode::kNone;
  T target_ = T(0), output_ = T(0);
  std::int64_t last_us_ = 0;
};

}  // namespace ehctl::can
