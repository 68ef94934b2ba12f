// The DAQ converter sample against hand-computed codes: rounding to the LSB, the
// range clamp, and noise drawn from the caller's generator in order.
#include "ehctl/plant/adc.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

TEST(SampleAdc, NoiselessRoundsToTheNearestLsbAndClampsToTheRange) {
  ehctl::Random rng(7);
  // 25 MPa over 12 bits: LSB 6103.515625 Pa; 1 MPa is 163.84 LSB -> code 164.
  const double lsb = 25e6 / 4096;
  EXPECT_DOUBLE_EQ(ehctl::plant::sample_adc(1e6, 0.0, lsb, 25e6, rng), 164 * lsb);
  EXPECT_DOUBLE_EQ(ehctl::plant::sample_adc(-3e5, 0.0, lsb, 25e6, rng), 0.0);
  EXPECT_DOUBLE_EQ(ehctl::plant::sample_adc(30e6, 0.0, lsb, 25e6, rng), 25e6);
}

TEST(SampleAdc, NoiseIsOneGaussianDrawPerSampleScaledByItsRms) {
  ehctl::Random rng(42), reference(42);
  const double lsb = 0.01;
  for (int i = 0; i < 100; ++i) {
    const double g = reference.gaussian();
    const double expected = std::round((5.0 + 0.3 * g) / lsb) * lsb;
    EXPECT_DOUBLE_EQ(ehctl::plant::sample_adc(5.0, 0.3, lsb, 10.0, rng), expected) << i;
  }
}

}  // namespace
