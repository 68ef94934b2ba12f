#pragma once
/// @file
/// Sliding-mode master-cylinder pressure controller with boundary layer and friction
/// compensation (paper A §4.3), on the control-oriented model (paper A §3.2):
///
///   `dθ/dt = ω`,  `J·dω/dt = T_m − T_f − T_p(p) − B·ω`,  `dp/dt = K_h·ω`,
///   `T_p(p) = c_p·p` while the motor drives, c_p = P_h·A_m/(2π·η_f), and `c_b·p`
///   while the pressure back-drives the screw, c_b = P_h·A_m·η_b/2π.
///
/// Pressure has relative degree 2 in T_m, so the surface includes the error rate:
///   `e = p − p_des`,  `s = ė + λ·e`,  with ė = K_h·ω − ṗ_des (model-based, so the
///   noisy pressure signal is not differentiated).
/// Control law, with the reaching law `ṡ = −η·s − (K_h/J)·K·sat(s/Φ)` (s·ṡ < 0 for
/// K > |T_f − T̂_f|; the proportional part η makes the reaching phase fast — with K
/// alone the rotor could not be accelerated beyond K/(J·λ) while far from the surface):
///   `T_m = c·p + B·ω + T̂_f + (J/K_h)·(p̈_des − λ·ė − η·s) − K·sat(s/Φ)`, clamped to ±T_max,
/// with c = c_p moving forward, c_b moving back (at rest: the direction v* below asks
/// for, faded in over the same band as the friction).
/// T̂_f is the compensator (any friction model) at the piston speed; at rest, where a
/// static model says 0, it is evaluated at the speed the surface asks for,
/// `v* = (ṗ_des − λ·e)/K_h·P_h/2π`, and faded in over |v*| < `rest_speed_band`, so
/// breakaway is compensated before motion starts without a relay at e ≈ 0 (a full
/// ±F(0+) switch there makes the piston hunt and the torque chatter).
/// Units: Pa, Pa/s, Pa/s², rad/s, N·m.
///
/// A non-finite input leaves the state untouched and returns the last valid command with
/// `fault` set; invalid parameters return 0 with `fault` set (control_output.hpp).
///
/// @code
///   using Smc = ehctl::control::SlidingModePressureController<float>;
///   Smc smc(Smc::Params::from_plant(ehctl::plant::EhbParams<float>{}));
///   auto state = smc.initial_state();
///   const float torque = smc.step(state, {p_des, p_des_rate, 0.f, p_meas, omega_meas, 1e-3f}).command;
/// @endcode

#include <cmath>

#include "ehctl/core/math.hpp"
#include "ehctl/control/control_output.hpp"
#include "ehctl/control/rest_compensation.hpp"
#include "ehctl/core/fields.hpp"
#include "ehctl/core/status.hpp"
#include "ehctl/friction/four_line.hpp"
#include "ehctl/friction/friction_model.hpp"
#include "ehctl/plant/ehb_params.hpp"

namespace ehctl::control {

template <typename T, typename Compensator = friction::FourLine<T>>
class SlidingModePressureController {
  static_assert(friction::is_friction_model_v<Compensator>, "Compensator must be a friction model");

 public:
  using Scalar = T;

  struct Params {
    // Control-oriented model (from_plant fills these from the plant's parameter set).
    T inertia = T(1.8e-4);             ///< J [kg·m²]
    T damping = T(1e-4);               ///< B [N·m·s/rad]
    T hydraulic_gain = T(3.3145e5);    ///< K_h = dp/dθ [Pa/rad]
    T load_torque_per_pa = T(1.3715e-7);  ///< c_p [N·m/Pa], driving
    T back_drive_torque_per_pa = T(1.0971e-7);  ///< c_b [N·m/Pa], back-driven
    T stroke_per_rad = T(3.1831e-4);   ///< P_h/2π [m/rad]
    // Design.
    T lambda = T(60);                  ///< surface slope λ [1/s]: error time constant 17 ms
    T reaching_rate = T(100);          ///< η [1/s]: proportional reaching rate
    T switching_gain = T(0.2);         ///< K [N·m] > friction model error bound
    T boundary_layer = T(2e7);         ///< Φ [Pa/s]
    T torque_limit = T(3.0);           ///< |T_m| limit [N·m]
    T rest_speed = T(1.0);             ///< |ω| below which the rotor counts as at rest [rad/s]
    T rest_speed_band = T(2e-3);       ///< |v*| over which the at-rest compensation fades in [m/s]
    bool friction_compensation = true;

    template <class Self, class Visitor>
    static void visit_fields(Self& self, Visitor& v) {
      EHCTL_DERIVED_FIELD(v, self, inertia, "J", "kg*m^2");
      EHCTL_DERIVED_FIELD(v, self, damping, "B", "N*m*s/rad");
      EHCTL_DERIVED_FIELD(v, self, hydraulic_gain, "K_h = dp/dtheta", "Pa/rad");
      EHCTL_DERIVED_FIELD(v, self, load_torque_per_pa, "c_p", "N*m/Pa");
      EHCTL_DERIVED_FIELD(v, self, back_drive_torque_per_pa, "c_b, back-driven", "N*m/Pa");
      EHCTL_DERIVED_FIELD(v, self, stroke_per_rad, "P_h/2pi", "m/rad");
      EHCTL_FIELD(v, self, lambda, "sliding surface slope lambda", "1/s", "design_smc of the request's spec (ehb_pressure_controller.hpp)");
      EHCTL_FIELD(v, self, reaching_rate, "proportional reaching rate eta", "1/s",
                  "design_smc of the request's spec (ehb_pressure_controller.hpp)");
      EHCTL_FIELD(v, self, switching_gain, "switching gain K, above the friction model error",
                  "N*m", "design_smc of the request's spec (ehb_pressure_controller.hpp)");
      EHCTL_FIELD(v, self, boundary_layer, "boundary layer Phi", "Pa/s", "design_smc of the request's spec (ehb_pressure_controller.hpp)");
      EHCTL_DERIVED_FIELD(v, self, torque_limit, "|T_m| limit", "N*m");
      EHCTL_FIELD(v, self, rest_speed, "rotor speed below which it counts as at rest", "rad/s",
                  "chosen");
      EHCTL_FIELD(v, self, rest_speed_band, "at-rest compensation fade-in", "m/s", "chosen");
      EHCTL_DERIVED_FIELD(v, self, friction_compensation, "compensator on", "-");
    }

    /// Model parameters from the plant's parameter set (the nominal design model).
    static Params from_plant(const plant::EhbParams<T>& p) {
      Params c;
      c.set_model(p);
      return c;
    }
    /// Copies the model fields (the derived ones of the field list) from the plant's
    /// parameter set, leaving the design alone.
    void set_model(const plant::EhbParams<T>& p) {
      inertia = p.inertia;
      damping = p.motor_damping;
      hydraulic_gain = p.hydraulic_gain();
      load_torque_per_pa = p.load_torque(T(1));
      back_drive_torque_per_pa = p.stroke_per_rad() * p.piston_area * p.back_drive_efficiency;
      stroke_per_rad = p.stroke_per_rad();
      torque_limit = p.torque_limit;
    }

    Status validate() const {
      EHCTL_RETURN_IF_ERROR(check::positive(inertia, "inertia"));
      EHCTL_RETURN_IF_ERROR(check::non_negative(damping, "damping"));
      EHCTL_RETURN_IF_ERROR(check::positive(hydraulic_gain, "hydraulic_gain"));
      EHCTL_RETURN_IF_ERROR(check::non_negative(load_torque_per_pa, "load_torque_per_pa"));
      EHCTL_RETURN_IF_ERROR(check::non_negative(back_drive_torque_per_pa, "back_drive_torque_per_pa"));
      EHCTL_RETURN_IF_ERROR(check::positive(stroke_per_rad, "stroke_per_rad"));
      EHCTL_RETURN_IF_ERROR(check::positive(lambda, "lambda"));
      EHCTL_RETURN_IF_ERROR(check::non_negative(reaching_rate, "reaching_rate"));
      EHCTL_RETURN_IF_ERROR(check::non_negative(switching_gain, "switching_gain"));
      EHCTL_RETURN_IF_ERROR(check::positive(boundary_layer, "boundary_layer"));
      EHCTL_RETURN_IF_ERROR(check::positive(torque_limit, "torque_limit"));
      EHCTL_RETURN_IF_ERROR(check::non_negative(rest_speed, "rest_speed"));
      return check::non_negative(rest_speed_band, "rest_speed_band");
    }
  };

  /// Measurements and reference of one control step.
  struct Input {
    T pressure_desired = T(0);        ///< p_des [Pa]
    T pressure_desired_rate = T(0);   ///< ṗ_des [Pa/s]
    T pressure_desired_accel = T(0);  ///< p̈_des [Pa/s²]
    T pressure = T(0);                ///< measured master pressure p [Pa]
    T motor_speed = T(0);             ///< measured ω [rad/s]
    T dt = T(1e-3);                   ///< step [s]: advances a dynamic compensator
  };
  using Output = ControlOutput<T>;  ///< reference = p_des, estimate = T̂_f

  struct State {
    T command = T(0);          ///< last valid torque command [N·m], held on a fault
    T surface = T(0);          ///< s of the last step [Pa/s]
    unsigned fault_count = 0;  ///< faulted calls (control_output.hpp)
    typename Compensator::State compensator{};
  };

  explicit SlidingModePressureController(const Params& params = Params{},
                                         const Compensator& compensator = Compensator{})
      : params_(params),
        compensator_(compensator),
        rest_{params.rest_speed, params.hydraulic_gain, params.stroke_per_rad,
              params.rest_speed_band} {
    status_ = params_.validate();
    if (status_) status_ = compensator_.status();
  }

  const Params& params() const { return params_; }
  const Compensator& compensator() const { return compensator_; }
  Status status() const { return status_; }
  State initial_state() const {
    State s;
    s.compensator = compensator_.initial_state();
    return s;
  }

  /// One control step.
  Output step(State& state, const Input& in) const {
    const T dt = in.dt;
    if (!status_) {
      ++state.fault_count;
      return {T(0), in.pressure_desired, T(0), true};
    }
    if (!(std::isfinite(in.pressure_desired) && std::isfinite(in.pressure_desired_rate) &&
          std::isfinite(in.pressure_desired_accel) && std::isfinite(in.pressure) &&
          std::isfinite(in.motor_speed) && std::isfinite(dt))) {
      ++state.fault_count;
      return {state.command, in.pressure_desired, T(0), true};
    }
    const Params& p = params_;
    const T error = in.pressure - in.pressure_desired;
    const T error_rate = p.hydraulic_gain * in.motor_speed - in.pressure_desired_rate;
    const T s = error_rate + p.lambda * error;

    // The piston's motion, or at rest the motion the surface asks for.
    const auto motion = rest_.motion(in.motor_speed, in.pressure_desired_rate - p.lambda * error);
    const T load_per_pa =
        motion.speed < T(0)
            ? p.load_torque_per_pa - motion.weight * (p.load_torque_per_pa - p.back_drive_torque_per_pa)
            : p.load_torque_per_pa;
    const T friction_torque =
        p.friction_compensation ? rest_.torque(compensator_, state.compensator, motion, dt) : T(0);

    const T equivalent = load_per_pa * in.pressure + p.damping * in.motor_speed +
                         p.inertia / p.hydraulic_gain *
                             (in.pressure_desired_accel - p.lambda * error_rate - p.reaching_rate * s);
    const T command = saturate(equivalent + friction_torque - p.switching_gain * sat(s, p.boundary_layer),
                               p.torque_limit);
    state.command = command;
    state.surface = s;
    return {command, in.pressure_desired, friction_torque, false};
  }

 private:
  Params params_;
  Compensator compensator_;
  RestCompensation<T> rest_;
  Status status_;
};

}  // namespace ehctl::control
