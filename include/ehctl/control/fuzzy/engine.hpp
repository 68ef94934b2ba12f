#pragma once
/// @file
/// Mamdani and Sugeno inference engine with fixed capacities, built at setup time.
///
/// For inputs x (each clamped to its universe) one evaluation computes
///
///   fuzzify:    μ_ik = μ_Aik(x_i)                      for every input term
///   activate:   h_r  = w_r · (μ_r,0 ∧ μ_r,1 ∧ ...)     ∧ = AND t-norm (min | product),
///                                                      or the OR s-norm (max | probor)
///   Mamdani:    implicate each fired rule's consequent with h_r (min: clip, prod:
///               scale), aggregate (max | sum | probor), defuzzify (centroid |
///               bisector | mom | som | lom) over the output universe, or the output's
///               fallback value when no rule fired;
///   Sugeno:     out_j = Σ_r h_r·z_r(x) / Σ_r h_r (wtaver) or Σ_r h_r·z_r(x) (wtsum).
///
/// Which defuzzification runs is decided per output at construction (docs/fuzzy.md):
/// the closed form for an ordered partition of trimf / trapmf terms with max and
/// centroid (partition_centroid.hpp), the exact piecewise-linear centroid otherwise
/// (exact_centroid.hpp), and for curved terms, sum / probor or the other methods the
/// certified defuzzifier (defuzzify.hpp), whose proven bound comes back in
/// `Evaluation::error_bound`.
///
/// Real-time contract: `evaluate()` and `activate()` are const, allocate nothing,
/// throw nothing and do no I/O; scratch lives on the stack in fixed-size arrays.
/// Rules are compiled at construction into slots of a membership table and grouped
/// by the terms of inputs 0 and 1, so that an AND rule whose key antecedents do not
/// fire is never visited (with a t-norm, μ = 0 makes h = 0, which changes no max).
/// Two-input partitions of trimf / trapmf terms fire only the cells around the inputs
/// (partition_rules.hpp; `Params::fast_path` turns both fast paths off, the general
/// path gives the same results to rounding). The 7×7 PD table takes both, about four
/// times faster than the general path (bench/fuzzy_bench; the figures are in
/// docs/tuning-notes.md "Measurements").
/// A non-finite input gives NaN outputs and `fault == kNonFiniteInput` (the engine has
/// no state to hold; controllers built on it hold their last command).
///
/// @code
///   using Engine = ehctl::control::fuzzy::Engine<double, 2, 1, 7, 49>;
///   Engine::Params p;
///   p.add_input(error);  p.add_input(error_rate);  p.add_output(command);
///   p.add_rule(Engine::RuleType::make({0, 0}, {0}));  // ...
///   const Engine engine(p);            // check engine.status()
///   const auto result = engine.evaluate({e, de});
///   const double u = result.outputs[0];
/// @endcode

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "ehctl/control/fuzzy/defuzzify.hpp"
#include "ehctl/control/fuzzy/exact_centroid.hpp"
#include "ehctl/control/fuzzy/norms.hpp"
#include "ehctl/control/fuzzy/partition_centroid.hpp"
#include "ehctl/control/fuzzy/partition_rules.hpp"
#include "ehctl/control/fuzzy/rule.hpp"
#include "ehctl/control/fuzzy/sugeno.hpp"
#include "ehctl/control/fuzzy/term.hpp"
#include "ehctl/control/fuzzy/term_bounds.hpp"
#include "ehctl/control/fuzzy/variable.hpp"
#include "ehctl/core/status.hpp"

namespace ehctl::control::fuzzy {

/// MATLAB's Type: Mamdani (fuzzy consequents, defuzzified) or Sugeno (functions of the
/// inputs as consequents, averaged).
enum class SystemType : std::uint8_t { kMamdani, kSugeno };

enum class EvaluationFault : std::uint8_t {
  kNone = 0,
  kNonFiniteInput,  ///< an input was NaN or infinite: outputs are NaN
  kInvalidEngine,   ///< the Params did not validate: outputs are NaN
};

template <typename T, std::size_t MaxInputs, std::size_t MaxOutputs, std::size_t MaxTerms,
          std::size_t MaxRules>
class Engine {
  static_assert(MaxInputs >= 1 && MaxOutputs >= 1 && MaxRules >= 1, "capacities must be >= 1");
  static_assert(MaxOutputs <= 32, "Evaluation::defaulted is a 32-bit mask");
  static_assert(MaxRules < 65535 && MaxInputs * (2 * MaxTerms + 2) < 65535,
                "rule buckets and membership slots are 16-bit");

 public:
  using Scalar = T;
  using VariableType = Variable<T, MaxTerms>;
  using RuleType = Rule<T, MaxInputs, MaxOutputs>;
  using Inputs = std::array<T, MaxInputs>;
  using Outputs = std::array<T, MaxOutputs>;
  /// α_jk: the clip level of term k of output j after aggregation.
  using Activations = std::array<std::array<T, MaxTerms>, MaxOutputs>;
  using SugenoTermType = SugenoTerm<T, MaxInputs>;

  static constexpr std::size_t kMaxInputs = MaxInputs;
  static constexpr std::size_t kMaxOutputs = MaxOutputs;
  static constexpr std::size_t kMaxTerms = MaxTerms;
  static constexpr std::size_t kMaxRules = MaxRules;

  /// The fuzzy system: variables, rules and methods. Plain data, filled at setup.
  struct Params {
    std::size_t input_count = 0;
    std::size_t output_count = 0;
    std::size_t rule_count = 0;
    std::array<VariableType, MaxInputs> inputs{};
    std::array<VariableType, MaxOutputs> outputs{};
    std::array<RuleType, MaxRules> rules{};
    TNorm conjunction = TNorm::kMinimum;  ///< AND
    SNorm disjunction = SNorm::kMaximum;  ///< OR
    Implication implication = Implication::kMinimum;
    Aggregation aggregation = Aggregation::kMaximum;
    /// Mamdani: centroid, bisector, mom, som, lom; Sugeno: weighted average or sum.
    Defuzzification defuzzification = Defuzzification::kCentroid;
    SystemType type = SystemType::kMamdani;
    /// Sugeno only: the consequent terms of each output (outputs[j].term_count of them;
    /// outputs[j].terms is unused).
    std::array<std::array<SugenoTermType, MaxTerms>, MaxOutputs> sugeno_terms{};
    /// Curved or non-max Mamdani outputs: the bound sought on the output's error, as a
    /// fraction of the output range (defuzzify.hpp).
    T tolerance = T(sizeof(T) >= sizeof(double) ? 1e-9 : 1e-5);
    /// Use the closed-form fast paths where their preconditions hold (see the file
    /// comment); false forces the general path everywhere (same results to rounding).
    bool fast_path = true;

    Status add_input(const VariableType& v) {
      if (input_count >= MaxInputs)
        return Status::error(StatusCode::kOutOfRange, "inputs", "more inputs than MaxInputs");
      inputs[input_count++] = v;
      return Status::ok();
    }
    Status add_output(const VariableType& v) {
      if (output_count >= MaxOutputs)
        return Status::error(StatusCode::kOutOfRange, "outputs", "more outputs than MaxOutputs");
      outputs[output_count++] = v;
      return Status::ok();
    }
    /// Sugeno: append a consequent term to output `j` (added with add_output first).
    Status add_sugeno_term(std::size_t j, const SugenoTermType& t) {
      if (j >= output_count || outputs[j].term_count >= MaxTerms)
        return Status::error(StatusCode::kOutOfRange, "outputs.terms", "no such output or full");
      sugeno_terms[j][outputs[j].term_count++] = t;
      return Status::ok();
    }
    Status add_rule(const RuleType& r) {
      if (rule_count >= MaxRules)
        return Status::error(StatusCode::kOutOfRange, "rules", "more rules than MaxRules");
      rules[rule_count++] = r;
      return Status::ok();
    }

    static Status range_valid(const VariableType& v, bool allow_point) {
      if (!(std::isfinite(v.minimum) && std::isfinite(v.maximum)))
        return Status::error(StatusCode::kNotFinite, "range", "must be finite");
      if (!(v.minimum < v.maximum || (allow_point && v.minimum == v.maximum)))
        return Status::error(StatusCode::kOrdering, "range", "minimum must be < maximum");
      if (std::isinf(v.default_value))
        return Status::error(StatusCode::kNotFinite, "default_value", "must be finite or NaN");
      return Status::ok();
    }

    Status validate() const {
      if (input_count < 1 || input_count > MaxInputs)
        return Status::error(StatusCode::kOutOfRange, "input_count", "must be in 1..MaxInputs");
      if (output_count < 1 || output_count > MaxOutputs)
        return Status::error(StatusCode::kOutOfRange, "output_count", "must be in 1..MaxOutputs");
      if (rule_count > MaxRules)
        return Status::error(StatusCode::kOutOfRange, "rule_count", "must be <= MaxRules");
      for (std::size_t i = 0; i < input_count; ++i) {
        // An input without terms (MATLAB allows it; no rule may use it) needs a range only.
        if (inputs[i].term_count == 0) {
          EHCTL_RETURN_IF_ERROR(range_valid(inputs[i], false));
          continue;
        }
        EHCTL_RETURN_IF_ERROR(inputs[i].validate());
      }
      const bool sugeno = type == SystemType::kSugeno;
      const bool sugeno_method = defuzzification == Defuzzification::kWeightedAverage ||
                                 defuzzification == Defuzzification::kWeightedSum;
      if (sugeno != sugeno_method)
        return Status::error(StatusCode::kInvalidInput, "defuzzification",
                             "wtaver / wtsum are for Sugeno systems only, and only they");
      if (!(tolerance > T(0)))
        return Status::error(StatusCode::kNotPositive, "tolerance", "must be > 0");
      for (std::size_t j = 0; j < output_count; ++j) {
        if (!sugeno) {
          EHCTL_RETURN_IF_ERROR(outputs[j].validate());
          continue;
        }
        // A Sugeno range only gives the value when no rule fires: it may be one point.
        EHCTL_RETURN_IF_ERROR(range_valid(outputs[j], true));
        if (outputs[j].term_count == 0 || outputs[j].term_count > MaxTerms)
          return Status::error(StatusCode::kOutOfRange, "terms", "need 1..MaxTerms terms");
        for (std::size_t k = 0; k < outputs[j].term_count; ++k)
          EHCTL_RETURN_IF_ERROR(sugeno_terms[j][k].validate());
      }
      for (std::size_t r = 0; r < rule_count; ++r) {
        const RuleType& rule = rules[r];
        if (!(rule.weight >= T(0) && rule.weight <= T(1)))
          return Status::error(StatusCode::kOutOfRange, "rules.weight", "must be in [0, 1]");
        for (std::size_t i = 0; i < input_count; ++i) {
          const int k = rule.antecedent[i];
          if (k != RuleType::kAny && (k < 0 || k >= static_cast<int>(inputs[i].term_count)))
            return Status::error(StatusCode::kOutOfRange, "rules.antecedent",
                                 "term index must be kAny or in 0..term_count-1");
        }
        for (std::size_t j = 0; j < output_count; ++j) {
          const int k = rule.consequent[j];
          if (k != RuleType::kNone && (k < 0 || k >= static_cast<int>(outputs[j].term_count)))
            return Status::error(StatusCode::kOutOfRange, "rules.consequent",
                                 "term index must be kNone or in 0..term_count-1");
        }
      }
      return Status::ok();
    }
  };

  struct Evaluation {
    Outputs outputs{};
    EvaluationFault fault = EvaluationFault::kNone;
    std::uint32_t defaulted = 0;  ///< bit j: no rule fired for output j (fallback used)
    /// |outputs[j] − exact| <= error_bound[j] (rounding aside): 0 for the closed forms
    /// (piecewise-linear max centroid, Sugeno), the quadrature's proven bound otherwise.
    Outputs error_bound{};
    /// bit j: the bound of output j is not proven (defuzzify.hpp says when).
    std::uint32_t uncertified = 0;
    bool ok() const { return fault == EvaluationFault::kNone && defaulted == 0; }
  };

  explicit Engine(const Params& params) : params_(params), status_(params.validate()) {
    if (status_) {
      compile();
      compile_fast();
    }
  }

  const Params& params() const { return params_; }
  Status status() const { return status_; }
  std::size_t input_count() const { return params_.input_count; }
  std::size_t output_count() const { return params_.output_count; }
  /// Whether fuzzification and rule firing take the partition fast path.
  bool fast_rules() const { return fast_rules_; }
  /// Whether output `j`'s centroid is taken in closed form (PartitionCentroid).
  bool fast_centroid(std::size_t j) const {
    // (j % MaxOutputs == j here; the modulo lets GCC see the index in bounds.)
    return j < params_.output_count && fast_centroid_[j % MaxOutputs].valid();
  }
  /// The fast paths' precomputed tables (meaningful when fast_rules() / fast_centroid(j)
  /// hold): what PartitionEngine (partition_engine.hpp) runs from.
  const PartitionRules<T, MaxInputs, MaxOutputs, MaxTerms>& partition_rules() const {
    return partition_rules_;
  }
  const PartitionCentroid<T, MaxTerms>& partition_centroid(std::size_t j) const {
    return fast_centroid_[j % MaxOutputs];
  }

  /// Fuzzify and fire the rules: the aggregated clip level of every output term.
  /// Inputs beyond input_count() are ignored. Non-finite inputs or an invalid engine
  /// give all-zero activations and return false.
  bool activate(const Inputs& inputs, Activations& activations) const {
    for (auto& row : activations) row.fill(T(0));
    if (!status_) return false;
    const std::size_t ni = params_.input_count;
    for (std::size_t i = 0; i < ni; ++i)
      if (!std::isfinite(inputs[i])) return false;
    if (fast_rules_) {
      const T x0 = params_.inputs[0].clamp(inputs[0]);
      const T x1 = params_.inputs[1].clamp(inputs[1]);
      if (params_.conjunction == TNorm::kProduct)
        partition_rules_.template fire<Product>(x0, x1, activations);
      else
        partition_rules_.template fire<Minimum>(x0, x1, activations);
      return true;
    }

    std::array<T, MaxInputs * kStride> mu{};  // (zeroed: GCC cannot see every slot set)

    fill_memberships(inputs, mu);
    if (params_.type == SystemType::kSugeno) {
      // Sugeno sums the strengths of the rules that share a consequent.
      fire(mu.data(), [&](std::size_t j, std::size_t k, T h) { activations[j][k] += h; });
    } else {
      fire(mu.data(), [&](std::size_t j, std::size_t k, T h) {
        if (h > activations[j][k]) activations[j][k] = h;
      });
    }
    return true;
  }

  Evaluation evaluate(const Inputs& inputs) const {
    Evaluation result;
    Activations activations;
    if (params_.type == SystemType::kMamdani && params_.aggregation != Aggregation::kMaximum &&
        status_) {
      return evaluate_per_rule(inputs);
    }
    if (!activate(inputs, activations)) {
      result.fault = status_ ? EvaluationFault::kNonFiniteInput : EvaluationFault::kInvalidEngine;
      result.outputs.fill(std::numeric_limits<T>::quiet_NaN());
      return result;
    }
    result.outputs.fill(std::numeric_limits<T>::quiet_NaN());
    if (params_.type == SystemType::kSugeno) {
      evaluate_sugeno(inputs, activations, result);
      return result;
    }
    for (std::size_t j = 0; j < params_.output_count; ++j) {
      const VariableType& var = params_.outputs[j];
      if (!linear_centroid_[j % MaxOutputs]) {
        std::array<ImpliedSet<T>, MaxTerms> sets;
        std::size_t count = 0;
        for (std::size_t k = 0; k < var.term_count; ++k)
          if (activations[j][k] > T(0))
            sets[count++] = ImpliedSet<T>{&var.terms[k], &bounds_[j][k], activations[j][k]};
        finish_output<MaxTerms>(j, sets.data(), count, result);
        continue;
      }
      if (fast_centroid_[j].valid()) {
        const CentroidResult<T> c = fast_centroid_[j].evaluate(activations[j].data());
        if (c.area > T(0)) {
          result.outputs[j] = c.value;
        } else {
          result.outputs[j] = var.fallback();
          result.defaulted |= std::uint32_t(1) << j;
        }
        continue;
      }
      std::array<ImpliedTerm<T>, MaxTerms> shapes;
      std::size_t count = 0;
      for (std::size_t k = 0; k < var.term_count; ++k) {
        const T h = activations[j][k];
        if (h > T(0)) shapes[count++] = ImpliedTerm<T>::make(var.terms[k], h, params_.implication);
      }
      const CentroidResult<T> c =
          exact_centroid<T, MaxTerms>(shapes.data(), count, var.minimum, var.maximum);
      if (c.area > T(0)) {
        result.outputs[j] = c.value;
      } else {
        result.outputs[j] = var.fallback();
        result.defaulted |= std::uint32_t(1) << j;
      }
    }
    return result;
  }

 private:
  void fill_memberships(const Inputs& inputs, std::array<T, MaxInputs * (2 * MaxTerms + 2)>& mu) const {
    for (std::size_t i = 0; i < params_.input_count; ++i) {
      const VariableType& var = params_.inputs[i];
      const T x = var.clamp(inputs[i]);
      T* m = mu.data() + i * kStride;
      for (std::size_t k = 0; k < var.term_count; ++k) m[k] = var.terms[k].membership(x);
      if (has_negation_)
        for (std::size_t k = 0; k < var.term_count; ++k) m[MaxTerms + k] = T(1) - m[k];
      m[kOneSlot] = T(1);
      m[kZeroSlot] = T(0);
    }
  }

  template <typename Sink>
  void fire(const T* mu, Sink&& sink) const {
    if (params_.conjunction == TNorm::kProduct)
      fire_all<Product>(mu, sink);
    else
      fire_all<Minimum>(mu, sink);
  }

  // Output j from its implied sets: the certified defuzzifier (defuzzify.hpp).
  template <std::size_t MaxSets>
  void finish_output(std::size_t j, const ImpliedSet<T>* sets, std::size_t count,
                     Evaluation& result) const {
    const VariableType& var = params_.outputs[j];
    typename Defuzzifier<T, MaxSets>::Problem problem;
    problem.sets = sets;
    problem.count = count;
    problem.lo = var.minimum;
    problem.hi = var.maximum;
    problem.implication = params_.implication;
    problem.aggregation = params_.aggregation;
    problem.method = params_.defuzzification;
    problem.tolerance = params_.tolerance;
    const Defuzzified<T> d = Defuzzifier<T, MaxSets>::run(problem);
    if (d.area > T(0) && std::isfinite(d.value)) {
      result.outputs[j] = d.value;
      result.error_bound[j] = d.error_bound;
      if (!d.certified) result.uncertified |= std::uint32_t(1) << j;
    } else {
      result.outputs[j] = var.fallback();
      result.defaulted |= std::uint32_t(1) << j;
    }
  }

  // Sum and probor aggregate rule by rule (two rules with one consequent count twice).
  Evaluation evaluate_per_rule(const Inputs& inputs) const {
    Evaluation result;
    result.outputs.fill(std::numeric_limits<T>::quiet_NaN());
    for (std::size_t i = 0; i < params_.input_count; ++i)
      if (!std::isfinite(inputs[i])) {
        result.fault = EvaluationFault::kNonFiniteInput;
        return result;
      }
    std::array<T, MaxInputs * kStride> mu{};
    fill_memberships(inputs, mu);
    std::array<std::array<ImpliedSet<T>, MaxRules>, MaxOutputs> sets;
    std::array<std::size_t, MaxOutputs> count{};
    fire(mu.data(), [&](std::size_t j, std::size_t k, T h) {
      if (h > T(0) && count[j] < MaxRules)
        sets[j][count[j]++] = ImpliedSet<T>{&params_.outputs[j].terms[k], &bounds_[j][k], h};
    });
    for (std::size_t j = 0; j < params_.output_count; ++j)
      finish_output<MaxRules>(j, sets[j].data(), count[j], result);
    return result;
  }

  void evaluate_sugeno(const Inputs& inputs, const Activations& activations,
                       Evaluation& result) const {
    std::array<T, MaxInputs> x{};
    for (std::size_t i = 0; i < params_.input_count; ++i) x[i] = params_.inputs[i].clamp(inputs[i]);
    for (std::size_t j = 0; j < params_.output_count; ++j) {
      T num = T(0), den = T(0);
      for (std::size_t k = 0; k < params_.outputs[j].term_count; ++k) {
        const T h = activations[j][k];
        if (h > T(0)) {
          num += h * params_.sugeno_terms[j][k].value(x.data(), params_.input_count);
          den += h;
        }
      }
      if (den > T(0)) {
        result.outputs[j] = params_.defuzzification == Defuzzification::kWeightedSum ? num : num / den;
      } else {
        result.outputs[j] = params_.outputs[j].fallback();
        result.defaulted |= std::uint32_t(1) << j;
      }
    }
  }

  // Membership table layout per input: μ of each term, then 1 − μ (NOT), then the
  // neutral elements of AND (1) and OR (0) that a "don't care" antecedent points at.
  static constexpr std::size_t kStride = 2 * MaxTerms + 2;
  static constexpr std::size_t kOneSlot = 2 * MaxTerms;
  static constexpr std::size_t kZeroSlot = 2 * MaxTerms + 1;

  struct CompiledRule {
    std::array<std::uint16_t, MaxInputs> slot{};
    std::array<std::int8_t, MaxOutputs> consequent{};
    T weight = T(1);
    bool is_or = false;
  };

  // Rules are grouped by the terms of the first two inputs ("grid" key k0·MaxTerms + k1;
  // k0 alone for a one-input system). A rule whose key terms do not fire cannot fire
  // (t-norm with 0), so evaluate() visits only the cells of the fired terms: 4 of 49
  // rules for a partition of unity. OR rules, NOT and "don't care" on a key input go
  // to bucket 0, visited always.
  static constexpr std::size_t kCells = MaxTerms * MaxTerms;
  std::size_t key_inputs() const { return params_.input_count >= 2 ? 2 : 1; }
  std::size_t bucket_of(const RuleType& r) const {
    if (r.connective == Connective::kOr) return 0;
    std::size_t cell = 0;
    for (std::size_t i = 0; i < key_inputs(); ++i) {
      if (r.negated[i] || r.antecedent[i] == RuleType::kAny) return 0;
      cell = cell * MaxTerms + static_cast<std::size_t>(r.antecedent[i]);
    }
    return cell + 1;
  }

  void compile() {
    const std::size_t ni = params_.input_count;
    // Counting sort into buckets (stable; max aggregation does not depend on order).
    bucket_begin_.fill(0);
    for (std::size_t r = 0; r < params_.rule_count; ++r)
      ++bucket_begin_[bucket_of(params_.rules[r]) + 1];
    for (std::size_t b = 1; b < bucket_begin_.size(); ++b) bucket_begin_[b] += bucket_begin_[b - 1];
    std::array<std::uint16_t, kCells + 2> next = bucket_begin_;
    has_negation_ = false;
    for (std::size_t r = 0; r < params_.rule_count; ++r) {
      const RuleType& rule = params_.rules[r];
      CompiledRule& c = compiled_[next[bucket_of(rule)]++];
      const bool is_or = rule.connective == Connective::kOr;
      for (std::size_t i = 0; i < ni; ++i) {
        const int k = rule.antecedent[i];
        std::size_t slot;
        if (k == RuleType::kAny) {
          slot = is_or ? kZeroSlot : kOneSlot;
        } else {
          slot = static_cast<std::size_t>(k) + (rule.negated[i] ? MaxTerms : 0);
          has_negation_ = has_negation_ || rule.negated[i];
        }
        c.slot[i] = static_cast<std::uint16_t>(i * kStride + slot);
      }
      c.consequent = rule.consequent;
      c.weight = rule.weight;
      c.is_or = is_or;
    }
  }

  template <typename And, typename Sink>
  void fire_all(const T* mu, Sink& sink) const {
    fire_range<And>(bucket_begin_[0], bucket_begin_[1], mu, sink);
    // The fired terms of the key inputs, compacted without branches.
    std::array<std::array<std::uint8_t, MaxTerms>, 2> fired;
    std::array<std::size_t, 2> fired_count{0, 1};
    fired[1][0] = 0;
    for (std::size_t i = 0; i < key_inputs(); ++i) {
      const std::size_t terms = params_.inputs[i].term_count;
      std::size_t n = 0;
      for (std::size_t k = 0; k < terms; ++k) {
        fired[i][n] = static_cast<std::uint8_t>(k);
        n += mu[i * kStride + k] > T(0) ? 1 : 0;
      }
      fired_count[i] = n;
    }
    const std::size_t columns = key_inputs() == 2 ? MaxTerms : 1;
    for (std::size_t p = 0; p < fired_count[0]; ++p)
      for (std::size_t q = 0; q < fired_count[1]; ++q) {
        const std::size_t cell = fired[0][p] * columns + fired[1][q] + 1;
        fire_range<And>(bucket_begin_[cell], bucket_begin_[cell + 1], mu, sink);
      }
  }

  template <typename And, typename Sink>
  void fire_range(std::size_t begin, std::size_t end, const T* mu, Sink& sink) const {
    const std::size_t ni = params_.input_count;
    const std::size_t no = params_.output_count;
    for (std::size_t r = begin; r < end; ++r) {
      const CompiledRule& rule = compiled_[r];
      T h = mu[rule.slot[0]];
      if (!rule.is_or) {
        for (std::size_t i = 1; i < ni; ++i) h = And{}(h, mu[rule.slot[i]]);
      } else if (params_.disjunction == SNorm::kProbabilisticSum) {
        for (std::size_t i = 1; i < ni; ++i) h = ProbabilisticSum{}(h, mu[rule.slot[i]]);
      } else {
        for (std::size_t i = 1; i < ni; ++i) h = Maximum{}(h, mu[rule.slot[i]]);
      }
      h *= rule.weight;
      for (std::size_t j = 0; j < no; ++j) {
        const int k = rule.consequent[j];
        if (k >= 0) sink(j, static_cast<std::size_t>(k), h);
      }
    }
  }

  // Per output: whether the piecewise-linear max centroid applies (exact_centroid.hpp),
  // and every term's bounds for the certified defuzzifier.
  void compile_outputs() {
    const bool mamdani = params_.type == SystemType::kMamdani;
    for (std::size_t j = 0; j < params_.output_count; ++j) {
      bool linear = mamdani && params_.aggregation == Aggregation::kMaximum &&
                    params_.defuzzification == Defuzzification::kCentroid;
      for (std::size_t k = 0; k < params_.outputs[j].term_count && mamdani; ++k) {
        linear = linear && params_.outputs[j].terms[k].piecewise_linear();
        bounds_[j][k] = TermBounds<T>::of(params_.outputs[j].terms[k]);
      }
      linear_centroid_[j] = linear;
    }
  }

  void compile_fast() {
    fast_rules_ = false;
    for (auto& c : fast_centroid_) c = PartitionCentroid<T, MaxTerms>{};
    compile_outputs();
    if (!params_.fast_path) return;
    for (std::size_t j = 0; j < params_.output_count; ++j) {
      if (!linear_centroid_[j]) continue;
      const VariableType& var = params_.outputs[j];
      fast_centroid_[j].build(var.terms.data(), var.term_count, var.minimum, var.maximum,
                              params_.implication);
    }
    if (params_.input_count != 2 || params_.type != SystemType::kMamdani ||
        params_.aggregation != Aggregation::kMaximum)
      return;
    fast_rules_ = partition_rules_.build(params_.inputs[0], params_.inputs[1], params_.rules.data(),
                                         params_.rule_count, params_.output_count);
  }

  Params params_;
  Status status_;
  std::array<CompiledRule, MaxRules> compiled_{};
  std::array<std::uint16_t, kCells + 2> bucket_begin_{};
  bool has_negation_ = false;
  bool fast_rules_ = false;
  PartitionRules<T, MaxInputs, MaxOutputs, MaxTerms> partition_rules_{};
  std::array<PartitionCentroid<T, MaxTerms>, MaxOutputs> fast_centroid_{};
  std::array<bool, MaxOutputs> linear_centroid_{};
  std::array<std::array<TermBounds<T>, MaxTerms>, MaxOutputs> bounds_{};
};

}  // namespace ehctl::control::fuzzy
