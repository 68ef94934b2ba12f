#pragma once
/// @file
/// Full electro-hydraulic brake model (paper A §2–3.1, the circuit of Fig. 1), the
/// plant the controllers are judged on. Units SI: rad, rad/s, m, m/s, Pa, N, N·m.
///
/// Actuator: the motor turns the ball screw, whose nut PUSHES the master piston
/// through a stiff unilateral contact (it cannot pull: when the piston runs ahead,
/// as in backup, the two separate and the piston has its own state):
///   `J_e·dω/dt = T_m − T_f(v_n) − T_c − B_m·ω`,  `v_n = ω·P_h/2π`,
///   `F_c = max(0, k_c·(x_n − x_p) + c_c·(v_n − v_p))` while x_n > x_p, else 0,
///   `T_c = P_h·F_c/(2π·η_f)` while the motor drives (ω > 0), `P_h·F_c·η_b/2π` while
///   the thrust back-drives the screw (ω < 0): each direction its efficiency.
/// Master piston: `m_p·dv_p/dt = F_c + p_l·A_l − p_m·A_m − F_ret(x_p) − c_p·v_p`.
/// Master cylinder (sealed past its port stroke, vented before):
///   `dp_m/dt = β/V_m·(A_m·v_p − Σq_i)`,  `V_m = (L_m − x_p)·A_m + V_dead`.
/// Lines and calipers: `q_i = K_mw,i·(p_m − p_w,i)`,  `dp_w,i/dt = q_i / C_w,i(p_w,i)`,
/// the caliper compliance taking the pad clearance at low pressure.
/// Low-pressure chamber, fed by the NO valve, vented by the vent valve, kept at or
/// above reservoir pressure by the one-way valve:
///   `dp_l/dt = β/V_l·(q_NO − q_vent − A_l·v_p)`,  `V_l = V_l0 + A_l·x_p`.
/// Pedal side: pedal_cylinder.hpp (push rod and pedal cylinder), driver_foot.hpp
/// (the driver), pedal_simulator.hpp (behind the NC valve), ehb_valves.hpp (valves,
/// the valve state of each mode).
///
/// Stiction: with a static friction model (Tustin, four-line, ...) the rotor sticks
/// while the drive torque in either direction stays within `breakaway_force()`
/// (Karnopp); a model with a state (LuGre) handles pre-sliding itself. Hard stops:
/// nut and piston at home and at L_m, the push rod at home and at its stroke.
///
/// Modes are valve states (set_mode); the valves move with a finite switching time.
/// A test or a fault study may override the commanded state (State::valves).
///
/// @code
///   ehctl::plant::EhbPlant<double> plant;             // defaults of EhbParams, Tustin friction
///   auto state = plant.initial_state();
///   ehctl::plant::EhbInput<double> in{/*motor_torque=*/1.0};
///   plant.step(state, in, 1e-3);                        // one 1 ms tick
/// @endcode

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "ehctl/core/integrators.hpp"
#include "ehctl/core/math.hpp"
#include "ehctl/core/status.hpp"
#include "ehctl/friction/friction_context.hpp"
#include "ehctl/friction/friction_model.hpp"
#include "ehctl/friction/four_line.hpp"
#include "ehctl/friction/tustin.hpp"
#include "ehctl/plant/ehb_energy.hpp"
#include "ehctl/plant/ehb_params.hpp"
#include "ehctl/plant/ehb_valves.hpp"

namespace ehctl::plant {

/// Inputs held over one tick.
template <typename T>
struct EhbInput {
  T motor_torque = T(0);     ///< commanded motor torque [N·m] (saturated by the plant)
  /// Stroke the driver's foot moves the push rod to by the end of the tick [m]
  /// (driver_foot.hpp); 0 with the rod home = foot off the pedal.
  T push_rod_stroke = T(0);
  /// A force-driven driver's push on the rod [N] (added to the foot's).
  T driver_force = T(0);
};

/// Default "true" friction of the EHB actuator, a torque [N·m] versus piston speed
/// [m/s]: ball-screw preload torque (≈0.05–0.1 N·m, catalogue) plus master-cylinder
/// cup seals (≈100 N at the piston = 0.035 N·m through the 2 mm lead), with a Stribeck
/// drop from f_s = 0.20 to f_c = 0.12 N·m by v_s = 10 mm/s and 0.5 N·m·s/m viscous
/// (0.05 N·m at 100 mm/s) — about 15 % of the 10 MPa load torque, the size at which
/// paper A's uncompensated loop lost 0.86 MPa RMS.
template <typename T>
typename friction::Tustin<T>::Params default_ehb_friction() {
  typename friction::Tustin<T>::Params p;
  p.shape = friction::StribeckShape::kExponential;
  p.positive = {T(0.12), T(0.20), T(0.01), T(0.5)};
  p.negative = {T(0.11), T(0.18), T(0.01), T(0.5)};  // retraction: seals unloaded slightly
  return p;
}

/// Paper A's compensator for that friction: its four-line linearisation over the
/// identification range ±100 mm/s (paper A §5.2).
template <typename T>
typename friction::FourLine<T>::Params default_ehb_compensator() {
  return friction::FourLine<T>::from_tustin(default_ehb_friction<T>(), T(0.1), T(0.1));
}

template <typename T, typename Friction = friction::Tustin<T>>
class EhbPlant {
  static_assert(friction::is_friction_model_v<Friction>, "Friction must be a friction model");

 public:
  using Scalar = T;
  using Params = EhbParams<T>;
  static constexpr int kMaxCircuits = Params::kMaxCircuits;
  /// Integrated states: x_p, v_p, p_l, p_c, p_m, θ, ω, x_r, v_r, x_s, p_w,0..3 (the
  /// circuits last, so the states in use are the first 10 + circuit_count).
  static constexpr int kSize = 3 + kMaxCircuits + 7;
  using Vector = Eigen::Matrix<T, kSize, 1>;

  struct State {
    T theta = T(0);                ///< motor angle θ [rad], 0 = nut home
    T omega = T(0);                ///< motor speed ω [rad/s]
    T master_pressure = T(0);      ///< p_m [Pa]
    T wheel_pressure[kMaxCircuits] = {};  ///< p_w,i [Pa]
    T piston_stroke = T(0);        ///< master piston x_p [m]
    T piston_speed = T(0);         ///< v_p [m/s]
    T push_rod_stroke = T(0);      ///< push rod x_r [m]
    T push_rod_speed = T(0);       ///< v_r [m/s]
    T pedal_pressure = T(0);       ///< pedal cylinder p_c [Pa]
    T low_chamber_pressure = T(0); ///< p_l [Pa]
    T simulator_travel = T(0);     ///< x_s [m]
    T foot_target = T(0);          ///< stroke the driver's foot aimed at last tick [m]
    T contact_force = T(0);        ///< nut on piston F_c [N] (last sub-step)
    T driver_force = T(0);         ///< foot + input force on the rod [N] (last sub-step)
    T friction_torque = T(0);      ///< T_f applied over the last sub-step [N·m]
    T motor_torque = T(0);         ///< saturated motor torque applied [N·m]
    T time = T(0);                 ///< [s]
    T no_opening = T(1);           ///< NO valve opening u ∈ [0, 1]
    T nc_opening = T(0);           ///< NC valve opening
    T vent_opening = T(0);         ///< vent valve opening
    EhbValveCommand valves{};      ///< commanded valve state (set_mode; tests may override)
    bool stuck = true;             ///< rotor held by static friction
    EhbMode mode = EhbMode::kActive;
    EhbEnergy<T> energy{};
    typename Friction::State friction{};
  };

  explicit EhbPlant(const Params& params = Params{},
                    const Friction& friction = Friction(default_ehb_friction<T>()))
      : params_(params), friction_(friction) {
    status_ = params_.validate();
    if (status_) status_ = friction_.status();
    k_ = params_.stroke_per_rad();
    for (int i = 0; i < circuits(); ++i) laminar_[i] = params_.laminar_coefficient(i);
  }

  const Params& params() const { return params_; }
  const Friction& friction() const { return friction_; }
  Status status() const { return status_; }

  /// At rest, every part home, in active mode with the valves settled.
  State initial_state() const {
    State s;
    s.friction = friction_.initial_state();
    set_mode(s, EhbMode::kActive);
    settle_valves(s);
    return s;
  }

  /// Saturated motor torque for a command at speed ω: |T| <= T_max, and in the
  /// direction of motion at most T_max·(1 − |ω|/ω_0). NaN commands give 0.
  T saturate_torque(T command, T omega) const {
    if (!std::isfinite(command)) return T(0);
    T limit = params_.torque_limit;
    if (command * omega > T(0))
      limit *= clamp(T(1) - std::abs(omega) / params_.no_load_speed, T(0), T(1));
    return saturate(command, limit);
  }

  /// Advance one tick of length `dt` [s] with inputs held (the foot's target stroke
  /// ramps linearly from the previous tick's value to `input.push_rod_stroke`).
  void step(State& s, const EhbInput<T>& input, T dt) const {
    const int n = params_.integration.substeps(params_.substeps);
    const T h = dt / T(n);
    const T target_start = s.foot_target;
    const T target_rate = (input.push_rod_stroke - target_start) / dt;
    if (params_.integration.method == IntegrationMethod::kRosenbrock) {
      const int depth = event_split_depth(n);
      JacobianCache jacobian;
      for (int i = 0; i < n; ++i)
        event_aware_substep(s, input, target_start, target_rate, T(i) * h, h, depth, jacobian);
    } else {
      for (int i = 0; i < n; ++i) substep(s, input, target_start, target_rate, T(i) * h, h);
    }
    s.foot_target = input.push_rod_stroke;
    s.time += dt;
  }

  /// Command a mode: its valve state (ehb_valves.hpp). The valves then move at
  /// their switching rate; nothing else changes (the motor is the caller's).
  void set_mode(State& s, EhbMode mode) const {
    s.mode = mode;
    s.valves = ehb_valve_command(mode);
  }

  /// Put every valve at its commanded position at once (initial states, tests).
  void settle_valves(State& s) const {
    s.no_opening = s.valves.no_open ? T(1) : T(0);
    s.nc_opening = s.valves.nc_open ? T(1) : T(0);
    s.vent_opening = s.valves.vent_open ? T(1) : T(0);
  }

  /// Nut speed [m/s] (the piston's while they touch).
  T nut_speed(const State& s) const { return s.omega * k_; }

 private:
  enum : int { kXp = 0, kVp, kPl, kPc, kPm, kTheta, kOmega, kXr, kVr, kXs, kPw };

  /// The Rosenbrock step's Jacobian, held over the sub-steps of one tick while the
  /// regime (and the stick decision) it was taken in lasts.
  struct JacobianCache {
    HeldJacobian<T, kSize> w;
    unsigned regime = 0;
    bool valid = false;
  };
  static constexpr unsigned kStuckBit = 1u << 31;

  /// Everything a derivative evaluation needs besides the state vector.
  struct Held {
    T motor;            // saturated motor torque [N·m]
    T target_start;     // foot target at the tick's start [m]
    T target_rate;      // its rate [m/s]
    T driver_force;     // input force on the rod [N]
    T no, nc, vent;     // valve openings
    bool stuck;         // rotor held by static friction
    T direction;        // rotor's direction when it breaks away from rest (static models)
  };

  /// Algebraic quantities of one state (forces, pressures that act, flows).
  struct Local {
    T p_m, p_c, p_l;    // acting pressures [Pa] (0 while a port vents)
    T contact;          // F_c [N]
    T screw_torque;     // T_c on the rotor [N·m]
    T foot;             // driver's force on the rod [N]
    T q_no, q_vent;     // [m³/s]
    T sim_rate;         // dx_s/dt [m/s]
    T friction;         // T_f [N·m]
  };

  T screw_torque(T contact, T omega, T direction) const {
    const T dir = omega != T(0) ? omega : direction;
    return dir < T(0) ? k_ * contact * params_.back_drive_efficiency
                      : k_ * contact / params_.screw_efficiency;
  }

  T contact_force(T theta, T omega, T x_p, T v_p) const {
    const T overlap = theta * k_ - x_p;
    if (!(overlap > T(0))) return T(0);
    return std::max(params_.contact_stiffness * overlap +
                        params_.contact_damping * (omega * k_ - v_p), T(0));
  }

  T return_force(T x_p) const {
    return x_p > T(0) ? params_.return_preload + params_.return_stiffness * x_p : T(0);
  }

  Local local(const State& s, const Held& u, T t, const Vector& y, T omega) const {
    const auto& pc = params_.pedal_cylinder;
    Local l;
    l.p_m = y(kXp) < params_.idle_stroke ? T(0) : std::max(y(kPm), T(0));
    l.p_c = y(kXr) < pc.port_stroke ? T(0) : std::max(y(kPc), T(0));
    l.p_l = std::max(y(kPl), T(0));
    l.contact = contact_force(y(kTheta), omega, y(kXp), y(kVp));
    l.screw_torque = screw_torque(l.contact, omega, u.direction);
    l.foot = params_.driver.force(u.target_start + u.target_rate * t, u.target_rate, y(kXr), y(kVr));
    l.q_no = params_.no_valve.conductance * u.no * (l.p_c - l.p_l);
    l.q_vent = params_.vent_valve.conductance * u.vent * l.p_l;
    l.sim_rate = params_.simulator.travel_rate(y(kXs), l.p_c, params_.nc_valve.conductance * u.nc);
    l.friction = T(0);
    if (!u.stuck) {
      const T v = omega * k_;
      if (static_friction_ && omega == T(0))
        l.friction = u.direction * friction_.breakaway_force(u.direction);
      else
        l.friction = friction::force_in_context(friction_, s.friction, v, {y(kXp), l.p_m});
    }
    return l;
  }

  Vector derivative(const State& s, const Held& u, T t, const Vector& y) const {
    const auto& p = params_;
    const auto& pc = p.pedal_cylinder;
    Vector dy = Vector::Zero();
    const T omega = u.stuck ? T(0) : y(kOmega);
    const Local l = local(s, u, t, y, omega);

    // Rotor.
    if (!u.stuck) {
      dy(kTheta) = omega;
      dy(kOmega) = (u.motor - l.friction - l.screw_torque - p.motor_damping * omega) / p.inertia;
    }
    // Master piston, on its home stop while pushed back there.
    const T x_p = y(kXp), v_p = y(kVp);
    const T piston_force = l.contact + l.p_l * p.low_chamber_area - l.p_m * p.piston_area -
                           return_force(x_p) - p.piston_damping * v_p;
    dy(kXp) = v_p;
    dy(kVp) = x_p <= T(0) && v_p <= T(0) && piston_force < T(0) ? T(0) : piston_force / p.piston_mass;
    // Master cylinder, lines and calipers.
    T outflow = T(0);
    for (int i = 0; i < circuits(); ++i) {
      const T q = laminar_[i] * (l.p_m - y(kPw + i));
      outflow += q;
      dy(kPw + i) = q / p.circuits[static_cast<std::size_t>(i)].compliance(y(kPw + i));
    }
    if (x_p >= p.idle_stroke) {
      const T volume = std::max(p.max_stroke - x_p, T(0)) * p.piston_area + p.dead_volume;
      dy(kPm) = p.bulk_modulus / volume * (p.piston_area * v_p - outflow);
      if (y(kPm) <= T(0) && dy(kPm) < T(0)) dy(kPm) = T(0);  // no tension: cavitates at 0
    }
    // Low-pressure chamber; the one-way valve refills it from the reservoir at 0.
    const T low_volume = p.low_chamber_volume + p.low_chamber_area * std::max(x_p, T(0));
    dy(kPl) = p.bulk_modulus / low_volume * (l.q_no - l.q_vent - p.low_chamber_area * v_p);
    if (y(kPl) <= T(0) && dy(kPl) < T(0)) dy(kPl) = T(0);
    // Push rod and pedal cylinder; the simulator.
    const T x_r = y(kXr), v_r = y(kVr);
    const T rod_force = l.foot + u.driver_force - l.p_c * pc.area - pc.return_force(x_r);
    dy(kXr) = v_r;
    dy(kVr) = x_r <= T(0) && v_r <= T(0) && rod_force < T(0) ? T(0) : rod_force / pc.rod_mass;
    if (x_r >= pc.port_stroke) {
      const T volume = pc.dead_volume + std::max(pc.stroke - x_r, T(0)) * pc.area;
      dy(kPc) = p.bulk_modulus / volume * (pc.area * v_r - l.q_no - p.simulator.area * l.sim_rate);
      if (y(kPc) <= T(0) && dy(kPc) < T(0)) dy(kPc) = T(0);
    }
    dy(kXs) = l.sim_rate;
    return dy;
  }

  Vector pack(const State& s) const {
    Vector x = Vector::Zero();
    x(kTheta) = s.theta;
    x(kOmega) = s.omega;
    x(kPm) = s.master_pressure;
    for (int i = 0; i < circuits(); ++i) x(kPw + i) = s.wheel_pressure[i];
    x(kXp) = s.piston_stroke;
    x(kVp) = s.piston_speed;
    x(kXr) = s.push_rod_stroke;
    x(kVr) = s.push_rod_speed;
    x(kPc) = s.pedal_pressure;
    x(kPl) = s.low_chamber_pressure;
    x(kXs) = s.simulator_travel;
    return x;
  }

  /// Powers [W] of the energy bookkeeping at one state.
  struct Powers {
    T motor, friction, damping, fwd_in, fwd_out, back_in, back_out, contact, fluid, driver;
  };
  Powers powers(const Held& u, const Local& l, const Vector& y, T omega) const {
    const auto& p = params_;
    Powers w;
    const T v_n = omega * k_, v_p = y(kVp);
    w.motor = u.motor * omega;
    w.friction = l.friction * omega;
    w.damping = p.motor_damping * omega * omega + p.piston_damping * v_p * v_p;
    const T rotor = l.screw_torque * omega, nut = l.contact * v_n;
    const bool forward = (omega != T(0) ? omega : u.direction) >= T(0);
    w.fwd_in = forward ? rotor : T(0);
    w.fwd_out = forward ? nut : T(0);
    w.back_in = forward ? T(0) : -nut;
    w.back_out = forward ? T(0) : -rotor;
    w.contact = l.contact * (v_n - v_p);
    w.fluid = (l.p_m * p.piston_area - l.p_l * p.low_chamber_area) * v_p;
    w.driver = (l.foot + u.driver_force) * y(kVr);
    return w;
  }

  static void accumulate(EhbEnergy<T>& e, const Powers& a, const Powers& b, T h) {
    const T half = h / T(2);
    e.motor += half * (a.motor + b.motor);
    e.friction += half * (a.friction + b.friction);
    e.damping += half * (a.damping + b.damping);
    e.screw_forward_in += half * (a.fwd_in + b.fwd_in);
    e.screw_forward_out += half * (a.fwd_out + b.fwd_out);
    e.screw_back_in += half * (a.back_in + b.back_in);
    e.screw_back_out += half * (a.back_out + b.back_out);
    e.contact += half * (a.contact + b.contact);
    e.fluid += half * (a.fluid + b.fluid);
    e.driver += half * (a.driver + b.driver);
  }

  /// One sub-step: RK4 without `jacobian`, else ROS2 with the Jacobian it holds
  /// (taken anew when the regime changed).
  void substep(State& s, const EhbInput<T>& input, T target_start, T target_rate, T t, T h,
               JacobianCache* jacobian = nullptr) const {
    const auto& p = params_;
    s.no_opening = valve_opening_step(s.no_opening, s.valves.no_open, p.no_valve, h);
    s.nc_opening = valve_opening_step(s.nc_opening, s.valves.nc_open, p.nc_valve, h);
    s.vent_opening = valve_opening_step(s.vent_opening, s.valves.vent_open, p.vent_valve, h);

    Held u{saturate_torque(input.motor_torque, s.omega), target_start, target_rate,
           std::isfinite(input.driver_force) ? input.driver_force : T(0),
           s.no_opening, s.nc_opening, s.vent_opening, false, T(0)};
    s.motor_torque = u.motor;
    const Vector x = pack(s);

    // Karnopp stick test for static friction models: at rest the rotor stays put
    // while the drive torque is within the breakaway level in both directions (the
    // screw's load depends on the direction: η_f forward, η_b back-driven).
    if (static_friction_ && s.omega == T(0)) {
      const T contact = contact_force(s.theta, T(0), s.piston_stroke, s.piston_speed);
      const T forward = u.motor - screw_torque(contact, T(0), T(1));
      const T backward = u.motor - screw_torque(contact, T(0), T(-1));
      const T up = friction_.breakaway_force(T(1)), down = friction_.breakaway_force(T(-1));
      if (forward > up) {
        u.direction = T(1);
      } else if (backward < -down) {
        u.direction = T(-1);
      } else {
        u.stuck = true;
        s.friction_torque = forward > T(0) ? forward : (backward < T(0) ? backward : T(0));
      }
    }

    const T omega_before = s.omega;
    const Local l0 = local(s, u, t, x, u.stuck ? T(0) : x(kOmega));
    const Powers w0 = powers(u, l0, x, u.stuck ? T(0) : x(kOmega));
    auto f = [&](T tau, const Vector& y) { return derivative(s, u, tau, y); };
    Vector next;
    if (jacobian == nullptr) {
      next = rk4_step(f, t, x, h);
    } else {
      // Every state in use has its column: each stiff state (the piston on the nut
      // contact, the small volumes' pressures) is driven by others (the nut, the
      // rod, the wheel pressures), and a column missing for a driver gets the driven
      // state's lag wrong (HeldJacobian).
      const Vector f0 = f(t, x);
      const unsigned key = regime(s) | clamp_flags(x, f0) | (u.stuck ? kStuckBit : 0u);
      if (!jacobian->valid || jacobian->regime != key) {
        hold_jacobian(f, t, x, f0, h, kPw + circuits(), jacobian->w);
        jacobian->regime = key;
        jacobian->valid = true;
      }
      next = rosenbrock_held_step(f, t, x, f0, h, jacobian->w);
    }

    if (!u.stuck) {
      s.friction_torque = l0.friction;
      // The operating point at the start of the sub-step: piston stroke, master pressure.
      const friction::FrictionContext<T> at{s.piston_stroke, s.master_pressure};
      if (!static_friction_) friction::step_in_context(friction_, s.friction, omega_before * k_, h, at);
    }
    const T w_rk4 = next(kOmega), vp_rk4 = next(kVp), vr_rk4 = next(kVr);
    // A static model cannot reverse the rotor by itself: a sign change of ω within
    // the sub-step is a stop, and the next sub-step runs the stick test.
    if (static_friction_ && !u.stuck && omega_before != T(0) && next(kOmega) * omega_before <= T(0))
      next(kOmega) = T(0);
    if (static_friction_ && omega_before == T(0) && !u.stuck && next(kOmega) * u.direction < T(0))
      next(kOmega) = T(0);
    if (u.stuck) next(kOmega) = T(0);

    // Hard stops: nut, piston and rod at home and at the ends of their bores.
    clamp_stop(next(kTheta), next(kOmega), T(0), p.max_stroke / k_);
    clamp_stop(next(kXp), next(kVp), T(0), p.max_stroke);
    clamp_stop(next(kXr), next(kVr), T(0), p.pedal_cylinder.stroke);
    if (next(kXp) < p.idle_stroke) next(kPm) = T(0);  // port open: vented
    if (next(kXr) < p.pedal_cylinder.port_stroke) next(kPc) = T(0);
    for (int i : {kPl, kPc, kPm, kXs})
      if (next(i) < T(0)) next(i) = T(0);  // pressures and simulator travel
    for (int i = 0; i < circuits(); ++i)
      if (next(kPw + i) < T(0)) next(kPw + i) = T(0);

    s.energy.stops += T(0.5) * (p.inertia * (w_rk4 * w_rk4 - next(kOmega) * next(kOmega)) +
                                p.piston_mass * (vp_rk4 * vp_rk4 - next(kVp) * next(kVp)) +
                                p.pedal_cylinder.rod_mass * (vr_rk4 * vr_rk4 - next(kVr) * next(kVr)));
    const Local l1 = local(s, u, t + h, next, next(kOmega));
    accumulate(s.energy, w0, powers(u, l1, next, next(kOmega)), h);

    s.theta = next(kTheta);
    s.omega = next(kOmega);
    s.stuck = u.stuck;
    s.master_pressure = next(kPm);
    for (int i = 0; i < circuits(); ++i) s.wheel_pressure[i] = next(kPw + i);
    s.piston_stroke = next(kXp);
    s.piston_speed = next(kVp);
    s.push_rod_stroke = next(kXr);
    s.push_rod_speed = next(kVr);
    s.pedal_pressure = next(kPc);
    s.low_chamber_pressure = next(kPl);
    s.simulator_travel = next(kXs);
    s.contact_force = l1.contact;
    s.driver_force = l1.foot + u.driver_force;
  }

  /// The discrete regime of a state: which branch each piecewise law of the
  /// derivative takes (nut contact, ports, stops, pad clearance, simulator knee, the
  /// rotor's direction or rest). Within one regime the derivative is smooth. The
  /// floors at zero (cavitation, the one-way valve, the simulator's stop) are not in
  /// it: a pressure resting on its floor flickers across it every sub-step; they key
  /// the held Jacobian instead (clamp_flags).
  unsigned regime(const State& s) const {
    const auto& p = params_;
    unsigned bits = 0, bit = 1;
    const auto flag = [&](bool b) {
      if (b) bits |= bit;
      bit <<= 1;
    };
    flag(s.theta * k_ > s.piston_stroke);
    flag(s.piston_stroke >= p.idle_stroke);
    flag(s.piston_stroke <= T(0));
    flag(s.push_rod_stroke >= p.pedal_cylinder.port_stroke);
    flag(s.push_rod_stroke <= T(0));
    flag(s.simulator_travel > p.simulator.knee);
    for (int i = 0; i < circuits(); ++i)
      flag(s.wheel_pressure[i] < p.circuits[static_cast<std::size_t>(i)].clearance_pressure);
    flag(s.omega > T(0));
    flag(s.omega < T(0));
    return bits;
  }

  /// Which of p_m, p_l, p_c, x_s rest on their floor at zero (the derivative's clamp
  /// taken: dy = 0 there). A Jacobian taken on the floor sees a forward difference
  /// leave it (a spurious ∂f/∂y of order f/δ), one taken off it the chamber's true
  /// rate: each holds only on its own side.
  static unsigned clamp_flags(const Vector& x, const Vector& f0) {
    unsigned bits = 0, bit = 1u << 24;
    for (int i : {kPm, kPl, kPc, kXs}) {
      if (x(i) <= T(0) && !(f0(i) > T(0))) bits |= bit;
      bit <<= 1;
    }
    return bits;
  }

  /// Halvings that bring a Rosenbrock sub-step of a tick split in `n` down to the
  /// RK4 reference's sub-step (at most 10).
  int event_split_depth(int n) const {
    int depth = 0;
    while (depth < 10 && (n << depth) < params_.substeps) ++depth;
    return depth;
  }

  /// A Rosenbrock sub-step that does not step over a change of regime: its
  /// Jacobian, taken at the start, knows only the start's regime (a nut contact of
  /// 2e8 N/m that begins inside a 125 µs sub-step would be taken explicitly, at
  /// h·ω ≈ 4). When the regime at the end differs, the sub-step is redone as two
  /// halves, each again so, down to `depth` halvings: the change is located to the
  /// reference's resolution and the work stays bounded (at most 2^(depth+1) − 1
  /// sub-steps for one).
  void event_aware_substep(State& s, const EhbInput<T>& input, T target_start, T target_rate,
                           T t, T h, int depth, JacobianCache& jacobian) const {
    const State before = s;
    substep(s, input, target_start, target_rate, t, h, &jacobian);
    if (depth == 0 || regime(s) == regime(before)) return;
    s = before;
    const T half = h / T(2);
    event_aware_substep(s, input, target_start, target_rate, t, half, depth - 1, jacobian);
    event_aware_substep(s, input, target_start, target_rate, t + half, half, depth - 1, jacobian);
  }

  /// Circuits in use, bounded by the state's slots (validate() checks the count; the
  /// bound also lets the compiler see every kPw + i inside the vector).
  int circuits() const { return std::min(std::max(params_.circuit_count, 0), kMaxCircuits); }

  static void clamp_stop(T& x, T& v, T lo, T hi) {
    if (x < lo) {
      x = lo;
      if (v < T(0)) v = T(0);
    } else if (x > hi) {
      x = hi;
      if (v > T(0)) v = T(0);
    }
  }

  Params params_;
  Friction friction_;
  /// No friction state: the plant decides sticking itself (Karnopp); see the file comment.
  bool static_friction_ = friction::memoryless(friction_);
  Status status_;
  T k_ = T(0);
  T laminar_[kMaxCircuits] = {};
};

using EhbPlantd = EhbPlant<double>;
using EhbPlantf = EhbPlant<float>;

}  // namespace ehctl::plant
