#pragma once
/// @file
/// Two-module friction-compensating fuzzy force controller (paper B §4.2), on the
/// exact Mamdani engine of ehctl/control/fuzzy/ (or on its fast path alone, run from
/// tables precomputed elsewhere: CompiledFuzzyFrictionController, for an ECU).
///
///   module 1 (friction):  (e/E, F̂/E_f)          → m      modified error
///   module 2 (PD):        (m, ė_filtered/E_d)    → u_n    normalised command
///   command               u = U · u_n
///
/// with e = F_cmd − F_meas the force error [N] (F_meas the pressure-calculated force
/// (p1 − p2)·A), F̂ the signed estimated friction [N] (the value a PID adds to its
/// setpoint: positive while the piston moves the positive way), ė the error rate
/// [N/s] through a first-order filter `ė_k = (τ·ė_{k−1} + e_k − e_{k−1})/(τ + dt)`,
/// and the gains E (error_scale), E_f (friction_scale), E_d (error_rate_scale),
/// U (output_scale). Each module has seven triangular terms NB NM NS ZE PS PM PB per
/// variable, centred at −1, −2/3, …, 1 with feet at the neighbours' centres (a
/// partition of unity). Inputs are clamped to [−1, 1], so NB and PB act as shoulders.
/// Module 1's output has the same uniform terms on [−4/3, 4/3], so the outer output
/// triangles are whole and a fully fired PB defuzzifies to exactly +1. Module 2's
/// output terms are centred at 0, ±s, ±d, ±1 (s = output_small, d = output_medium,
/// fractions of U; defaults 1/3, 2/3 = uniform), all of half-width
/// h = min(s, d − s, 1 − d), on [−(1 + h), 1 + h]. Mamdani min–max inference, min
/// implication, exact centroid.
///
/// Non-uniform output terms make the PD table a nonlinear gain: along ė = 0 the
/// command rises through (m, u/U) = (1/3, s), (2/3, d), (1, 1). Equal widths keep the
/// centroid a smooth weighted mean of the fired centres. The values the EHS chain uses
/// and why: docs/tuning-notes.md "Two-module fuzzy output terms".
///
/// The paper does not publish its rules; these are ours (index 0..6 = NB..PB).
///
/// Module 1, m(e, F̂): rows e, columns F̂.
///
///          F̂:  NB  NM  NS  ZE  PS  PM  PB
///   e = NB     NB  NB  NB  NB  NM  NS  ZE
///       NM     NB  NB  NB  NM  NS  ZE  PS
///       NS     NB  NB [NB] NS  ZE  PS  PM
///       ZE     NB  NM  NS  ZE  PS  PM  PB
///       PS     NM  NS  ZE  PS [PB] PB  PB
///       PM     NS  ZE  PS  PM  PB  PB  PB
///       PB     ZE  PS  PM  PB  PB  PB  PB
///
/// The base is the saturated index sum e ⊕ F̂, i.e. m ≈ (e + F̂)/E when E_f = E (the
/// pre-compensation a PID gets by adding F̂ to its setpoint); one step more where e
/// and F̂ share a sign (the piston held by friction against the error), visible after
/// saturation in the two bracketed cells. Why: docs/tuning-notes.md "Two-module fuzzy
/// output terms".
///
/// Module 2, u_n(m, ė): rows m, columns ė — the classic diagonal PD table
/// (MacVicar-Whelan): u_n ≈ m + ė/E_d, saturated, so E/E_d plays the role of T_d.
///
///          ė:  NB  NM  NS  ZE  PS  PM  PB
///   m = NB     NB  NB  NB  NB  NM  NS  ZE
///       NM     NB  NB  NB  NM  NS  ZE  PS
///       NS     NB  NB  NM  NS  ZE  PS  PM
///       ZE     NB  NM  NS  ZE  PS  PM  PB
///       PS     NM  NS  ZE  PS  PM  PB  PB
///       PM     NS  ZE  PS  PM  PB  PB  PB
///       PB     ZE  PS  PM  PB  PB  PB  PB
///
/// The derivative is of e, not of m: F̂ switches sign at every reversal, and
/// differentiating it would kick the valve. No kick on the first call after reset
/// (ė = 0). `dt == 0` returns the last command; `dt < 0` or a non-finite input returns
/// the last command with `fault` set, invalid parameters 0 with `fault` set
/// (control_output.hpp). step() allocates nothing.
///
/// @code
///   ehctl::control::FuzzyFrictionControllerf::Params p;
///   p.output_scale = 10.f;  // ±10 V valve command
///   const ehctl::control::FuzzyFrictionControllerf fuzzy(p);   // check fuzzy.status()
///   auto state = fuzzy.initial_state();
///   const float u = fuzzy.step(state, {f_cmd - f_meas, friction_estimate, 1e-3f}).command;
/// @endcode

#include <array>
#include <cmath>
#include <cstdint>

#include "ehctl/control/fuzzy/fuzzy.hpp"
#include "ehctl/control/control_output.hpp"
#include "ehctl/core/fields.hpp"
#include "ehctl/core/first_order.hpp"
#include "ehctl/core/status.hpp"

namespace ehctl::control {

/// The rule tables above, as consequent term indices [row][column] (0 = NB … 6 = PB).
inline constexpr std::int8_t kFuzzyFrictionRules[7][7] = {
    {0, 0, 0, 0, 1, 2, 3}, {0, 0, 0, 1, 2, 3, 4}, {0, 0, 0, 2, 3, 4, 5}, {0, 1, 2, 3, 4, 5, 6},
    {1, 2, 3, 4, 6, 6, 6}, {2, 3, 4, 5, 6, 6, 6}, {3, 4, 5, 6, 6, 6, 6}};
inline constexpr std::int8_t kFuzzyPdRules[7][7] = {
    {0, 0, 0, 0, 1, 2, 3}, {0, 0, 0, 1, 2, 3, 4}, {0, 0, 1, 2, 3, 4, 5}, {0, 1, 2, 3, 4, 5, 6},
    {1, 2, 3, 4, 5, 6, 6}, {2, 3, 4, 5, 6, 6, 6}, {3, 4, 5, 6, 6, 6, 6}};

/// The controller's parameters, inputs, outputs and state, whatever runs its modules
/// (so a calibrated controller takes the same Params as the host's).
template <typename T>
struct FuzzyFrictionControllerTypes {
  struct Params {
    T error_scale = T(500);         ///< E [N]: force error at the edge of the error universe
    T friction_scale = T(500);      ///< E_f [N]: keep = E for m ≈ (e + F̂)/E (see above)
    T error_rate_scale = T(20000);  ///< E_d [N/s]: error rate at the edge; T_d ≈ E/E_d
    T output_scale = T(1);          ///< U [command unit, e.g. normalised spool or V]
    T derivative_filter =
        T(0.005);  ///< τ [s] of the error-rate filter, >= 0 (0 = plain difference)
    /// Centres of module 2's output terms PS and PM as fractions of U (NS, NM mirror
    /// them; PB stays at 1): 0 < output_small < output_medium < 1. The defaults 1/3,
    /// 2/3 make the output terms uniform (u_n ≈ m + ė/E_d); smaller values make the
    /// controller gentle near zero error and keep the full U for big errors.
    T output_small = T(1) / T(3);
    T output_medium = T(2) / T(3);
    fuzzy::TNorm conjunction = fuzzy::TNorm::kMinimum;  ///< AND of both modules

    template <class Self, class Visitor>
    static void visit_fields(Self& self, Visitor& v) {
      constexpr const char* kTuned = "tuned against the load cell (ehs_force_controller.hpp)";
      EHCTL_FIELD(v, self, error_scale, "E, error at universe edge", "N", kTuned);
      EHCTL_FIELD(v, self, friction_scale, "E_f, friction estimate at universe edge", "N",
                  "= E, so m ~ (e + F^)/E");
      EHCTL_FIELD(v, self, error_rate_scale, "E_d, error rate at universe edge", "N/s",
                  "E/E_d = 5 ms ~ T_d, tuned against the load cell (ehs_force_controller.hpp)");
      EHCTL_FIELD(v, self, output_scale, "U, command at output PB", "-",
                  "1, the full valve for big errors");
      EHCTL_FIELD(v, self, output_small, "centre of output PS (NS mirrored) as a fraction of U",
                  "-", "0.05, gentle near zero error, tuned against the load cell");
      EHCTL_FIELD(v, self, output_medium, "centre of output PM (NM mirrored) as a fraction of U",
                  "-", "0.12, tuned against the load cell");
      EHCTL_FIELD(v, self, derivative_filter, "error-rate filter time constant", "s",
                  "5 ms, chosen");
      EHCTL_DERIVED_FIELD(v, self, conjunction, "AND of both modules", "-");
    }

    Status validate() const {
      EHCTL_RETURN_IF_ERROR(check::positive(error_scale, "error_scale"));
      EHCTL_RETURN_IF_ERROR(check::positive(friction_scale, "friction_scale"));
      EHCTL_RETURN_IF_ERROR(check::positive(error_rate_scale, "error_rate_scale"));
      EHCTL_RETURN_IF_ERROR(check::positive(output_scale, "output_scale"));
      EHCTL_RETURN_IF_ERROR(check::non_negative(derivative_filter, "derivative_filter"));
      EHCTL_RETURN_IF_ERROR(check::positive(output_small, "output_small"));
      if (!(output_small < output_medium))
        return Status::error(StatusCode::kOrdering, "output_medium", "must be > output_small");
      if (!(output_medium < T(1)))
        return Status::error(StatusCode::kOutOfRange, "output_medium", "must be < 1");
      return Status::ok();
    }
  };

  struct Input {
    T force_error = T(0);        ///< e [N]
    T friction_estimate = T(0);  ///< F̂ [N]
    T dt = T(0);                 ///< [s]
  };
  /// reference = 0 (the controller is fed the error), estimate = F̂; and module 1's m.
  struct Output : ControlOutput<T> {
    T modified_error = T(0);  ///< module 1 output m (normalised), for logging
  };

  struct State {
    T last_error = T(0);      ///< e_{k−1} [N]
    T error_rate = T(0);      ///< filtered ė [N/s]
    T command = T(0);         ///< last valid output u, held on a fault
    T modified_error = T(0);  ///< m of the last valid output
    bool initialized = false;
    unsigned fault_count = 0;  ///< faulted calls (control_output.hpp)
  };
};

/// `Module`: how the two modules run — the Engine (built from the rule tables above
/// at construction), or fuzzy::PartitionEngine<T, 7> from tables precomputed elsewhere
/// (CompiledFuzzyFrictionController below: an ECU's calibration, no setup there).
template <typename T, typename Module = fuzzy::Engine<T, 2, 1, 7, 49>>
class FuzzyFrictionController {
 public:
  using Scalar = T;
  /// Two inputs, one output, seven terms, 49 rules: the modules' setup.
  using Engine = fuzzy::Engine<T, 2, 1, 7, 49>;
  using ModuleType = Module;

  using Params = typename FuzzyFrictionControllerTypes<T>::Params;
  using Input = typename FuzzyFrictionControllerTypes<T>::Input;
  using Output = typename FuzzyFrictionControllerTypes<T>::Output;
  using State = typename FuzzyFrictionControllerTypes<T>::State;

  explicit FuzzyFrictionController(const Params& params = Params{})
      : params_(params),
        status_(params.validate()),
        friction_module_(module_params(kFuzzyFrictionRules, params.conjunction)),
        pd_module_(module_params(kFuzzyPdRules, params.conjunction, params.output_small,
                                 params.output_medium)) {
    finish_setup();
  }

  /// From modules built elsewhere, or what they are constructed from (for
  /// PartitionEngine: its Tables, e.g. a calibration's, `ehctl params ehs --emit-c`):
  /// with the modules the constructor above builds for `params`, the same controller,
  /// bit for bit; no fuzzy setup runs here.
  template <typename ModuleSource>
  FuzzyFrictionController(const Params& params, const ModuleSource& friction_module,
                          const ModuleSource& pd_module)
      : params_(params),
        status_(params.validate()),
        friction_module_(friction_module),
        pd_module_(pd_module) {
    finish_setup();
  }

  const Params& params() const { return params_; }
  Status status() const { return status_; }
  const Module& friction_module() const { return friction_module_; }
  const Module& pd_module() const { return pd_module_; }
  State initial_state() const { return {}; }
  void reset(State& state) const { state = State{}; }

  Output step(State& state, const Input& in) const {
    const T force_error = in.force_error, friction_estimate = in.friction_estimate, dt = in.dt;
    auto held = [&](bool fault) {
      Output out;
      out.command = state.command;
      out.estimate = friction_estimate;
      out.fault = fault;
      out.modified_error = state.modified_error;
      if (fault) ++state.fault_count;
      return out;
    };
    if (!status_) {
      Output out;
      out.fault = true;
      ++state.fault_count;
      return out;
    }
    if (!(std::isfinite(force_error) && std::isfinite(friction_estimate) && std::isfinite(dt)) ||
        dt < T(0))
      return held(true);
    if (dt == T(0)) return held(false);
    if (!state.initialized) {
      state.last_error = force_error;
      state.error_rate = T(0);
      state.initialized = true;
    }
    const T tau = params_.derivative_filter;
    const T error_rate = filtered_rate_step(state.error_rate, force_error - state.last_error, tau, dt);

    const auto m = friction_module_.evaluate(
        {force_error * inv_error_scale_, friction_estimate * inv_friction_scale_});
    const auto u = pd_module_.evaluate({m.outputs[0], error_rate * inv_error_rate_scale_});
    if (!m.ok() || !u.ok() || !std::isfinite(error_rate))  // e.g. overflow of a huge input
      return held(true);
    state.error_rate = error_rate;
    state.last_error = force_error;
    state.modified_error = m.outputs[0];
    state.command = params_.output_scale * u.outputs[0];
    return held(false);
  }


  /// Seven triangles NB..PB centred at −1, −2/3, …, 1 on the universe [lo, hi].
  static typename Engine::VariableType seven_terms(T lo, T hi) {
    typename Engine::VariableType v{lo, hi};
    for (int k = 0; k < 7; ++k) {
      const T center = T(k - 3) / T(3);
      v.add_term(fuzzy::Term<T>::triangle(center - T(1) / T(3), center, center + T(1) / T(3)));
    }
    return v;
  }

  /// Seven output triangles centred at 0, ±small, ±medium, ±1, all of the same
  /// half-width h = min(small, medium − small, 1 − medium), on the universe ±(1 + h).
  /// Equal widths make the centroid a smooth weighted mean of the fired centres (a
  /// wide outer term would outweigh the narrow inner ones as soon as it fired at all);
  /// h never exceeds a gap, so neighbours overlap at most down to their feet. The
  /// defaults 1/3, 2/3 give the uniform partition on [−4/3, 4/3].
  static typename Engine::VariableType output_terms(T small, T medium) {
    // The defaults take seven_terms' own corners, bit for bit (in float its c ± 1/3
    // differ from these by an ulp, which decides the engine's fast path).
    if (small == T(1) / T(3) && medium == T(2) / T(3))
      return seven_terms(T(-4) / T(3), T(4) / T(3));
    T half = small;
    if (medium - small < half) half = medium - small;
    if (T(1) - medium < half) half = T(1) - medium;
    typename Engine::VariableType v{-(T(1) + half), T(1) + half};
    const T centers[7] = {T(-1), -medium, -small, T(0), small, medium, T(1)};
    for (const T c : centers) v.add_term(fuzzy::Term<T>::triangle(c - half, c, c + half));
    return v;
  }

  /// One module: inputs on [−1, 1], output terms as output_terms(small, medium) (the
  /// defaults: uniform on [−4/3, 4/3]), the 49 rules of `table`.
  static typename Engine::Params module_params(const std::int8_t (&table)[7][7],
                                               fuzzy::TNorm conjunction, T small = T(1) / T(3),
                                               T medium = T(2) / T(3)) {
    typename Engine::Params p;
    p.add_input(seven_terms(T(-1), T(1)));
    p.add_input(seven_terms(T(-1), T(1)));
    p.add_output(output_terms(small, medium));
    for (int row = 0; row < 7; ++row)
      for (int column = 0; column < 7; ++column)
        p.add_rule(Engine::RuleType::make({row, column}, {table[row][column]}));
    p.conjunction = conjunction;
    return p;
  }

 private:
  void finish_setup() {
    if (status_) status_ = friction_module_.status();
    if (status_) status_ = pd_module_.status();
    if (status_) {
      inv_error_scale_ = T(1) / params_.error_scale;
      inv_friction_scale_ = T(1) / params_.friction_scale;
      inv_error_rate_scale_ = T(1) / params_.error_rate_scale;
    }
  }

  Params params_;
  Status status_;
  Module friction_module_;
  Module pd_module_;
  T inv_error_scale_ = T(0);
  T inv_friction_scale_ = T(0);
  T inv_error_rate_scale_ = T(0);
};

using FuzzyFrictionControllerd = FuzzyFrictionController<double>;
using FuzzyFrictionControllerf = FuzzyFrictionController<float>;

/// The controller on modules run from precomputed tables (fuzzy/partition_engine.hpp):
/// what an ECU image links instead of the engine and its setup.
template <typename T>
using CompiledFuzzyFrictionController = FuzzyFrictionController<T, fuzzy::PartitionEngine<T, 7>>;

}  // namespace ehctl::control
