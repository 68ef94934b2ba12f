#pragma once
/// @file
/// The engine's fast path for rule firing (engine.hpp): a two-input system whose input
/// terms, sorted by position, let at most W = 2 (or 3) neighbours be non-zero at any x,
/// with only plain AND rules and at most one per grid cell. An input's interval is
/// located once (a count of term feet <= x) and only the W×W cells around it fire —
/// 4 memberships and 4 rules for a partition of unity, bit for bit the general path's
/// activations (the memberships are computed by the same Term::linear_membership()
/// that Term::membership() calls for these terms).

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "ehctl/control/fuzzy/rule.hpp"
#include "ehctl/control/fuzzy/term.hpp"
#include "ehctl/control/fuzzy/variable.hpp"

namespace ehctl::control::fuzzy {

template <typename T, std::size_t MaxInputs, std::size_t MaxOutputs, std::size_t MaxTerms>
class PartitionRules {
 public:
  using VariableType = Variable<T, MaxTerms>;
  using RuleType = Rule<T, MaxInputs, MaxOutputs>;
  using Activations = std::array<std::array<T, MaxTerms>, MaxOutputs>;

  // An input whose terms, sorted by (a, d), let at most W consecutive ones be non-zero
  // at any x: with k = the number of sorted terms whose a <= x, only sorted terms
  // k−W … k−1 can be (term s is silent from a_s+W on when d_s <= a_s+W, and at d_s
  // itself unless its falling edge is vertical). W = 2 for a partition; W = 3 when
  // corners rounded in float overlap the next-but-one term by an ulp. The memberships
  // are computed by Term::linear_membership(), the code Term::membership() runs for
  // these terms, so they are bit for bit those of the general path.
  struct FastInput {
    std::array<T, MaxTerms> foot{};  // a of the sorted terms, +inf past the end
    std::array<Term<T>, MaxTerms> term{};
    std::array<std::uint8_t, MaxTerms> original{};  // sorted position -> term index
    std::size_t last_first = 0;                      // term_count − W
  };
  // The rule of a grid cell (sorted term of input 0, sorted term of input 1), if any:
  // per output the consequent term and the weight (0 for no rule or no consequent,
  // which makes h = 0 and changes no max).
  struct FastCell {
    std::array<std::uint8_t, MaxOutputs> term{};
    std::array<T, MaxOutputs> weight{};
  };

  /// Everything build() precomputes, as plain data: what a calibration computed on
  /// another machine holds (fuzzy/partition_engine.hpp).
  struct Tables {
    std::size_t window = 0;  ///< W, 0 when build() failed
    std::size_t outputs = 1;
    std::array<FastInput, 2> inputs{};
    std::array<FastCell, MaxTerms * MaxTerms> cells{};
  };

  PartitionRules() = default;
  /// From tables another PartitionRules built (tables()): the same firing, no setup.
  explicit PartitionRules(const Tables& tables) : t_(tables) {}
  const Tables& tables() const { return t_; }

  /// Precompute for inputs 0 and 1 and the rules; false when the conditions above do
  /// not hold (every input term must be a trimf / trapmf).
  bool build(const VariableType& in0, const VariableType& in1, const RuleType* rules,
             std::size_t rule_count, std::size_t output_count) {
    t_.window = 0;
    const VariableType* in[2] = {&in0, &in1};
    for (std::size_t i = 0; i < 2; ++i)
      for (std::size_t k = 0; k < in[i]->term_count; ++k)
        if (!in[i]->terms[k].piecewise_linear()) return false;
    std::size_t window = 0;
    for (std::size_t i = 0; i < 2; ++i) {
      const std::size_t w = build_input(*in[i], t_.inputs[i]);
      if (w == 0) return false;
      window = w > window ? w : window;
    }
    for (std::size_t i = 0; i < 2; ++i) {  // the wider window for both
      if (in[i]->term_count < window) return false;
      t_.inputs[i].last_first = in[i]->term_count - window;
    }
    std::array<std::uint8_t, MaxTerms> sorted0{}, sorted1{};  // term index -> position
    for (std::size_t s = 0; s < in0.term_count; ++s)
      sorted0[t_.inputs[0].original[s]] = static_cast<std::uint8_t>(s);
    for (std::size_t s = 0; s < in1.term_count; ++s)
      sorted1[t_.inputs[1].original[s]] = static_cast<std::uint8_t>(s);
    for (auto& cell : t_.cells) cell = FastCell{};
    std::array<bool, kCells> taken{};
    for (std::size_t r = 0; r < rule_count; ++r) {
      const RuleType& rule = rules[r];
      if (rule.connective != Connective::kAnd) return false;
      for (std::size_t i = 0; i < 2; ++i)
        if (rule.negated[i] || rule.antecedent[i] == RuleType::kAny) return false;
      const std::size_t cell = sorted0[static_cast<std::size_t>(rule.antecedent[0])] * MaxTerms +
                               sorted1[static_cast<std::size_t>(rule.antecedent[1])];
      if (taken[cell]) return false;  // two rules in one cell: the general path
      taken[cell] = true;
      for (std::size_t j = 0; j < output_count; ++j) {
        const int k = rule.consequent[j];
        t_.cells[cell].term[j] = static_cast<std::uint8_t>(k >= 0 ? k : 0);
        t_.cells[cell].weight[j] = k >= 0 ? rule.weight : T(0);
      }
    }
    t_.outputs = MaxOutputs == 1 ? 1 : output_count;
    t_.window = window;
    return true;
  }

  bool valid() const { return t_.window != 0; }

  /// Max-aggregate the firing strengths at (x0, x1), both already clamped to their
  /// universes, into `activations` (zeroed by the caller).
  template <typename And>
  void fire(T x0, T x1, Activations& activations) const {
    if (t_.window == 2)
      fire_window<And, 2>(x0, x1, activations);
    else
      fire_window<And, 3>(x0, x1, activations);
  }

 private:
  static constexpr std::size_t kCells = MaxTerms * MaxTerms;

  // The window W (2 or 3) of an input, 0 when neither holds.
  static std::size_t build_input(const VariableType& var, FastInput& in) {
    const std::size_t n = var.term_count;
    if (n < 2 || n > MaxTerms) return 0;
    std::array<std::size_t, MaxTerms> order;
    for (std::size_t k = 0; k < n; ++k) order[k] = k;
    for (std::size_t i = 1; i < n; ++i)
      for (std::size_t j = i; j > 0; --j) {
        const Term<T>& l = var.terms[order[j - 1]];
        const Term<T>& r = var.terms[order[j]];
        if (!(r.a() < l.a() || (r.a() == l.a() && r.d() < l.d()))) break;
        const std::size_t t = order[j];
        order[j] = order[j - 1];
        order[j - 1] = t;
      }
    auto silent_from = [&](std::size_t w) {
      for (std::size_t s = 0; s + w < n; ++s) {
        const Term<T>& t = var.terms[order[s]];
        const T foot = var.terms[order[s + w]].a();
        if (!(t.d() < foot || (t.d() == foot && t.d() > t.c()))) return false;
      }
      return true;
    };
    const std::size_t window = silent_from(2) ? 2 : (n >= 3 && silent_from(3) ? 3 : 0);
    if (window == 0) return 0;
    in.foot.fill(std::numeric_limits<T>::infinity());
    for (std::size_t s = 0; s < n; ++s) {
      in.term[s] = var.terms[order[s]];
      in.foot[s] = in.term[s].a();
      in.original[s] = static_cast<std::uint8_t>(order[s]);
    }
    in.last_first = n - window;
    return window;
  }

  // The first of the W sorted terms that can be non-zero at x.
  template <std::size_t W>
  static std::size_t first(const FastInput& in, T x) {
    std::size_t n = 0;
    for (std::size_t s = 0; s < MaxTerms; ++s) n += in.foot[s] <= x ? 1 : 0;
    const std::size_t first = n >= W ? n - W : 0;
    return first < in.last_first ? first : in.last_first;
  }


  template <typename And, std::size_t W>
  void fire_window(T x0, T x1, Activations& activations) const {
    const FastInput& in0 = t_.inputs[0];
    const FastInput& in1 = t_.inputs[1];
    const std::size_t s0 = first<W>(in0, x0);
    const std::size_t s1 = first<W>(in1, x1);
    T m0[W], m1[W];
    for (std::size_t w = 0; w < W; ++w) {
      m0[w] = in0.term[s0 + w].linear_membership(x0);
      m1[w] = in1.term[s1 + w].linear_membership(x1);
    }
    const FastCell* cell = &t_.cells[s0 * MaxTerms + s1];
    for (std::size_t p = 0; p < W; ++p)
      for (std::size_t q = 0; q < W; ++q)
        apply(cell[p * MaxTerms + q], And{}(m0[p], m1[q]), activations);
  }

  void apply(const FastCell& cell, T strength, Activations& activations) const {
    for (std::size_t j = 0; j < t_.outputs; ++j) {
      const T h = strength * cell.weight[j];
      T& alpha = activations[j][cell.term[j]];
      alpha = h > alpha ? h : alpha;
    }
  }


  Tables t_{};
};

}  // namespace ehctl::control::fuzzy
