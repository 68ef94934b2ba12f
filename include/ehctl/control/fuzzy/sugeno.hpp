#pragma once
/// @file
/// A Sugeno output term: MATLAB's 'constant' [z] or 'linear' [p₁ … pₙ r], the value
/// z(x) = p₁x₁ + … + pₙxₙ + r of the inputs.
///
/// A Sugeno output is `Σ_r h_r·z_r(x) / Σ_r h_r` (wtaver) or `Σ_r h_r·z_r(x)` (wtsum)
/// over the rules r, h_r the firing strength (weight included) and z_r the rule's
/// consequent term: a closed form, exact to rounding.
///
/// @code
///   using Term = ehctl::control::fuzzy::SugenoTerm<double, 2>;
///   const Term t = Term::linear({0.5, -1.0}, 2.0);   // z = 0.5·x₀ − x₁ + 2
/// @endcode

#include <array>
#include <cmath>
#include <cstddef>
#include <initializer_list>

#include "ehctl/core/status.hpp"

namespace ehctl::control::fuzzy {

template <typename T, std::size_t MaxInputs>
struct SugenoTerm {
  std::array<T, MaxInputs> slope{};  ///< p_i (all 0 for a constant)
  T offset = T(0);                   ///< r, or the constant z
  bool linear = false;               ///< MATLAB 'linear' (else 'constant')

  static SugenoTerm constant(T z) {
    SugenoTerm t;
    t.offset = z;
    return t;
  }
  static SugenoTerm linear_of(std::initializer_list<T> slopes, T offset) {
    SugenoTerm t;
    std::size_t i = 0;
    for (T p : slopes)
      if (i < MaxInputs) t.slope[i++] = p;
    t.offset = offset;
    t.linear = true;
    return t;
  }

  T value(const T* x, std::size_t inputs) const {
    T z = offset;
    if (linear)
      for (std::size_t i = 0; i < inputs; ++i) z += slope[i] * x[i];
    return z;
  }

  Status validate() const {
    if (!std::isfinite(offset)) return Status::error(StatusCode::kNotFinite, "sugeno", "must be finite");
    for (T p : slope)
      if (!std::isfinite(p)) return Status::error(StatusCode::kNotFinite, "sugeno", "must be finite");
    return Status::ok();
  }
};

}  // namespace ehctl::control::fuzzy
