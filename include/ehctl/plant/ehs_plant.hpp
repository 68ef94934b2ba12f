#pragma once
/// @file
/// Valve-controlled double-rod cylinder against a spring (paper B §2), the plant the
/// EHS force controllers are judged on.
///
/// Supply (gear pump, relief valve, supply line volume V_s):
///   `dp_s/dt = β/V_s·(Q_pump − Q_relief − Q_P)`,  `Q_relief = K_r·max(p_s − p_cr, 0)`.
/// Spool (first-order lag, normalised opening x_v ∈ [−1, 1]):
///   `dx_v/dt = (sat(u) − x_v)/τ_v`.
/// Orifices of the closed-centre valve (x_v > 0: P→A, B→T; x_v < 0: P→B, A→T), with
/// K = C_d·w·x_max·√(2/ρ) and the regularised signed square root `ehctl::signed_sqrt`:
///   `Q1 = K·x⁺·√̃(p_s − p1) − K·x⁻·√̃(p1 − p_t)`,
///   `Q2 = K·x⁻·√̃(p_s − p2) − K·x⁺·√̃(p2 − p_t)`,  x⁺ = max(x_v, 0), x⁻ = max(−x_v, 0).
/// Chambers (equal areas A):
///   `dp1/dt = β/(V01 + A·y)·(Q1 − A·ẏ − C_l(p1 − p2))`,
///   `dp2/dt = β/(V02 − A·y)·(Q2 + A·ẏ + C_l(p1 − p2))`.
/// Piston (friction F_f is the template's true friction model, LuGre Table 2 default):
///   `m·ÿ = A(p1 − p2) − F_f(ẏ, z) − F_spring(y)`,
///   `F_spring = ∫ k(δ) dδ`, k rising linearly from 180 to 220 kN/m with compression δ.
/// The load cell measures F_spring; the controller sees only the pressures.
/// Units SI: m, m/s, Pa, m³/s, N.
///
/// Integration, and why it is stable: the states split into a stiff one and the rest.
/// The LuGre bristle rate σ0·|v|/g(v) reaches ~1e6 1/s at 0.1 m/s; it is advanced by
/// the friction model's own exact exponential step with the velocity held over each
/// sub-step (as in EhbPlant). Everything else — [y, ẏ, p1, p2, p_s, x_v] — goes through
/// RK4 with h = dt/substeps (default 50 µs). Its fastest modes: the supply line
/// β·K_r/V_s ≈ 5.1e3 1/s, the hydraulic spring–mass sqrt((2βA²/V + k)/m) ≈ 0.7e3 rad/s
/// (2.4e3 rad/s with a chamber nearly empty at a stroke end), the bristle spring–mass
/// sqrt(σ0/m) = 500 rad/s and the orifice gain at Δp → 0, bounded by the
/// regularisation (1.25·K/√Δp_lin·β/V ≈ 20 1/s). h·|λ| ≤ 0.26 throughout, far inside
/// RK4's real-axis bound 2.78; the split coupling z ↔ ẏ is explicit at h·500 = 0.025.
/// With `integration.method = rosenbrock` the same derivative goes through
/// `rosenbrock_step` with [ẏ, p1, p2, p_s] implicit (StiffStates), so the supply line
/// and the hydraulic spring–mass no longer bound the sub-step; the friction split
/// and the spool lag (τ_v = 10 ms) then set how many sub-steps accuracy needs.
/// Pressures are clamped at 0 Pa gauge (no tension in the oil) and the piston stops
/// at ±stroke/2.
///
/// @code
///   ehctl::plant::EhsPlant<double> plant;               // EhsParams defaults, LuGre Table 2
///   auto state = plant.equilibrium_state(300.0);        // at rest, spring carrying 300 N
///   plant.step(state, 0.05, 1e-3);                      // valve command 5 %, one 1 ms tick
///   const double load_cell = plant.spring_force(state); // [N]
/// @endcode

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "ehctl/core/integrators.hpp"
#include "ehctl/core/math.hpp"
#include "ehctl/core/status.hpp"
#include "ehctl/friction/friction_model.hpp"
#include "ehctl/friction/lugre.hpp"
#include "ehctl/plant/ehs_params.hpp"

namespace ehctl::plant {

template <typename T, typename Friction = friction::Lugre<T>>
class EhsPlant {
  static_assert(friction::is_friction_model_v<Friction>, "Friction must be a friction model");

 public:
  using Scalar = T;
  using Params = EhsParams<T>;
  /// [y, ẏ, p1, p2, p_s, x_v]
  using Vector = Eigen::Matrix<T, 6, 1>;
  /// What a Rosenbrock sub-step takes implicitly: ẏ, p1, p2, p_s (the supply line and
  /// the hydraulic spring–mass with the piston's friction damping).
  using StiffStates = FixedStiffBlock<1, 4>;

  struct State {
    T position = T(0);         ///< y [m], 0 = mid-stroke, + compresses the spring
    T velocity = T(0);         ///< ẏ [m/s]
    T acceleration = T(0);     ///< ÿ over the last sub-step [m/s²]
    T p1 = T(0);               ///< chamber 1 (pushes +y) [Pa]
    T p2 = T(0);               ///< chamber 2 [Pa]
    T supply_pressure = T(0);  ///< p_s [Pa]
    T spool = T(0);            ///< normalised opening x_v [-]
    T friction_force = T(0);   ///< F_f at the start of the last sub-step [N]
    T relief_flow = T(0);      ///< Q_relief [m³/s], last sub-step
    T valve_supply_flow = T(0);  ///< Q_P drawn from the supply [m³/s], last sub-step
    T time = T(0);             ///< [s]
    typename Friction::State friction{};
  };

  explicit EhsPlant(const Params& params = Params{}, const Friction& friction = Friction{})
      : params_(params), friction_(friction) {
    status_ = params_.validate();
    if (status_) status_ = friction_.status();
    area_ = params_.area();
    v0_ = params_.chamber_volume_mid();
    orifice_ = params_.orifice_coefficient();
    relief_gain_ = params_.relief_gain();
    pump_flow_ = params_.pump_flow();
    land_leakage_ = params_.land_leakage();
  }

  const Params& params() const { return params_; }
  const Friction& friction() const { return friction_; }
  Status status() const { return status_; }
  T area() const { return area_; }

  /// At rest with the spring carrying `spring_force` [N] and the chambers holding it:
  /// p1 − p2 = F/A around p_s/2 (a closed centre seals both chambers), relief at its
  /// steady flow.
  State equilibrium_state(T spring_force = T(0)) const {
    State s;
    s.friction = friction_.initial_state();
    s.position = params_.spring_position(spring_force);
    s.supply_pressure = params_.relief_pressure + pump_flow_ / relief_gain_;
    const T dp = spring_force / area_;
    s.p1 = std::max(s.supply_pressure / T(2) + dp / T(2), T(0));
    s.p2 = std::max(s.supply_pressure / T(2) - dp / T(2), T(0));
    return s;
  }

  /// Load-cell force: the spring's [N].
  T spring_force(const State& s) const { return params_.spring_force(s.position); }
  /// Pressure-calculated force (p1 − p2)·A [N].
  T pressure_force(const State& s) const { return (s.p1 - s.p2) * area_; }

  /// Valve flows [m³/s] into chamber 1, into chamber 2, and drawn from the supply.
  struct Flows {
    T q1, q2, supply;
  };
  Flows valve_flows(T spool, T p1, T p2, T ps) const {
    const T xp = std::max(spool, T(0));
    const T xn = std::max(-spool, T(0));
    const T lin = params_.orifice_linear_region;
    const T pt = params_.tank_pressure;
    const T in1 = orifice_ * xp * signed_sqrt(ps - p1, lin);
    const T in2 = orifice_ * xn * signed_sqrt(ps - p2, lin);
    // Laminar leakage across the four lands (ehs_params.hpp, valve_radial_clearance).
    const T g = land_leakage_;
    const T q1 = in1 - orifice_ * xn * signed_sqrt(p1 - pt, lin) + g * (ps - p1) - g * (p1 - pt);
    const T q2 = in2 - orifice_ * xp * signed_sqrt(p2 - pt, lin) + g * (ps - p2) - g * (p2 - pt);
    return {q1, q2, in1 + in2 + g * (T(2) * ps - p1 - p2)};
  }

  /// Advance one tick of `dt` [s] with the valve command `command` (normalised,
  /// saturated to [−1, 1]; a non-finite command closes the valve) held.
  void step(State& s, T command, T dt) const {
    const T u = std::isfinite(command) ? clamp(command, T(-1), T(1)) : T(0);
    const int n = params_.integration.substeps(params_.substeps);
    const T h = dt / T(n);
    for (int i = 0; i < n; ++i) substep(s, u, h);
    s.time += dt;
  }

  /// The true friction [N] at velocity v, chamber pressures p1, p2 and position y: the
  /// friction model's force with the seal effects of `params().seal_friction`
  /// (ehs_seal_friction.hpp; the micro-damping fade needs a LuGre model).
  T true_friction(const typename Friction::State& fs, T v, T p1, T p2, T y) const {
    const auto& seal = params_.seal_friction;
    T f = friction_.force(fs, v);
    if constexpr (std::is_same_v<Friction, friction::Lugre<T>>) {
      if (seal.is_seal()) {
        const auto& branch = friction_.branch(fs, v);
        f -= (T(1) - seal.micro_damping(v, branch.v_s)) * branch.sigma1 *
             friction_.bristle_rate(fs, v);
      }
    }
    return seal.scale(p1, p2, y) * f;
  }

 private:
  Vector derivative(const State& s, T u, const Vector& x) const {
    const Params& p = params_;
    const T y = x(0), v = x(1), p1 = std::max(x(2), T(0)), p2 = std::max(x(3), T(0));
    const T ps = std::max(x(4), T(0)), spool = x(5);
    const Flows q = valve_flows(spool, p1, p2, ps);
    const T leak = p.leakage * (p1 - p2);
    const T half = p.stroke / T(2);
    const T v1 = std::max(v0_ + area_ * y, p.dead_volume);
    const T v2 = std::max(v0_ - area_ * y, p.dead_volume);
    const T relief = relief_gain_ * std::max(ps - p.relief_pressure, T(0));
    Vector dx;
    dx(0) = v;
    const T friction = true_friction(s.friction, v, p1, p2, y);
    T accel = (area_ * (p1 - p2) - friction - p.spring_force(y)) / p.mass;
    // End stops: the piston cannot push further into the cylinder heads.
    if ((y >= half && accel > T(0) && v >= T(0)) || (y <= -half && accel < T(0) && v <= T(0)))
      accel = T(0);
    dx(1) = accel;
    dx(2) = p.bulk_modulus / v1 * (q.q1 - area_ * v - leak);
    dx(3) = p.bulk_modulus / v2 * (q.q2 + area_ * v + leak);
    if (x(2) <= T(0) && dx(2) < T(0)) dx(2) = T(0);  // no tension: the oil cavitates at 0
    if (x(3) <= T(0) && dx(3) < T(0)) dx(3) = T(0);
    dx(4) = p.bulk_modulus / p.supply_volume * (pump_flow_ - relief - q.supply);
    dx(5) = (u - spool) / p.spool_time_constant;
    return dx;
  }

  void substep(State& s, T u, T h) const {
    Vector x;
    x << s.position, s.velocity, s.p1, s.p2, s.supply_pressure, s.spool;
    const T v_before = s.velocity;
    auto f = [&](T /*t*/, const Vector& y) { return derivative(s, u, y); };
    Vector next = integration_step(params_.integration, f, s.time, x, h, StiffStates{});
    s.friction_force = true_friction(s.friction, v_before, s.p1, s.p2, s.position);
    friction_.step(s.friction, v_before, h);

    const T half = params_.stroke / T(2);
    if (next(0) > half) {
      next(0) = half;
      if (next(1) > T(0)) next(1) = T(0);
    } else if (next(0) < -half) {
      next(0) = -half;
      if (next(1) < T(0)) next(1) = T(0);
    }
    s.acceleration = (next(1) - v_before) / h;
    s.position = next(0);
    s.velocity = next(1);
    s.p1 = std::max(next(2), T(0));
    s.p2 = std::max(next(3), T(0));
    s.supply_pressure = std::max(next(4), T(0));
    s.spool = next(5);
    const Flows q = valve_flows(s.spool, s.p1, s.p2, s.supply_pressure);
    s.valve_supply_flow = q.supply;
    s.relief_flow = relief_gain_ * std::max(s.supply_pressure - params_.relief_pressure, T(0));
  }

  Params params_;
  Friction friction_;
  Status status_;
  T area_ = T(0);
  T v0_ = T(0);
  T orifice_ = T(0);
  T relief_gain_ = T(0);
  T pump_flow_ = T(0);
  T land_leakage_ = T(0);
};

using EhsPlantd = EhsPlant<double>;
using EhsPlantf = EhsPlant<float>;

}  // namespace ehctl::plant
