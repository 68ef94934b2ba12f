// The ECU's control loop, common to both images. Each DAQ sample is one control step:
// under processor-in-the-loop the sample arrives as a frame on UART0 (the host's
// pil_adapter sends one per plant tick, 1 kHz in real time, or one at a time in
// lockstep) and the reply frame carries the command. SysTick runs the 1 kHz time base
// and times the step. On a board with real converters the wait for a frame becomes
// the wait for the tick (or the ADC's end-of-conversion interrupt), the frame's
// fields the converter readings, and the reply the PWM duty (README "ECU image").
#include "board.hpp"
#include "ecu_image.hpp"

namespace {

/// SysTick counts of exactly 40 000 instructions (20 000 × subs + bne): tells the host
/// how counts convert to instructions (1000 under QEMU's -icount shift=0).
std::uint32_t reference_loop_counts() {
  std::uint32_t n = 20000;
  const std::uint32_t start = board::counter();
  __asm volatile("1: subs %0, %0, #1\n bne 1b" : "+r"(n) : : "cc");
  return board::counts_between(start, board::counter());
}

template <typename Message>
void send_frame(ehctl::pil::FrameType type, const Message& message) {
  std::uint8_t frame[ehctl::pil::kMaxFrame];
  board::uart_write(frame, ehctl::pil::encode(type, message, frame));
}

}  // namespace

int main() {
  board::init();
  ecu::image_start();
  const ecu::ImageInfo& info = ecu::image_info();
  ehctl::pil::Hello hello;
  hello.image = info.image;
  hello.calibration_id = info.calibration_id;
  hello.reference_loop_counts = reference_loop_counts();
  send_frame(ehctl::pil::FrameType::kHello, hello);

  ehctl::pil::FrameDecoder link;
  for (;;) {
    std::uint8_t byte;
    while (!board::uart_read(byte)) board::wait_for_byte();
    if (!link.push(byte) || link.type() != info.sample_type) continue;
    ehctl::pil::Reply reply;
    if (!ecu::image_step(link.payload(), link.size(), reply)) continue;
    reply.stack_used = board::stack_used();
    send_frame(info.reply_type, reply);
  }
}
