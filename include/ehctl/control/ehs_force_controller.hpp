#pragma once
/// @file
/// The EHS force-control computer of paper B (Figs. 10 and 11): from the DAQ sample
/// (chamber and pump pressures, encoder position) and the force command to the
/// proportional valve command. Force is fed back from the pressures only,
/// `F_p = (p1 − p2)·A`; the load cell is never seen.
///
/// Velocity for the friction estimate, from the encoder (position y_k [m]):
///   `v̂_k = (τ_v·v̂_{k−1} + y_k − y_{k−1})/(τ_v + dt)`  (filtered difference).
/// Friction estimate F̂ [N] (paper B §3): none, steady-state LuGre `F_ss(v̂)` (eq. 6,
/// a lookup, no state) or dynamic LuGre (eqs. 1–4, integrated from z = 0 with v̂).
/// Controllers, all on the valve command u ∈ [−1, 1]:
/// - PID (paper B §4.1, eq. 8): `u = PID(F_cmd + F̂ − F_p) + u_ff`, derivative on the
///   measurement, output limits ±1 with anti-windup (control/pid.hpp);
/// - fuzzy (paper B §4.2): `u = fuzzy(e, F̂) + u_ff`, the two-module controller,
///   module 1 taking `e = F_cmd − F_p` and F̂ (control/fuzzy_friction_controller.hpp);
/// - SMC: control/ehs_force_smc.hpp with `F_ref = F_cmd + F̂` and Ḟ_ref = Ḟ_cmd.
/// The command-rate feed-forward (not in paper B; PID and fuzzy get the same one) is
/// the SMC model's opening for the flow that moves the force at the command's rate:
///   `u_ff = w·Q_ff/(K·√(max((p_s − sgn(Q_ff)·p_L)/2, p_min)))`,  Q_ff = C·Ḟ_cmd,
/// C = A/k_L + V0/(2βA) the loaded actuator's compliance (EhsForceSmc::Params).
/// A non-finite input or dt ≤ 0 holds the last command with `fault` set; invalid
/// parameters give 0 with `fault` set (control_output.hpp).
/// step() allocates nothing.
///
/// @code
///   using Chain = ehctl::control::EhsForceController<float>;
///   Chain::Params p = Chain::Params::from_plant(ehctl::plant::EhsParams<float>{});
///   p.type = ehctl::control::EhsControllerType::kFuzzy;
///   p.compensation = ehctl::control::EhsFrictionCompensation::kSteady;
///   const Chain chain(p);
///   auto state = chain.initial_state();
///   const float u = chain.step(state, {f_cmd, f_cmd_rate, p1, p2, p_s, y, 1e-3f}).command;
/// @endcode

#include <cmath>
#include <limits>

#include "ehctl/control/control_output.hpp"
#include "ehctl/control/ehs_force_smc.hpp"
#include "ehctl/control/fuzzy_friction_controller.hpp"
#include "ehctl/control/pid.hpp"
#include "ehctl/core/fields.hpp"
#include "ehctl/core/first_order.hpp"
#include "ehctl/core/status.hpp"
#include "ehctl/friction/lugre.hpp"
#include "ehctl/friction/lugre_steady.hpp"
#include "ehctl/plant/ehs_params.hpp"

namespace ehctl::control {

enum class EhsControllerType : int { kPid = 0, kFuzzy = 1, kSlidingMode = 2 };
enum class EhsFrictionCompensation : int { kNone = 0, kSteady = 1, kDynamic = 2 };

constexpr const char* to_string(EhsControllerType type) {
  switch (type) {
    case EhsControllerType::kPid: return "pid";
    case EhsControllerType::kFuzzy: return "fuzzy";
    case EhsControllerType::kSlidingMode: return "smc";
  }
  return "unknown";
}
constexpr const char* to_string(EhsFrictionCompensation c) {
  switch (c) {
    case EhsFrictionCompensation::kNone: return "none";
    case EhsFrictionCompensation::kSteady: return "steady";
    case EhsFrictionCompensation::kDynamic: return "dynamic";
  }
  return "unknown";
}

/// The chain's parameters, inputs, outputs and state, whichever fuzzy controller it
/// holds (so the calibrated chain takes the same Params as the host's).
template <typename T>
struct EhsForceControllerTypes {
  struct Params {
    EhsControllerType type = EhsControllerType::kPid;
    EhsFrictionCompensation compensation = EhsFrictionCompensation::kSteady;
    T area = T(6.4088e-4);         ///< A [m²] of the pressure-calculated force
    T velocity_filter = T(0.005);  ///< τ_v [s] of the encoder velocity, >= 0
    /// Weight [-] of the command-rate feed-forward PID and fuzzy both get (0 = off, 1 =
    /// the model's): `u_ff = w·x_v(C·Ḟ_cmd)`, the opening the SMC model (smc.*) needs
    /// to move the force at the command's rate. The SMC has Ḟ_ref in its own law.
    T rate_feedforward = T(0);
    friction::LugreParams<T> compensator{};  ///< estimated friction (paper B Table 2)
    typename Pid<T>::Params pid{};
    typename FuzzyFrictionControllerTypes<T>::Params fuzzy{};
    typename EhsForceSmc<T>::Params smc{};

    /// Plant-derived fields (area, SMC model) and the hand-tuned defaults; why these
    /// values: docs/tuning-notes.md, "EHS chain". `ehctl reproduce ehs` replaces the PID
    /// gains by a Ziegler–Nichols relay design (src/sim/ehs_relay_test.hpp).
    static Params from_plant(const plant::EhsParams<T>& plant) {
      Params p;
      p.set_plant_model(plant);
      p.rate_feedforward = T(1);
      p.pid.kp = T(2.5e-4);
      p.pid.ki = T(2.5e-3);
      p.pid.kd = T(0);
      p.pid.derivative_filter = T(0.002);
      p.pid.output_min = T(-1);
      p.pid.output_max = T(1);
      p.pid.anti_windup = AntiWindup::kBackCalculation;
      p.pid.tracking_time = T(0.05);
      p.fuzzy.error_scale = T(2000);
      p.fuzzy.friction_scale = T(2000);
      p.fuzzy.error_rate_scale = T(4e5);
      p.fuzzy.output_scale = T(1);
      p.fuzzy.output_small = T(0.05);
      p.fuzzy.output_medium = T(0.12);
      p.smc.lambda = T(20);
      p.smc.reaching_rate = T(40);
      p.smc.switching_gain = T(200);
      p.smc.boundary_layer = T(100);
      return p;
    }

    /// Copies what the controllers know of the rig from a plant parameter set — the
    /// area of the pressure-calculated force and the SMC's control-oriented model
    /// (EhsForceSmc::Params::set_model) — and leaves every gain alone.
    void set_plant_model(const plant::EhsParams<T>& plant) {
      area = plant.area();
      smc.set_model(plant);
    }

    template <class Self, class Visitor>
    static void visit_fields(Self& self, Visitor& v) {
      static constexpr const char* kPidHidden[] = {"output_min", "output_max", nullptr};
      EHCTL_DERIVED_FIELD(v, self, type, "controller (--controller)", "-");
      EHCTL_DERIVED_FIELD(v, self, compensation, "friction estimate (--friction-comp)", "-");
      EHCTL_DERIVED_FIELD(v, self, area, "A (plant's)", "m^2");
      EHCTL_FIELD(v, self, velocity_filter, "encoder velocity filter time constant", "s",
                  "5 ms, chosen");
      EHCTL_FIELD(v, self, rate_feedforward,
                  "weight of the command-rate feed-forward PID and fuzzy both get: 1 = the "
                  "model's opening for C*dF_cmd/dt, 0 = off",
                  "-", "paper B has none");
      v.section("compensator", "estimated friction, LuGre", self.compensator);
      v.section("pid", "PID, force error [N] -> valve command [-]", self.pid, kPidHidden);
      v.section("fuzzy", "two-module fuzzy (fuzzy_friction_controller.hpp: rule tables)",
                self.fuzzy);
      v.section("smc", "sliding-mode force control (ehs_force_smc.hpp); model from plant.*",
                self.smc);
    }

    Status validate() const {
      EHCTL_RETURN_IF_ERROR(check::positive(area, "area"));
      EHCTL_RETURN_IF_ERROR(check::non_negative(velocity_filter, "velocity_filter"));
      EHCTL_RETURN_IF_ERROR(check::non_negative(rate_feedforward, "rate_feedforward"));
      EHCTL_RETURN_IF_ERROR(compensator.validate());
      EHCTL_RETURN_IF_ERROR(pid.validate());
      EHCTL_RETURN_IF_ERROR(fuzzy.validate());
      return smc.validate();
    }
  };

  struct Input {
    T force_command = T(0);       ///< F_cmd [N]
    T force_command_rate = T(0);  ///< Ḟ_cmd [N/s] (SMC feedforward; 0 if unknown)
    T p1 = T(0), p2 = T(0);       ///< chamber pressures [Pa]
    T supply_pressure = T(0);     ///< pump pressure [Pa]
    T position = T(0);            ///< encoder position [m]
    T dt = T(0);                  ///< [s], > 0
  };
  /// reference = F_cmd, estimate = F̂; and what the loop saw, for logging.
  struct Output : ControlOutput<T> {
    T pressure_force = T(0);  ///< F_p = (p1 − p2)·A [N]
    T velocity = T(0);        ///< v̂ [m/s]
  };

  struct State {
    typename Pid<T>::State pid{};
    typename FuzzyFrictionControllerTypes<T>::State fuzzy{};
    typename EhsForceSmc<T>::State smc{};
    typename friction::Lugre<T>::State lugre{};
    FilteredDifference<T> velocity{};  ///< v̂ [m/s] from the encoder position
    T command = T(0);                  ///< last valid u [-], held on a fault
    unsigned fault_count = 0;          ///< faulted calls (control_output.hpp)
  };
};

/// `Fuzzy`: FuzzyFrictionController<T> (its engines built at construction), or
/// CompiledFuzzyFrictionController<T> for a chain that takes the fuzzy modules as
/// precomputed tables (CompiledEhsForceController below, the ECU image's).
template <typename T, typename Fuzzy = FuzzyFrictionController<T>>
class EhsForceController {
 public:
  using Scalar = T;
  using FuzzyController = Fuzzy;

  using Params = typename EhsForceControllerTypes<T>::Params;
  using Input = typename EhsForceControllerTypes<T>::Input;
  using Output = typename EhsForceControllerTypes<T>::Output;
  using State = typename EhsForceControllerTypes<T>::State;

  explicit EhsForceController(const Params& params)
      : params_(params),
        status_(params.validate()),
        steady_(params.compensator),
        dynamic_(params.compensator),
        pid_(params.pid),
        fuzzy_(params.fuzzy),
        smc_(params.smc) {
    if (status_) status_ = fuzzy_.status();
  }

  /// From a calibration computed elsewhere (`ehctl params ehs --emit-c`): the fuzzy
  /// controller's two modules are given, or what they are constructed from (for
  /// CompiledEhsForceController: their tables, fuzzy/partition_engine.hpp), so
  /// construction runs no fuzzy setup and no double arithmetic; with the modules the
  /// constructor above builds from `params.fuzzy`, it is the same controller, bit for bit.
  template <typename ModuleSource>
  EhsForceController(const Params& params, const ModuleSource& friction_module,
                     const ModuleSource& pd_module)
      : params_(params),
        status_(params.validate()),
        steady_(params.compensator),
        dynamic_(params.compensator),
        pid_(params.pid),
        fuzzy_(params.fuzzy, friction_module, pd_module),
        smc_(params.smc) {
    if (status_) status_ = fuzzy_.status();
  }

  const Params& params() const { return params_; }
  Status status() const { return status_; }
  const Fuzzy& fuzzy() const { return fuzzy_; }
  State initial_state() const { return {}; }

  Output step(State& state, const Input& in) const {
    const T dt = in.dt;
    Output out;
    out.reference = in.force_command;
    if (!status_) return faulted(out, state);
    if (!(dt > T(0)) || !std::isfinite(dt) || !std::isfinite(in.force_command) ||
        !std::isfinite(in.force_command_rate) || !std::isfinite(in.p1) || !std::isfinite(in.p2) ||
        !std::isfinite(in.supply_pressure) || !std::isfinite(in.position)) {
      out.command = state.command;
      out.velocity = state.velocity.rate;
      return faulted(out, state);
    }
    const T v = state.velocity.step(in.position, params_.velocity_filter, dt);

    T estimate = T(0);
    switch (params_.compensation) {
      case EhsFrictionCompensation::kNone: break;
      case EhsFrictionCompensation::kSteady: estimate = steady_.force({}, v); break;
      case EhsFrictionCompensation::kDynamic:
        estimate = dynamic_.force(state.lugre, v);
        dynamic_.step(state.lugre, v, dt);
        break;
    }
    const T force = (in.p1 - in.p2) * params_.area;

    const auto& model = params_.smc;
    const T feedforward = params_.rate_feedforward *
                          model.opening_for_flow(model.compliance() * in.force_command_rate,
                                                 in.p1 - in.p2, in.supply_pressure);
    T u = state.command;
    switch (params_.type) {
      case EhsControllerType::kPid:
        u = clamp(pid_.step(state.pid, {in.force_command + estimate, force, dt}).command +
                      feedforward,
                  T(-1), T(1));
        break;
      case EhsControllerType::kFuzzy:
        u = clamp(fuzzy_.step(state.fuzzy, {in.force_command - force, estimate, dt}).command +
                      feedforward,
                  T(-1), T(1));
        break;
      case EhsControllerType::kSlidingMode: {
        typename EhsForceSmc<T>::Input s;
        s.force_reference = in.force_command + estimate;
        s.force_reference_rate = in.force_command_rate;
        s.force = force;
        s.load_pressure = in.p1 - in.p2;
        s.supply_pressure = in.supply_pressure;
        s.dt = dt;
        u = smc_.step(state.smc, s).command;
        break;
      }
    }
    state.command = u;
    out.command = u;
    out.estimate = estimate;
    out.pressure_force = force;
    out.velocity = v;
    return out;
  }

 private:
  Params params_;
  Status status_;
  friction::LugreSteady<T> steady_;
  friction::Lugre<T> dynamic_;
  Pid<T> pid_;
  Fuzzy fuzzy_;
  EhsForceSmc<T> smc_;
};

using EhsForceControllerd = EhsForceController<double>;
using EhsForceControllerf = EhsForceController<float>;

/// The chain with the fuzzy modules from precomputed tables: the ECU image's
/// (examples/ecu_m4f/ehs_fuzzy.cpp), built with the calibration constructor.
template <typename T>
using CompiledEhsForceController = EhsForceController<T, CompiledFuzzyFrictionController<T>>;

}  // namespace ehctl::control
