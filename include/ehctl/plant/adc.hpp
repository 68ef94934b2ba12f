#pragma once
/// @file
/// One sample of a DAQ converter, shared by the EHB and EHS sensor models: the true
/// value plus Gaussian noise, rounded to the converter's quantum and clamped to its
/// range (`ehctl::quantise`).

#include "ehctl/core/math.hpp"
#include "ehctl/core/random.hpp"

namespace ehctl::plant {

/// @param noise_rms electrical noise before quantisation [signal units, rms]
/// @param quantum one LSB; @param full_scale the range's top (the bottom is 0)
template <typename T>
T sample_adc(T value, T noise_rms, T quantum, T full_scale, Random& random) {
  return quantise(value + noise_rms * T(random.gaussian()), quantum, T(0), full_scale);
}

}  // namespace ehctl::plant
