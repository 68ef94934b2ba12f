#pragma once
/// @file
/// The Stribeck decay shared by Tustin and LuGre: `s(v) = exp(-|v|/v_s)` or
/// `exp(-(v/v_s)^2)`, going from 1 at rest to 0 at speed.

#include <cmath>

#include "ehctl/friction/friction_model.hpp"

namespace ehctl::friction {

template <typename T>
T stribeck_decay(T v, T v_s, StribeckShape shape) {
  const T r = v / v_s;
  return shape == StribeckShape::kGaussian ? std::exp(-r * r) : std::exp(-std::abs(r));
}

}  // namespace ehctl::friction
