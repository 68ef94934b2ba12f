#pragma once
/// @file
/// The host end of the processor-in-the-loop link: starts QEMU (mps2-an386) with an
/// ECU image whose UART0 is a unix socket this process listens on, checks the image's
/// hello frame, then exchanges one sample frame for one reply frame at a time
/// (examples/ecu_m4f/pil/pil_link.hpp). QEMU runs with `-icount shift=0`, so the
/// replies' SysTick counts are instruction counts (40 per count, checked at start).
#include <sys/types.h>

#include <cstdint>
#include <string>

#include "pil/pil_link.hpp"

namespace ehctl::bridge {

struct PilLinkOptions {
  std::string firmware;                 ///< ELF image
  std::string qemu = "qemu-system-arm";
  double connect_timeout_s = 20;        ///< QEMU start-up and the hello frame
  double reply_timeout_s = 5;           ///< one step (QEMU descheduled on a busy host)
};

class PilLink {
 public:
  /// Starts QEMU and waits for the hello; throws cli::RunError (no QEMU, no hello).
  explicit PilLink(const PilLinkOptions& options);
  ~PilLink();
  PilLink(const PilLink&) = delete;
  PilLink& operator=(const PilLink&) = delete;

  const pil::Hello& hello() const { return hello_; }
  /// Instructions per SysTick count, from the hello's reference loop (40 under icount).
  double instructions_per_count() const { return 40000.0 / double(hello_.reference_loop_counts); }

  /// Sends a sample frame and waits for the reply echoing its seq; throws
  /// cli::RunError on a timeout or a closed link.
  template <typename Sample>
  pil::Reply exchange(pil::FrameType type, pil::FrameType reply_type, const Sample& sample) {
    std::uint8_t frame[pil::kMaxFrame];
    send(frame, pil::encode(type, sample, frame));
    return wait_reply(reply_type, sample.seq);
  }

  std::uint32_t crc_errors() const { return decoder_.crc_errors(); }

 private:
  void send(const std::uint8_t* data, std::size_t n);
  /// Next good frame of `type` within `timeout_s` (false: timed out).
  bool next_frame(pil::FrameType type, double timeout_s);
  pil::Reply wait_reply(pil::FrameType type, std::uint32_t seq);

  PilLinkOptions options_;
  std::string dir_, socket_path_;
  int listen_fd_ = -1, fd_ = -1;
  pid_t qemu_ = -1;
  pil::FrameDecoder decoder_;
  pil::Hello hello_;
};

}  // namespace ehctl::bridge
