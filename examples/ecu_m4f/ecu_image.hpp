#pragma once
// What each image provides to the loop (ecu_loop.cpp): its controller, built once from
// the generated calibration, and one step per sample. ehb_smc.cpp and ehs_fuzzy.cpp
// each keep everything that touches the controller API in one small function.
#include <cstddef>
#include <cstdint>

#include "pil/pil_link.hpp"

namespace ecu {

struct ImageInfo {
  ehctl::pil::Image image;
  ehctl::pil::FrameType sample_type, reply_type;
  std::uint16_t calibration_id;
};

const ImageInfo& image_info();

/// Builds the controller from the calibration (no double setup); false if it did not
/// validate, and every reply then carries the safe command with the fault flag.
bool image_start();

/// One sample frame's payload → the reply; false when the payload is malformed.
bool image_step(const std::uint8_t* payload, std::size_t size, ehctl::pil::Reply& reply);

/// image_step's common part: unpacks a `Sample`, answers with the fault flag (and no
/// command) when the controller did not build (`ok` false), else calls `step`.
template <typename Sample, typename Step>
bool answer_sample(const std::uint8_t* payload, std::size_t size, bool ok,
                   ehctl::pil::Reply& reply, Step step) {
  Sample sample;
  if (!ehctl::pil::unpack(payload, size, sample)) return false;
  reply.seq = sample.seq;
  if (!ok) {
    reply.fault = 1;
    return true;
  }
  step(sample, reply);
  return true;
}

}  // namespace ecu
