#pragma once
/// @file
/// The norms of a Mamdani system, as value types chosen by an enum at setup.
///
///   t-norms (AND, and the implication):  minimum  `min(a, b)`,  product  `a·b`
///   s-norms (OR, and the aggregation):   maximum  `max(a, b)`,
///                                        probabilistic sum  `a + b − a·b` (OR only)
///
/// The engine switches on the enum once per evaluation and runs a loop specialised
/// for the functor (`Minimum`, `Product`, ...), so there is no per-rule dispatch and
/// no virtual call (fuzzylite calls a virtual `compute()` per rule and per sample).
///
/// @code
///   using namespace ehctl::control::fuzzy;
///   const double s = t_norm(TNorm::kProduct, 0.5, 0.4);  // 0.2
/// @endcode

#include <cstdint>

namespace ehctl::control::fuzzy {

enum class TNorm : std::uint8_t { kMinimum, kProduct };
enum class SNorm : std::uint8_t { kMaximum, kProbabilisticSum };

/// How a rule's firing strength h shapes its consequent term: `min(h, μ(x))` (clip,
/// Mamdani) or `h·μ(x)` (scale, Larsen). Both keep the aggregate piecewise linear.
enum class Implication : std::uint8_t { kMinimum, kProduct };

struct Minimum {
  template <typename T>
  constexpr T operator()(T a, T b) const {
    return b < a ? b : a;
  }
};

struct Product {
  template <typename T>
  constexpr T operator()(T a, T b) const {
    return a * b;
  }
};

struct Maximum {
  template <typename T>
  constexpr T operator()(T a, T b) const {
    return a < b ? b : a;
  }
};

struct ProbabilisticSum {
  template <typename T>
  constexpr T operator()(T a, T b) const {
    return a + b - a * b;
  }
};

template <typename T>
constexpr T t_norm(TNorm norm, T a, T b) {
  return norm == TNorm::kProduct ? Product{}(a, b) : Minimum{}(a, b);
}

template <typename T>
constexpr T s_norm(SNorm norm, T a, T b) {
  return norm == SNorm::kProbabilisticSum ? ProbabilisticSum{}(a, b) : Maximum{}(a, b);
}

}  // namespace ehctl::control::fuzzy
