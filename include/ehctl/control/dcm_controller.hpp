#pragma once
/// @file
/// Cascaded position controller of the DC-motor servo ("cascade"): from the encoder
/// angle and the angle reference to the bridge voltage, every 1 ms.
///
///   speed estimate  `ω̂_k = (τ_v·ω̂_{k−1} + θ_k − θ_{k−1})/(τ_v + dt)` (filtered difference),
///   outer loop      `ω* = P(θ* − θ)`, limited to ±`position.output_max` (control/pid.hpp),
///   friction        `T̂_f`: the compensator at ω̂ while moving, at ω* at rest, faded in
///                   over `rest_band` (control/rest_compensation.hpp, unit gains: the
///                   friction is already in shaft coordinates),
///   inner loop      `u = PI(ω* − ω̂) + R/k·T̂_f`, limited to ±U_max with back-calculation
///                   anti-windup; R/k·T̂_f is the voltage whose stall current makes T̂_f.
///
/// The measured current is taken for the log (Output::torque = k·i); no current loop
/// closes at 1 kHz, since the armature's τ_e = L/R ≈ 0.1 ms is far below the tick.
/// Gains: `Params::from_plant` places the poles of the inner loop on the model
/// (docs/models.md, "DC-motor servo"). A non-finite input or dt <= 0 holds the last
/// command with `fault` set; invalid parameters give 0 V with `fault` set
/// (control_output.hpp). step() allocates nothing.
///
/// @code
///   using Servo = ehctl::control::DcmPositionController<float>;
///   const Servo servo(Servo::Params::from_plant(ehctl::plant::DcmParams<float>{}));
///   auto state = servo.initial_state();
///   const float volts = servo.step(state, {theta_ref, theta, current, 1e-3f}).command;
/// @endcode

#include <cmath>
#include <type_traits>

#include "ehctl/control/control_output.hpp"
#include "ehctl/control/pid.hpp"
#include "ehctl/control/rest_compensation.hpp"
#include "ehctl/core/fields.hpp"
#include "ehctl/core/first_order.hpp"
#include "ehctl/core/math.hpp"
#include "ehctl/core/status.hpp"
#include "ehctl/friction/friction_model.hpp"
#include "ehctl/friction/tustin.hpp"
#include "ehctl/plant/dcm_params.hpp"
#include "ehctl/plant/dcm_plant.hpp"

namespace ehctl::control {

template <typename T, typename Compensator = friction::Tustin<T>>
class DcmPositionController {
  static_assert(friction::is_friction_model_v<Compensator>,
                "Compensator must be a friction model");

 public:
  using Scalar = T;

  struct Params {
    bool friction_compensation = true;  ///< --friction-comp on|off
    T resistance = T(2.3);              ///< R [Ω] (plant's)
    T torque_constant = T(0.0235);      ///< k [N·m/A] (plant's)
    T supply_voltage = T(24);           ///< U_max [V] (plant's): the inner loop's limits
    T velocity_filter = T(1e-3);        ///< τ_v [s], >= 0
    T rest_speed = T(1);                ///< |ω̂| below which the shaft counts as at rest [rad/s]
    T rest_band = T(2);                 ///< |ω*| over which the at-rest compensation fades in [rad/s]
    typename Pid<T>::Params position{};  ///< [rad] -> [rad/s]
    typename Pid<T>::Params velocity{};  ///< [rad/s] -> [V]
    typename Compensator::Params compensator{};  ///< estimated friction [N·m] vs [rad/s]

    /// Gains by pole placement on the plant's model (friction neglected):
    /// ω̇ = −ω/τ_m + u/(k·τ_m), so the PI velocity loop's characteristic polynomial is
    /// `τ_m·s² + (1 + kp/k)·s + ki/k`; both poles at −ω_v (critically damped) give
    /// `kp = k·(2·ω_v·τ_m − 1)`, `ki = k·ω_v²·τ_m`. The outer P loop crosses over at
    /// ω_v/4 (`position.kp`), where the inner loop is all but transparent. ω_v =
    /// 2π·30 Hz: below a tenth of the 500 Hz Nyquist frequency, where the hold's half
    /// tick, the difference's half tick and the 1 ms speed filter cost ≈ 21° of phase
    /// (5° + 5° + 11°). The compensator is the plant's nominal friction (a toy plant:
    /// no identification run).
    static Params from_plant(const plant::DcmParams<T>& plant,
                             T velocity_bandwidth = T(2) * kPi<T> * T(30)) {
      Params p;
      p.set_plant_model(plant);
      const T tau = plant.mechanical_time_constant();
      const T k = plant.torque_constant;
      const T w = velocity_bandwidth;
      p.velocity.kp = k * (T(2) * w * tau - T(1));
      p.velocity.ki = k * w * w * tau;
      p.velocity.kd = T(0);
      p.velocity.anti_windup = AntiWindup::kBackCalculation;
      p.velocity.tracking_time = p.velocity.kp / p.velocity.ki;  // T_i of the PI
      p.position.kp = w / T(4);
      p.position.ki = T(0);
      p.position.kd = T(0);
      p.position.output_min = -T(300);  // 30 % of the no-load speed
      p.position.output_max = T(300);
      p.position.anti_windup = AntiWindup::kNone;
      if constexpr (std::is_same_v<Compensator, friction::Tustin<T>>)
        p.compensator = plant::default_dcm_friction<T>();
      return p;
    }

    /// Copies what the controller knows of the motor (R, k, U_max and with it the
    /// inner loop's limits) and leaves every gain alone.
    void set_plant_model(const plant::DcmParams<T>& plant) {
      resistance = plant.resistance;
      torque_constant = plant.torque_constant;
      supply_voltage = plant.supply_voltage;
      velocity.output_min = -plant.supply_voltage;
      velocity.output_max = plant.supply_voltage;
    }

    template <class Self, class Visitor>
    static void visit_fields(Self& self, Visitor& v) {
      static constexpr const char* kLimitsHidden[] = {"output_min", "output_max", nullptr};
      EHCTL_DERIVED_FIELD(v, self, friction_compensation, "friction compensation (--friction-comp)",
                          "-");
      EHCTL_DERIVED_FIELD(v, self, resistance, "R (plant's)", "Ohm");
      EHCTL_DERIVED_FIELD(v, self, torque_constant, "k (plant's)", "N*m/A");
      EHCTL_DERIVED_FIELD(v, self, supply_voltage, "U_max (plant's)", "V");
      EHCTL_FIELD(v, self, velocity_filter, "encoder speed filter time constant", "s",
                  "pole at 1000 rad/s, 5x the speed loop's, chosen (dcm_controller.hpp)");
      EHCTL_FIELD(v, self, rest_speed, "below this |speed| the shaft counts as at rest", "rad/s",
                  "a third of one count per tick, chosen");
      EHCTL_FIELD(v, self, rest_band, "at rest: compensation fades in over this |speed reference|",
                  "rad/s", "the Stribeck speed, chosen");
      v.section("position", "outer loop, P: angle error [rad] -> speed reference [rad/s] "
                "(gains: pole placement, dcm_controller.hpp from_plant)", self.position);
      v.section("velocity", "inner loop, PI: speed error [rad/s] -> voltage [V], limits "
                "+-U_max (gains: pole placement, dcm_controller.hpp from_plant)",
                self.velocity, kLimitsHidden);
      v.section("compensator", "estimated friction torque [N*m] vs speed [rad/s]",
                self.compensator);
    }

    Status validate() const {
      EHCTL_RETURN_IF_ERROR(check::positive(resistance, "resistance"));
      EHCTL_RETURN_IF_ERROR(check::positive(torque_constant, "torque_constant"));
      EHCTL_RETURN_IF_ERROR(check::positive(supply_voltage, "supply_voltage"));
      EHCTL_RETURN_IF_ERROR(check::non_negative(velocity_filter, "velocity_filter"));
      EHCTL_RETURN_IF_ERROR(check::non_negative(rest_speed, "rest_speed"));
      EHCTL_RETURN_IF_ERROR(check::non_negative(rest_band, "rest_band"));
      EHCTL_RETURN_IF_ERROR(position.validate());
      EHCTL_RETURN_IF_ERROR(velocity.validate());
      return compensator.validate();
    }
  };

  struct Input {
    T position_reference = T(0);  ///< θ* [rad]
    T position = T(0);            ///< encoder angle θ [rad]
    T current = T(0);             ///< measured armature current [A] (logged)
    T dt = T(0);                  ///< [s], > 0
  };
  /// command = u [V], reference = θ*, estimate = T̂_f [N·m]; and what the loop saw.
  struct Output : ControlOutput<T> {
    T velocity = T(0);            ///< ω̂ [rad/s]
    T velocity_reference = T(0);  ///< ω* [rad/s]
    T torque = T(0);              ///< k·i of the measured current [N·m]
  };

  struct State {
    typename Pid<T>::State position{};
    typename Pid<T>::State velocity_loop{};
    typename Compensator::State compensator{};
    FilteredDifference<T> velocity{};  ///< ω̂ [rad/s] from the encoder angle
    T command = T(0);                  ///< last valid u [V], held on a fault
    unsigned fault_count = 0;          ///< faulted calls (control_output.hpp)
  };

  explicit DcmPositionController(const Params& params)
      : params_(params),
        status_(params.validate()),
        compensator_(params.compensator),
        position_(params.position),
        velocity_(params.velocity),
        rest_{params.rest_speed, T(1), T(1), params.rest_band} {
    if (status_) status_ = compensator_.status();
  }

  const Params& params() const { return params_; }
  Status status() const { return status_; }
  State initial_state() const {
    State s;
    s.compensator = compensator_.initial_state();
    return s;
  }

  Output step(State& state, const Input& in) const {
    Output out;
    out.reference = in.position_reference;
    if (!status_) return faulted(out, state);
    const T dt = in.dt;
    if (!(dt > T(0)) || !std::isfinite(dt) || !std::isfinite(in.position_reference) ||
        !std::isfinite(in.position) || !std::isfinite(in.current)) {
      out.command = state.command;
      out.velocity = state.velocity.rate;
      return faulted(out, state);
    }
    const T w = state.velocity.step(in.position, params_.velocity_filter, dt);

    const T w_ref = position_.step(state.position, {in.position_reference, in.position, dt}).command;
    T friction = T(0);
    if (params_.friction_compensation)
      friction = rest_.torque(compensator_, state.compensator, w, w_ref, dt);
    const T feedforward = friction * params_.resistance / params_.torque_constant;
    const T u = velocity_.step(state.velocity_loop, {w_ref, w, dt, feedforward}).command;

    state.command = u;
    out.command = u;
    out.estimate = friction;
    out.velocity = w;
    out.velocity_reference = w_ref;
    out.torque = params_.torque_constant * in.current;
    return out;
  }

 private:
  Params params_;
  Status status_;
  Compensator compensator_;
  Pid<T> position_;
  Pid<T> velocity_;
  RestCompensation<T> rest_;
};

using DcmPositionControllerd = DcmPositionController<double>;
using DcmPositionControllerf = DcmPositionController<float>;

}  // namespace ehctl::control
