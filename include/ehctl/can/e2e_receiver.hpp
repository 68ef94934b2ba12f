#pragma once
/// @file
/// The receiving side of an E2E-protected CAN frame in the layout of AUTOSAR E2E
/// profile 1 (data ID mode "both"): byte 0 is the CRC, the low nibble of byte 1 the
/// alive counter. One E2eReceiver per protected frame; check() once per received
/// frame with the receiver's clock. No allocation, no exceptions: an ECU type.
///
/// What check() computes and decides, in this order:
///   1. length: a frame whose DLC is not the configured one is kWrongLength.
///   2. CRC: crc8_update(0x00, ...) over data ID low byte, data ID high byte, then
///      every payload byte except byte 0 (no final XOR, see crc8.hpp); a mismatch
///      with byte 0 is kWrongCrc.
///   3. counter: 0..14 are valid and 14 wraps to 0 (a counter modulo 15, as profile
///      1); 15 is kInvalidCounter. The first frame, and the first one more than
///      timeout_us after the previous usable or synchronising frame, only
///      synchronises (kInitial, not to be used). Otherwise
///      the forward distance d = (counter - last) mod 15: d = 0 kRepeated; 1 kOk;
///      2..max_delta_counter kOkSomeLost (frames lost, still usable); above it
///      kWrongSequence, which re-synchronises on this frame without using it.
/// A rejected frame leaves the state (last counter, last accepted time) untouched,
/// except for the re-synchronisation of kWrongSequence.
#include <cstdint>

#include "ehctl/can/crc8.hpp"

namespace ehctl::can {

enum class E2eStatus : std::uint8_t {
  kOk,              ///< counter advanced by one: use the frame
  kOkSomeLost,      ///< counter advanced by 2..max_delta_counter: use the frame
  kInitial,         ///< first frame, or first after a timeout: synchronised, not used
  kRepeated,        ///< same counter as the last accepted frame: ignored
  kWrongSequence,   ///< counter jumped too far: ignored, re-synchronised
  kInvalidCounter,  ///< counter value 15: ignored
  kWrongCrc,        ///< ignored
  kWrongLength,     ///< DLC differs from the configured one: ignored
};

/// True for the statuses whose frame may be used.
constexpr bool usable(E2eStatus s) { return s == E2eStatus::kOk || s == E2eStatus::kOkSomeLost; }

struct E2eConfig {
  std::uint16_t data_id = 0;            ///< the frame's data ID (in the CRC, not sent)
  std::uint8_t length = 8;              ///< expected DLC [bytes], 2..8
  std::uint8_t max_delta_counter = 2;   ///< 2: one lost frame in a row tolerated
  std::int64_t timeout_us = 50000;      ///< no usable frame for longer: timed out [µs]
};

inline constexpr std::uint8_t kE2eCounterModulo = 15;

/// The profile 1 CRC of `frame` (byte 0 excluded) for `data_id`.
constexpr std::uint8_t e2e_crc(std::uint16_t data_id, const std::uint8_t* frame,
                               std::uint8_t length) {
  std::uint8_t reg = crc8_update(0x00, static_cast<std::uint8_t>(data_id & 0xFF));
  reg = crc8_update(reg, static_cast<std::uint8_t>(data_id >> 8));
  return length > 1 ? crc8_update(reg, frame + 1, length - 1u) : reg;
}

/// Sender side: write counter (low nibble of byte 1, high nibble kept) and CRC into
/// `frame` of `length` bytes.
constexpr void e2e_protect(std::uint16_t data_id, std::uint8_t counter, std::uint8_t* frame,
                           std::uint8_t length) {
  frame[1] = static_cast<std::uint8_t>((frame[1] & 0xF0u) | (counter & 0x0Fu));
  frame[0] = e2e_crc(data_id, frame, length);
}

class E2eReceiver {
 public:
  explicit constexpr E2eReceiver(const E2eConfig& config) : config_(config) {}

  const E2eConfig& config() const { return config_; }

  /// Check one received frame (`length` = its DLC) at time `now_us` [µs].
  E2eStatus check(const std::uint8_t* frame, std::uint8_t length, std::int64_t now_us) {
    if (length != config_.length || length < 2) return E2eStatus::kWrongLength;
    if (e2e_crc(config_.data_id, frame, length) != frame[0]) return E2eStatus::kWrongCrc;
    const std::uint8_t counter = frame[1] & 0x0Fu;
    if (counter >= kE2eCounterModulo) return E2eStatus::kInvalidCounter;
    if (!synchronised_ || now_us - window_start_us_ > config_.timeout_us) {
      synchronise(counter, now_us);
      return E2eStatus::kInitial;
    }
    const int delta = (int(counter) - int(last_counter_) + kE2eCounterModulo) % kE2eCounterModulo;
    if (delta == 0) return E2eStatus::kRepeated;
    if (delta > config_.max_delta_counter) {
      synchronise(counter, now_us);
      return E2eStatus::kWrongSequence;
    }
    last_counter_ = counter;
    window_start_us_ = last_usable_us_ = now_us;
    have_usable_ = true;
    return delta == 1 ? E2eStatus::kOk : E2eStatus::kOkSomeLost;
  }

  /// No usable frame yet, or none for more than timeout_us before `now_us` (at
  /// exactly timeout_us after the last one, not yet).
  bool timed_out(std::int64_t now_us) const {
    return !have_usable_ || now_us - last_usable_us_ > config_.timeout_us;
  }
  std::uint8_t last_counter() const { return last_counter_; }

 private:
  /// The next frame's counter is judged against this one if it arrives within
  /// timeout_us; later, it synchronises afresh.
  void synchronise(std::uint8_t counter, std::int64_t now_us) {
    synchronised_ = true;
    last_counter_ = counter;
    window_start_us_ = now_us;
  }

  E2eConfig config_;
  bool synchronised_ = false, have_usable_ = false;
  std::uint8_t last_counter_ = 0;
  std::int64_t window_start_us_ = 0, last_usable_us_ = 0;
};

}  // namespace ehctl::can
