#pragma once
// Shared helpers for the identification tests: seeded Gaussian noise that is the same
// on every standard library (std::normal_distribution is not specified bit for bit,
// std::mt19937 is), per-scalar tolerances, and the (velocity, force) sample sets.
#include <cmath>
#include <cstdint>
#include <random>
#include <type_traits>
#include <vector>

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

/// Measured (velocity [m/s], friction [N]) pairs, as a fit takes them.
struct Samples {
  std::vector<double> v, f;
};

/// A data set built in double, in the scalar of the fit under test.
template <typename T>
std::vector<T> cast(const std::vector<double>& x) {
  return std::vector<T>(x.begin(), x.end());
}

}  // namespace ehctl_test
