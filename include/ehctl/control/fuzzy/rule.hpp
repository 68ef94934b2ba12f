#pragma once
/// @file
/// A Mamdani rule, built at setup time:
///
///   IF x_0 is A_0 AND/OR x_1 is A_1 ... THEN y_0 is B_0, y_1 is B_1 ...  (weight w)
///
/// firing strength `h = w · (μ_A0(x_0) ∧ μ_A1(x_1) ∧ ...)` with ∧ the system's AND
/// t-norm, or its OR s-norm when `connective == kOr`. An antecedent may be
/// "don't care" (`kAny`, MATLAB's 0: neutral for the connective, i.e. 1 under AND and
/// 0 under OR, so the input is ignored) or negated (`NOT A`: `1 − μ_A`, MATLAB's
/// negative index). A consequent may be `kNone` (the rule says nothing about that
/// output). Term indices are 0-based.
///
/// @code
///   using Rule = ehctl::control::fuzzy::Rule<double, 2, 1>;
///   const Rule r = Rule::make({2, 4}, {3});   // IF e is NS AND de is PS THEN u is ZE
/// @endcode

#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>

namespace ehctl::control::fuzzy {

enum class Connective : std::uint8_t { kAnd, kOr };

template <typename T, std::size_t MaxInputs, std::size_t MaxOutputs>
struct Rule {
  static constexpr int kAny = -1;   ///< antecedent "don't care"
  static constexpr int kNone = -1;  ///< no consequent for this output

  std::array<std::int8_t, MaxInputs> antecedent{};   ///< term index per input, or kAny
  std::array<bool, MaxInputs> negated{};             ///< NOT on that antecedent
  std::array<std::int8_t, MaxOutputs> consequent{};  ///< term index per output, or kNone
  T weight = T(1);                                   ///< in [0, 1]
  Connective connective = Connective::kAnd;

  /// Antecedents and consequents in input/output order; missing trailing entries are
  /// kAny / kNone, surplus ones are ignored (validate() in the engine checks ranges).
  static Rule make(std::initializer_list<int> antecedents, std::initializer_list<int> consequents,
                   T weight = T(1), Connective connective = Connective::kAnd) {
    Rule rule;
    rule.antecedent.fill(static_cast<std::int8_t>(kAny));
    rule.negated.fill(false);
    rule.consequent.fill(static_cast<std::int8_t>(kNone));
    std::size_t i = 0;
    for (int index : antecedents)
      if (i < MaxInputs) rule.antecedent[i++] = static_cast<std::int8_t>(index);
    std::size_t j = 0;
    for (int index : consequents)
      if (j < MaxOutputs) rule.consequent[j++] = static_cast<std::int8_t>(index);
    rule.weight = weight;
    rule.connective = connective;
    return rule;
  }

  /// The same rule with `NOT` on input `input`.
  Rule& negate(std::size_t input) {
    if (input < MaxInputs) negated[input] = true;
    return *this;
  }
};

}  // namespace ehctl::control::fuzzy
