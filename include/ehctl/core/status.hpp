#pragma once
/// @file
/// Validation result shared by every `Params::validate()` in ehctl.
///
/// A `Status` is a small value (two pointers to static strings and a code): it
/// never allocates, so it is safe to return from real-time code. Host code turns it
/// into a message with the context it knows (file, YAML key) and a non-zero exit.
///
/// @code
///   const auto status = params.validate();
///   if (!status) { std::cerr << "lugre." << status.field() << ": " << status.rule(); }
/// @endcode

#include <cmath>
#include <cstdint>

namespace ehctl {

/// Why a value was rejected.
enum class StatusCode : std::uint8_t {
  kOk = 0,
  kNotFinite,     ///< NaN or infinity
  kNotPositive,   ///< must be > 0
  kNegative,      ///< must be >= 0
  kOutOfRange,    ///< outside a documented interval
  kOrdering,      ///< violates an ordering between fields (e.g. F_s < F_c)
  kInvalidInput,  ///< malformed input data (sizes, monotonicity)
  kNotConverged,  ///< an iterative computation did not converge
};

/// Result of a validation: ok, or the offending field and the rule it broke.
class Status {
 public:
  constexpr Status() = default;

  static constexpr Status ok() { return Status{}; }
  /// @param field dotted field name, a string literal (e.g. "positive.f_s")
  /// @param rule  human-readable rule, a string literal (e.g. "must be >= f_c")
  static constexpr Status error(StatusCode code, const char* field, const char* rule) {
    return Status{code, field, rule};
  }

  constexpr bool is_ok() const { return code_ == StatusCode::kOk; }
  constexpr explicit operator bool() const { return is_ok(); }
  constexpr StatusCode code() const { return code_; }
  constexpr const char* field() const { return field_; }
  constexpr const char* rule() const { return rule_; }

 private:
  constexpr Status(StatusCode code, const char* field, const char* rule)
      : code_(code), field_(field), rule_(rule) {}

  StatusCode code_ = StatusCode::kOk;
  const char* field_ = "";
  const char* rule_ = "";
};

/// Name of a status code, for messages.
constexpr const char* to_string(StatusCode code) {
  switch (code) {
    case StatusCode::kOk: return "ok";
    case StatusCode::kNotFinite: return "not finite";
    case StatusCode::kNotPositive: return "not positive";
    case StatusCode::kNegative: return "negative";
    case StatusCode::kOutOfRange: return "out of range";
    case StatusCode::kOrdering: return "ordering violated";
    case StatusCode::kInvalidInput: return "invalid input";
    case StatusCode::kNotConverged: return "not converged";
  }
  return "unknown";
}

namespace check {

// Small helpers so that validate() bodies read as a list of rules. Each returns
// ok or the error for `field`; chain them with EHCTL_RETURN_IF_ERROR.

template <typename T>
Status finite(T value, const char* field) {
  return std::isfinite(value) ? Status::ok()
                              : Status::error(StatusCode::kNotFinite, field, "must be finite");
}

template <typename T>
Status positive(T value, const char* field) {
  if (!std::isfinite(value)) return Status::error(StatusCode::kNotFinite, field, "must be finite");
  return value > T(0) ? Status::ok()
                      : Status::error(StatusCode::kNotPositive, field, "must be > 0");
}

template <typename T>
Status non_negative(T value, const char* field) {
  if (!std::isfinite(value)) return Status::error(StatusCode::kNotFinite, field, "must be finite");
  return value >= T(0) ? Status::ok()
                       : Status::error(StatusCode::kNegative, field, "must be >= 0");
}

}  // namespace check
}  // namespace ehctl

/// Field name "positive.<name>" or "negative.<name>" for a direction branch, as a
/// string literal (no allocation): `EHCTL_BRANCH_FIELD(is_positive, "f_c")`.
#define EHCTL_BRANCH_FIELD(is_positive, name) ((is_positive) ? "positive." name : "negative." name)

/// Return early from a function returning Status when `expr` is not ok.
#define EHCTL_RETURN_IF_ERROR(expr)        \
  do {                                     \
    const ::ehctl::Status ehctl_s_ = expr; \
    if (!ehctl_s_.is_ok()) return ehctl_s_; \
  } while (false)
