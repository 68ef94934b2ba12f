#pragma once
/// @file
/// A two-input, one-output Mamdani system that runs only the engine's fast path
/// (engine.hpp): partition rule firing (partition_rules.hpp) and the closed-form
/// centroid (partition_centroid.hpp), from the tables an Engine precomputed. It gives
/// that Engine's evaluate() bit for bit and has none of its setup: tables_of() reads the
/// tables out of an Engine built on the host, a generated calibration carries them to
/// the target as constants (`ehctl params ehs --emit-c`), and the constructor copies
/// them (the centroid tables are set up in double, which a single-precision FPU would
/// emulate in software). Only the fast path's code is linked: no rule compiler, no
/// general defuzzifier, no curved membership functions.
///
/// @code
///   using Module = ehctl::control::fuzzy::PartitionEngine<float, 7>;
///   Module::Tables tables;                          // host: from a built Engine
///   if (!Module::tables_of(engine, tables)) { /* not on the fast path */ }
///   const Module module(tables);                    // target: from the constants
///   const float u = module.evaluate({e, de}).outputs[0];
/// @endcode

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "ehctl/control/fuzzy/engine.hpp"
#include "ehctl/control/fuzzy/norms.hpp"
#include "ehctl/control/fuzzy/partition_centroid.hpp"
#include "ehctl/control/fuzzy/partition_rules.hpp"
#include "ehctl/core/status.hpp"

namespace ehctl::control::fuzzy {

template <typename T, std::size_t MaxTerms>
class PartitionEngine {
 public:
  using Scalar = T;
  using Rules = PartitionRules<T, 2, 1, MaxTerms>;
  using Centroid = PartitionCentroid<T, MaxTerms>;
  using Inputs = std::array<T, 2>;
  using Outputs = std::array<T, 1>;

  /// Everything evaluate() reads, as plain data.
  struct Tables {
    std::array<T, 2> input_minimum{}, input_maximum{};  ///< universes the inputs are clamped to
    T fallback = T(0);                                   ///< the output when no rule fires
    TNorm conjunction = TNorm::kMinimum;                 ///< AND of the rules
    typename Rules::Tables rules{};
    typename Centroid::Tables centroid{};
  };

  /// As Engine::Evaluation (the closed forms have no error bound).
  struct Evaluation {
    Outputs outputs{};
    EvaluationFault fault = EvaluationFault::kNone;
    std::uint32_t defaulted = 0;  ///< 1: no rule fired (fallback used)
    bool ok() const { return fault == EvaluationFault::kNone && defaulted == 0; }
  };

  /// The tables of `engine` (two inputs, one output); false, with `out` untouched, when
  /// the engine is invalid or does not take both fast paths (fast_rules(),
  /// fast_centroid(0)), since then its results are not the closed forms'.
  template <std::size_t MaxRules>
  static bool tables_of(const Engine<T, 2, 1, MaxTerms, MaxRules>& engine, Tables& out) {
    if (!engine.status() || engine.input_count() != 2 || engine.output_count() != 1 ||
        !engine.fast_rules() || !engine.fast_centroid(0))
      return false;
    const auto& p = engine.params();
    Tables t;
    for (std::size_t i = 0; i < 2; ++i) {
      t.input_minimum[i] = p.inputs[i].minimum;
      t.input_maximum[i] = p.inputs[i].maximum;
    }
    t.fallback = p.outputs[0].fallback();
    t.conjunction = p.conjunction;
    t.rules = engine.partition_rules().tables();
    t.centroid = engine.partition_centroid(0).tables();
    out = t;
    return true;
  }

  /// From tables (tables_of() on the host, or a calibration's constants): copies them,
  /// checks that every index they hold is in range, no arithmetic.
  explicit PartitionEngine(const Tables& tables)
      : input_minimum_(tables.input_minimum),
        input_maximum_(tables.input_maximum),
        fallback_(tables.fallback),
        conjunction_(tables.conjunction),
        rules_(tables.rules),
        centroid_(tables.centroid),
        status_(check(tables)) {}

  Status status() const { return status_; }

  /// Engine::evaluate() of the engine the tables came from, bit for bit: inputs clamped
  /// to their universes, a non-finite input gives NaN with kNonFiniteInput, no fired
  /// rule the fallback with `defaulted` set.
  Evaluation evaluate(const Inputs& inputs) const {
    Evaluation result;
    result.outputs.fill(std::numeric_limits<T>::quiet_NaN());
    if (!status_) {
      result.fault = EvaluationFault::kInvalidEngine;
      return result;
    }
    if (!(std::isfinite(inputs[0]) && std::isfinite(inputs[1]))) {
      result.fault = EvaluationFault::kNonFiniteInput;
      return result;
    }
    const T x0 = clamp(inputs[0], 0);
    const T x1 = clamp(inputs[1], 1);
    typename Rules::Activations activations;
    for (auto& row : activations) row.fill(T(0));
    if (conjunction_ == TNorm::kProduct)
      rules_.template fire<Product>(x0, x1, activations);
    else
      rules_.template fire<Minimum>(x0, x1, activations);
    const CentroidResult<T> c = centroid_.evaluate(activations[0].data());
    if (c.area > T(0)) {
      result.outputs[0] = c.value;
    } else {
      result.outputs[0] = fallback_;
      result.defaulted = 1;
    }
    return result;
  }

 private:
  // As Variable::clamp.
  T clamp(T x, std::size_t i) const {
    const T lo = input_minimum_[i], hi = input_maximum_[i];
    return x < lo ? lo : (x > hi ? hi : x);
  }

  // Tables that did not come from tables_of() could index past the arrays: refuse them.
  static Status check(const Tables& t) {
    for (std::size_t i = 0; i < 2; ++i)
      if (!(std::isfinite(t.input_minimum[i]) && std::isfinite(t.input_maximum[i]) &&
            t.input_minimum[i] < t.input_maximum[i]))
        return Status::error(StatusCode::kOrdering, "input range", "finite, minimum < maximum");
    if (!std::isfinite(t.fallback))
      return Status::error(StatusCode::kNotFinite, "fallback", "must be finite");
    const auto& r = t.rules;
    if (!(r.window == 2 || r.window == 3) || r.outputs != 1)
      return Status::error(StatusCode::kInvalidInput, "rules", "not a partition's rule table");
    for (const auto& in : r.inputs)
      if (in.last_first + r.window > MaxTerms)
        return Status::error(StatusCode::kOutOfRange, "rules.last_first", "past the terms");
    for (const auto& cell : r.cells)
      if (cell.term[0] >= MaxTerms)
        return Status::error(StatusCode::kOutOfRange, "rules.cells", "no such output term");
    const auto& c = t.centroid;
    if (!c.valid || c.count > MaxTerms || c.pair_count > MaxTerms || c.triple_count > MaxTerms)
      return Status::error(StatusCode::kInvalidInput, "centroid", "not a partition's centroid");
    for (std::size_t i = 0; i < c.pair_count; ++i)
      if (c.pair[i].left >= MaxTerms || c.pair[i].right >= MaxTerms)
        return Status::error(StatusCode::kOutOfRange, "centroid.pair", "no such term");
    for (std::size_t i = 0; i < c.triple_count; ++i)
      if (c.triple[i].left >= MaxTerms || c.triple[i].right >= MaxTerms ||
          c.triple[i].middle >= MaxTerms)
        return Status::error(StatusCode::kOutOfRange, "centroid.triple", "no such term");
    return Status::ok();
  }

  std::array<T, 2> input_minimum_, input_maximum_;
  T fallback_;
  TNorm conjunction_;
  Rules rules_;
  Centroid centroid_;
  Status status_;
};

}  // namespace ehctl::control::fuzzy
