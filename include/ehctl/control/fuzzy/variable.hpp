#pragma once
/// @file
/// A linguistic variable: a universe `[minimum, maximum]` and up to `MaxTerms` terms.
///
/// Inputs are clamped to the universe before fuzzification (a sensor that overshoots
/// the designed range reads as its edge, not as "no term applies"). For an output the
/// universe is the interval over which the centroid is integrated: terms may reach
/// past it, and the part outside is cut off, as MATLAB does. `default_value` is the
/// output when no rule fires (zero aggregate area); NaN means "the middle of the
/// universe", MATLAB's choice.
///
/// @code
///   ehctl::control::fuzzy::Variable<double, 7> error{-1.0, 1.0};
///   error.add_term(ehctl::control::fuzzy::Termd::triangle(-1.0, 0.0, 1.0));
/// @endcode

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "ehctl/control/fuzzy/term.hpp"
#include "ehctl/core/status.hpp"

namespace ehctl::control::fuzzy {

template <typename T, std::size_t MaxTerms>
struct Variable {
  static_assert(MaxTerms >= 1 && MaxTerms <= 127, "term indices are stored as int8");
  using Scalar = T;
  static constexpr std::size_t kMaxTerms = MaxTerms;

  T minimum = T(0);  ///< lower end of the universe [variable's unit]
  T maximum = T(1);  ///< upper end of the universe [variable's unit], > minimum
  /// Output only: the value when no rule fires; NaN = (minimum + maximum)/2.
  T default_value = std::numeric_limits<T>::quiet_NaN();
  std::size_t term_count = 0;
  std::array<Term<T>, MaxTerms> terms{};

  constexpr Variable() = default;
  constexpr Variable(T min, T max) : minimum(min), maximum(max) {}

  /// Append a term; its index is the previous term_count. Fails when full.
  Status add_term(const Term<T>& term) {
    if (term_count >= MaxTerms)
      return Status::error(StatusCode::kOutOfRange, "terms", "more terms than MaxTerms");
    terms[term_count++] = term;
    return Status::ok();
  }

  T clamp(T x) const { return x < minimum ? minimum : (x > maximum ? maximum : x); }

  /// The value reported when no rule fires.
  T fallback() const {
    return std::isnan(default_value) ? (minimum + maximum) / T(2) : default_value;
  }

  Status validate() const {
    if (!(std::isfinite(minimum) && std::isfinite(maximum)))
      return Status::error(StatusCode::kNotFinite, "range", "must be finite");
    if (!(minimum < maximum))
      return Status::error(StatusCode::kOrdering, "range", "minimum must be < maximum");
    if (std::isinf(default_value))
      return Status::error(StatusCode::kNotFinite, "default_value", "must be finite or NaN");
    if (term_count == 0 || term_count > MaxTerms)
      return Status::error(StatusCode::kOutOfRange, "terms", "need 1..MaxTerms terms");
    for (std::size_t k = 0; k < term_count; ++k) EHCTL_RETURN_IF_ERROR(terms[k].validate());
    return Status::ok();
  }
};

}  // namespace ehctl::control::fuzzy
