#pragma once
// The processor-in-the-loop serial link between the ECU image and the host adapter
// (bridge/src/pil_adapter*.cpp): frames over the UART, both directions
//
//   0xA5 | length n (1 byte, <= kMaxPayload) | type | payload (n bytes) | CRC-16 (LE)
//
// with CRC-16/CCITT-FALSE (ehctl/core/crc.hpp) over length, type and payload. A
// receiver hunts for 0xA5, takes a frame only if its CRC matches, and otherwise
// resumes the hunt one byte after the false sync. Payloads are packed little-endian
// fields (both ends are little-endian; the layouts are below, field by field).
// Header-only, no allocation: the firmware and the host use the same code.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "ehctl/core/crc.hpp"

namespace ehctl::pil {

inline constexpr std::uint8_t kSync = 0xA5;
inline constexpr std::uint8_t kProtocolVersion = 1;
inline constexpr std::size_t kMaxPayload = 48;
inline constexpr std::size_t kFrameOverhead = 5;  // sync, length, type, CRC
inline constexpr std::size_t kMaxFrame = kMaxPayload + kFrameOverhead;

enum class FrameType : std::uint8_t {
  kHello = 1,      ///< firmware → host once after reset: Hello
  kEhbSample = 2,  ///< host → firmware: EhbSample
  kEhbReply = 3,   ///< firmware → host: Reply
  kEhsSample = 4,  ///< host → firmware: EhsSample
  kEhsReply = 5,   ///< firmware → host: Reply
};

enum class Image : std::uint8_t { kEhbSmc = 1, kEhsFuzzy = 2 };

/// Sent once after reset.
struct Hello {
  std::uint8_t protocol = kProtocolVersion;
  Image image = Image::kEhbSmc;
  std::uint16_t calibration_id = 0;  ///< kCalibrationId of the generated calibration
  /// SysTick counts of a fixed 40 000-instruction loop run at boot: 1000 under QEMU's
  /// `-icount shift=0` (1 count = 40 instructions at the 25 MHz SysTick clock).
  std::uint32_t reference_loop_counts = 0;
};

/// One EHB DAQ sample, the controller's input as controller_node casts it to float.
struct EhbSample {
  std::uint32_t seq = 0;  ///< low 32 bits of the LCM seq, echoed
  std::uint8_t source = 0;  ///< 0 pressure request, 1 pedal
  float pressure_request = 0;  ///< [Pa]
  float pedal_angle = 0;       ///< [rad]
  std::int64_t encoder_counts = 0;
  float master_pressure = 0;  ///< [Pa]
};

/// One EHS DAQ sample (position already counts × resolution, in double, then float).
struct EhsSample {
  std::uint32_t seq = 0;
  float force_command = 0, force_command_rate = 0;  ///< [N], [N/s]
  float p1 = 0, p2 = 0, supply_pressure = 0;        ///< [Pa]
  float position = 0;                               ///< [m]
};

/// The answer to one sample. EHB: command = motor torque [N·m], value = p_des [Pa],
/// estimate = friction compensation [N·m]; EHS: valve command [-], (p1 − p2)·A [N],
/// friction estimate [N].
struct Reply {
  std::uint32_t seq = 0;
  float command = 0, value = 0, estimate = 0;
  std::uint8_t fault = 0;
  std::uint32_t step_counts = 0;  ///< SysTick counts of the controller step
  std::uint16_t stack_used = 0;   ///< stack high-water mark since reset [bytes]
};

// ---- packing ---------------------------------------------------------------------

class Writer {
 public:
  explicit Writer(std::uint8_t* out) : out_(out) {}
  template <typename V>
  Writer& put(const V& v) {
    std::memcpy(out_ + size_, &v, sizeof v);
    size_ += sizeof v;
    return *this;
  }
  std::size_t size() const { return size_; }

 private:
  std::uint8_t* out_;
  std::size_t size_ = 0;
};

class Reader {
 public:
  Reader(const std::uint8_t* in, std::size_t size) : in_(in), size_(size) {}
  template <typename V>
  Reader& get(V& v) {
    if (at_ + sizeof v > size_) {
      ok_ = false;
      return *this;
    }
    std::memcpy(&v, in_ + at_, sizeof v);
    at_ += sizeof v;
    return *this;
  }
  /// Every field read and nothing left over.
  bool complete() const { return ok_ && at_ == size_; }

 private:
  const std::uint8_t* in_;
  std::size_t size_, at_ = 0;
  bool ok_ = true;
};

inline std::size_t pack(const Hello& h, std::uint8_t* out) {
  return Writer(out).put(h.protocol).put(h.image).put(h.calibration_id).put(h.reference_loop_counts).size();
}
inline bool unpack(const std::uint8_t* in, std::size_t n, Hello& h) {
  return Reader(in, n).get(h.protocol).get(h.image).get(h.calibration_id).get(h.reference_loop_counts).complete();
}
inline std::size_t pack(const EhbSample& s, std::uint8_t* out) {
  return Writer(out).put(s.seq).put(s.source).put(s.pressure_request).put(s.pedal_angle)
      .put(s.encoder_counts).put(s.master_pressure).size();
}
inline bool unpack(const std::uint8_t* in, std::size_t n, EhbSample& s) {
  return Reader(in, n).get(s.seq).get(s.source).get(s.pressure_request).get(s.pedal_angle)
      .get(s.encoder_counts).get(s.master_pressure).complete();
}
inline std::size_t pack(const EhsSample& s, std::uint8_t* out) {
  return Writer(out).put(s.seq).put(s.force_command).put(s.force_command_rate).put(s.p1)
      .put(s.p2).put(s.supply_pressure).put(s.position).size();
}
inline bool unpack(const std::uint8_t* in, std::size_t n, EhsSample& s) {
  return Reader(in, n).get(s.seq).get(s.force_command).get(s.force_command_rate).get(s.p1)
      .get(s.p2).get(s.supply_pressure).get(s.position).complete();
}
inline std::size_t pack(const Reply& r, std::uint8_t* out) {
  return Writer(out).put(r.seq).put(r.command).put(r.value).put(r.estimate).put(r.fault)
      .put(r.step_counts).put(r.stack_used).size();
}
inline bool unpack(const std::uint8_t* in, std::size_t n, Reply& r) {
  return Reader(in, n).get(r.seq).get(r.command).get(r.value).get(r.estimate).get(r.fault)
      .get(r.step_counts).get(r.stack_used).complete();
}

// ---- framing ---------------------------------------------------------------------

/// The frame around `payload` (n <= kMaxPayload) into `out` (>= n + kFrameOverhead
/// bytes); returns the frame's length.
inline std::size_t encode_frame(FrameType type, const std::uint8_t* payload, std::size_t n,
                                std::uint8_t* out) {
  out[0] = kSync;
  out[1] = static_cast<std::uint8_t>(n);
  out[2] = static_cast<std::uint8_t>(type);
  std::memcpy(out + 3, payload, n);
  const std::uint16_t crc = crc16_ccitt(out + 1, n + 2);
  out[3 + n] = static_cast<std::uint8_t>(crc & 0xFF);
  out[4 + n] = static_cast<std::uint8_t>(crc >> 8);
  return n + kFrameOverhead;
}

template <typename Message>
std::size_t encode(FrameType type, const Message& m, std::uint8_t* out) {
  std::uint8_t payload[kMaxPayload];
  return encode_frame(type, payload, pack(m, payload), out);
}

/// Byte-at-a-time receiver. push() returns true when a frame with a good CRC is
/// complete; type() and payload() then describe it until the next push().
class FrameDecoder {
 public:
  bool push(std::uint8_t byte) {
    if (have_ == 0 && byte != kSync) {
      ++skipped_;
      return false;
    }
    if (have_ == 1 && byte > kMaxPayload) {  // a length no frame has: false sync
      ++skipped_;
      have_ = 0;
      return push(byte);
    }
    buffer_[have_++] = byte;
    if (have_ < 2 || have_ < std::size_t(buffer_[1]) + kFrameOverhead) return false;
    const std::size_t n = buffer_[1];
    const std::uint16_t crc = crc16_ccitt(buffer_ + 1, n + 2);
    const std::uint16_t got =
        static_cast<std::uint16_t>(buffer_[3 + n] | (std::uint16_t(buffer_[4 + n]) << 8));
    if (crc == got) {
      size_ = n;
      std::memcpy(frame_, buffer_ + 2, n + 1);
      have_ = 0;
      return true;
    }
    ++crc_errors_;
    return resync();
  }
  FrameType type() const { return static_cast<FrameType>(frame_[0]); }
  const std::uint8_t* payload() const { return frame_ + 1; }
  std::size_t size() const { return size_; }
  std::uint32_t crc_errors() const { return crc_errors_; }
  std::uint32_t skipped_bytes() const { return skipped_; }

 private:
  // After a CRC error: drops the false sync and re-scans the bytes after it, so that
  // a real frame that began inside the bad one is still found (true if one completes).
  bool resync() {
    std::uint8_t rest[kMaxFrame];
    const std::size_t n = have_ - 1;
    std::memcpy(rest, buffer_ + 1, n);
    have_ = 0;
    bool found = false;
    for (std::size_t i = 0; i < n; ++i) found = push(rest[i]) || found;
    return found;
  }

  std::uint8_t buffer_[kMaxFrame] = {};
  std::uint8_t frame_[kMaxPayload + 1] = {};
  std::size_t have_ = 0, size_ = 0;
  std::uint32_t crc_errors_ = 0, skipped_ = 0;
};

}  // namespace ehctl::pil
