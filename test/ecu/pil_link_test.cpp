// The PIL serial link's framing (examples/ecu_m4f/pil/pil_link.hpp).
#include "pil/pil_link.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace {

using namespace ehctl::pil;

std::vector<std::uint8_t> hello_frame() {
  Hello h;
  h.image = Image::kEhbSmc;
  h.calibration_id = 0x811C;
  h.reference_loop_counts = 1000;
  std::uint8_t out[kMaxFrame];
  const std::size_t n = encode(FrameType::kHello, h, out);
  return {out, out + n};
}

TEST(PilLink, HelloFrameByHand) {
  // sync, length 8, type 1, payload (protocol 1, image 1, id 0x811C LE, 1000 LE), then
  // the CRC-16/CCITT-FALSE of [08 01 01 01 1C 81 E8 03 00 00], 0x7E7C (from an
  // independent Python implementation of the catalogue algorithm), little-endian.
  const std::vector<std::uint8_t> expected{0xA5, 0x08, 0x01, 0x01, 0x01, 0x1C, 0x81,
                                           0xE8, 0x03, 0x00, 0x00, 0x7C, 0x7E};
  EXPECT_EQ(hello_frame(), expected);
}

TEST(PilLink, DecoderRoundTrip) {
  EhbSample s;
  s.seq = 4242;
  s.source = 1;
  s.pressure_request = 1.5e6f;
  s.pedal_angle = 0.125f;
  s.encoder_counts = -123456789012LL;
  s.master_pressure = 9.87e6f;
  std::uint8_t frame[kMaxFrame];
  const std::size_t n = encode(FrameType::kEhbSample, s, frame);
  FrameDecoder d;
  for (std::size_t i = 0; i + 1 < n; ++i) EXPECT_FALSE(d.push(frame[i]));
  ASSERT_TRUE(d.push(frame[n - 1]));
  EXPECT_EQ(d.type(), FrameType::kEhbSample);
  EhbSample back;
  ASSERT_TRUE(unpack(d.payload(), d.size(), back));
  EXPECT_EQ(back.seq, s.seq);
  EXPECT_EQ(back.source, s.source);
  EXPECT_EQ(back.pressure_request, s.pressure_request);
  EXPECT_EQ(back.pedal_angle, s.pedal_angle);
  EXPECT_EQ(back.encoder_counts, s.encoder_counts);
  EXPECT_EQ(back.master_pressure, s.master_pressure);
}

TEST(PilLink, CorruptFrameIsDroppedAndTheNextOneFound) {
  auto bad = hello_frame();
  bad[6] ^= 0x10;  // one bit of the payload
  const auto good = hello_frame();
  FrameDecoder d;
  int frames = 0;
  for (auto b : bad) frames += d.push(b);
  EXPECT_EQ(frames, 0);
  EXPECT_EQ(d.crc_errors(), 1u);
  for (auto b : good) frames += d.push(b);
  EXPECT_EQ(frames, 1);
}

TEST(PilLink, FrameAfterNoiseAndAFalseSync) {
  // Noise, then a false sync with a plausible length whose bytes run into the real
  // frame: the CRC fails, the re-scan finds the real frame's sync inside.
  std::vector<std::uint8_t> stream{0x00, 0x13, 0xA5, 0x03, 0x02};
  const auto good = hello_frame();
  stream.insert(stream.end(), good.begin(), good.end());
  FrameDecoder d;
  int frames = 0;
  for (auto b : stream) frames += d.push(b);
  EXPECT_EQ(frames, 1);
  EXPECT_EQ(d.type(), FrameType::kHello);
  Hello h;
  ASSERT_TRUE(unpack(d.payload(), d.size(), h));
  EXPECT_EQ(h.calibration_id, 0x811C);
}

TEST(PilLink, ShortPayloadIsRejected) {
  Reply r;
  std::uint8_t payload[kMaxPayload];
  const std::size_t n = pack(r, payload);
  Reply back;
  EXPECT_TRUE(unpack(payload, n, back));
  EXPECT_FALSE(unpack(payload, n - 1, back));
}

}  // namespace
