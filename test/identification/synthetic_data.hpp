#pragma once
// Shared helpers for the identification tests: seeded Gaussian noise that is the same
// on every standard library (std::normal_distribution is not specified bit for bit,
// std::mt19937 is), and per-scalar tolerances.
#include <cmath>
#include <cstdint>
#include <random>
#include <type_traits>

namespace ehctl_test {

class SeededNoise {
 public:
  explicit SeededNoise(std::uint32_t seed) : engine_(seed) {}
  // Box–Muller on two uniforms in (0, 1].
  double gaussian(double sigma) {
    const double u1 = (static_cast<double>(engine_()) + 1.0) / 4294967296.0;
    const double u2 = static_cast<double>(engine_()) / 4294967296.0;
    return sigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

 private:
  std::mt19937 engine_;
};

template <typename T>
constexpr bool is_float_v = std::is_same<T, float>::value;

inline double relative_error(double estimate, double truth) {
  return std::abs(estimate - truth) / std::abs(truth);
}

}  // namespace ehctl_test
