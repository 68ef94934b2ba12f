#include "sim/ehb_mode_scenarios.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "ehctl/control/brake_blending.hpp"
#include "ehctl/control/ehb_booster.hpp"
#include "ehctl/control/pressure_map.hpp"
#include "ehctl/plant/ehb_backup_relation.hpp"
#include "ehctl/reference/pedal_profile.hpp"
#include "errors.hpp"
#include "sim/ehb_scenario.hpp"
#include "sim/ehs_scenario.hpp"  // bad_input

namespace ehctl::sim {
namespace {

// A figure the run does not define (written as null).
constexpr double kUndefined = std::numeric_limits<double>::quiet_NaN();

// ehb-failsafe: the driver applies to 60 mm of pedal (≈ 3.2 MPa on the default map) by
// 0.7 s and holds; the controller fails at fault_time (1.0 s); the driver brakes on,
// pressing further to 80 mm at 1.5 s, holds, then lifts the foot (1.8 → 2.0 s, a quick
// release) and rests until 2.6 s: 300 ms of rest to judge the residual pressure, and
// 300 ms more.
constexpr reference::PedalProfile<double, 8> kFailSafePedal{{{{0.0, 0.0},
                                                             {0.2, 0.0},
                                                             {0.7, 0.060},
                                                             {1.3, 0.060},
                                                             {1.5, 0.080},
                                                             {1.8, 0.080},
                                                             {2.0, 0.0},
                                                             {2.6, 0.0}}}};
constexpr double kFailSafeReleaseStart = 1.8;
constexpr double kFailSafeReleaseEnd = 2.0;
// The relation is judged where it gives at least this much [Pa] (a relative error
// near 0 MPa says nothing).
constexpr double kBackupJudgedFrom = 0.5e6;
constexpr double kResidualAfter = 0.3;  // [s] after the release

// ehb-boost: pedal force at the pad [N]: moderate 150 N by 0.7 s, firmer 250 N from
// 1.8 s, released by 3.0 s; 3.5 s in all. The push rod gets pedal_ratio times it.
constexpr reference::PedalProfile<double, 8> kBoostPedalForce{{{{0.0, 0.0},
                                                               {0.2, 0.0},
                                                               {0.7, 150.0},
                                                               {1.5, 150.0},
                                                               {1.8, 250.0},
                                                               {2.5, 250.0},
                                                               {3.0, 0.0},
                                                               {3.5, 0.0}}}};
// Holds over which the achieved ratio is judged (after each apply has settled).
struct Window {
  double from, to;
};
constexpr Window kBoostHolds[] = {{0.9, 1.5}, {2.0, 2.5}};

// ehb-regen: the driver presses 60 mm of pedal by 0.8 s (≈ 3.4 m/s² demanded on the
// default map and car) and holds it until the car has stopped, releases at 7.0-7.5 s;
// 8 s in all. From 20 m/s the machine is first power-limited, then torque-limited,
// and fades out below 4 m/s: the friction share changes under a steady pedal.
constexpr reference::PedalProfile<double, 6> kRegenPedal{{{{0.0, 0.0},
                                                          {0.3, 0.0},
                                                          {0.8, 0.060},
                                                          {7.0, 0.060},
                                                          {7.5, 0.0},
                                                          {8.0, 0.0}}}};
// Deceleration is scored while the car moves and the driver demands one, from the end of
// the apply ramp on (the brakes' own lag on the ramp is not blending error).
constexpr double kRegenScoredFrom = 0.8;

bool in_windows(double t) {
  for (const Window& w : kBoostHolds)
    if (t >= w.from && t < w.to) return true;
  return false;
}

template <typename T>
EhbModeRunResult run_modes(const EhbScenarioOptions& o) {
  const EhbModeScenarioParams& mp = o.modes;
  if (const Status s = mp.validate(); !s) bad_input("scenario", s);
  const EhbSimPlant ehb = make_ehb_plant(o);
  plant::EhbSensors<double> sensors(o.sensors, o.seed);
  const auto chain = make_ehb_controller<T>(o);
  const plant::EhbFailSafe<double> supervisor;
  const vehicle::LongitudinalVehicle<double> car(mp.vehicle);
  const vehicle::RegenLimit<double> regen(mp.regen);
  const control::EhbBooster<double> booster({mp.boost_ratio, o.plant.piston_area});
  const control::PressureMap<double> map(o.controller.map);

  auto plant_state = ehb.initial_state();
  const plant::EhbMode working = ehb_working_mode(o.scenario);
  ehb.set_mode(plant_state, working);
  ehb.settle_valves(plant_state);
  auto chain_state = chain.initial_state();
  auto sup = supervisor.initial_state();
  auto car_state = car.initial_state(o.scenario == "ehb-regen" ? mp.initial_speed : 0.0);

  const bool regen_run = o.scenario == "ehb-regen";
  const bool boost_run = o.scenario == "ehb-boost";
  const bool failsafe_run = o.scenario == "ehb-failsafe";
  const double duration = ehb_mode_scenario_duration(o.scenario);
  const auto ticks = static_cast<std::size_t>(std::llround(duration / kEhbTick));
  EhbMetricsAccumulator scoring(o.scenario);
  EhbFailSafeScoring failsafe(o.plant, mp);
  metrics::ErrorStatistics<double> decel, ratio, feel;

  EhbModeRunResult run;
  auto& tr = run.result.trace;
  auto& mt = run.mode;
  for (std::size_t k = 0; k < ticks; ++k) {
    const double t = double(k) * kEhbTick;
    EhbReference ref;
    double rod_force = 0, demand_decel = 0, regen_torque = 0;
    if (boost_run) {
      rod_force = kBoostPedalForce.value(t) * o.plant.pedal_ratio;
      ref.pressure_request_pa = booster.pressure_request(rod_force);
    } else if (regen_run) {
      // The pedal means what it means on a conventional brake: the deceleration the
      // map's pressure gives on this car. The ECU reads the true stroke here (the
      // blending is judged, not the pedal sensor).
      ref.pedal_stroke_m = kRegenPedal.value(t);
      const double demand_torque =
          car.friction_torque(map.pressure(ref.pedal_stroke_m));
      demand_decel = car.deceleration(demand_torque);
      const auto split = control::blend_brakes(
          demand_torque, regen.max_wheel_torque(car_state.speed, mp.vehicle.wheel_radius),
          mp.vehicle.brake_torque_per_pa);
      regen_torque = car_state.speed > 0 ? split.regen_torque : 0.0;
      ref.pressure_request_pa = split.friction_pressure;
    } else {
      ref = ehb_reference(o.scenario, t);
    }

    const auto m = sensors.sample(plant_state, ref.pedal_stroke_m, o.plant.circuit_count);
    const auto control = chain.step(chain_state, ehb_controller_input<T>(ref, m));
    double torque = double(control.command);
    const double p_des = double(control.reference);
    bool fault = control.fault;
    const bool arrived = ehb_inject_controller_fault(mp, o.scenario, t, torque, fault);
    const auto health = supervisor.classify(arrived, torque, fault, o.plant.torque_limit);
    const auto out = supervisor.step(sup, health, torque);
    if (out.changed) supervisor.apply(ehb, plant_state, out, working);

    const double p_true = plant_state.master_pressure;
    if (health == plant::EhbCommandHealth::kHealthy) scoring.add(t, p_des, p_true, m.master_pressure);
    if (failsafe_run)
      failsafe.add(std::int64_t(k), t, health, out.backup, plant_state.driver_force, p_true);
    // Pedal feel at the pad [N] while the pedal is pressed past its port.
    if (regen_run && plant_state.push_rod_stroke > o.plant.pedal_cylinder.port_stroke)
      feel.add(t, ehb_simulator_rod_force(o.plant, plant_state.push_rod_stroke) / o.plant.pedal_ratio,
               plant_state.driver_force / o.plant.pedal_ratio);
    if (boost_run && in_windows(t) && rod_force > 0)
      ratio.add(t, mp.boost_ratio, p_true * o.plant.piston_area / rod_force);

    tr.t_s.push_back(t);
    tr.pedal_stroke_m.push_back(ref.pedal_stroke_m);
    tr.p_des_pa.push_back(p_des);
    tr.p_m_pa.push_back(p_true);
    tr.p_m_measured_pa.push_back(m.master_pressure);
    tr.p_w_pa.push_back(plant_state.wheel_pressure[0]);
    tr.friction_torque_nm.push_back(plant_state.friction_torque);
    tr.motor_speed_rad_s.push_back(plant_state.omega);
    tr.piston_stroke_m.push_back(plant_state.piston_stroke);
    tr.friction_compensation_nm.push_back(double(control.estimate));
    tr.fault.push_back(health == plant::EhbCommandHealth::kHealthy ? 0 : 1);
    mt.mode.push_back(static_cast<int>(plant_state.mode));
    mt.push_rod_force_n.push_back(plant_state.driver_force);
    mt.backup_pressure_pa.push_back(failsafe_run ? failsafe.backup_pressure(plant_state.driver_force)
                                                 : kUndefined);

    // The driver: a stroke profile (the foot follows it), or in ehb-boost a force.
    plant::EhbInput<double> u;
    u.motor_torque = out.motor_torque;
    u.push_rod_stroke = o.plant.push_rod_stroke(ref.pedal_stroke_m);
    u.driver_force = rod_force;
    ehb.step(plant_state, u, kEhbTick);
    tr.motor_torque_nm.push_back(plant_state.motor_torque);

    if (regen_run) {
      const bool moving = car_state.speed > 0;
      car.step(car_state, plant_state.wheel_pressure[0], regen_torque, kEhbTick);
      if (moving && t >= kRegenScoredFrom && demand_decel > 0)
        decel.add(t, demand_decel, car_state.deceleration);
    }
    mt.speed_m_s.push_back(car_state.speed);
    mt.demand_decel_m_s2.push_back(demand_decel);
    mt.decel_m_s2.push_back(car_state.deceleration);
    mt.regen_torque_nm.push_back(regen_torque);
  }

  EhbMetrics mx = scoring.metrics();
  if (failsafe_run) {
    mx.mode = failsafe.metrics();
  } else if (boost_run) {
    mx.mode.push_back({"boost_ratio_error_pct",
                       ratio.count() > 0 ? 100.0 * ratio.mean_abs_error() / mp.boost_ratio : kUndefined});
  } else if (regen_run) {
    // The pedal simulator is not in the plant yet: no pedal-feel figure (null).
    mx.mode.push_back({"decel_rmse_mps2", decel.count() > 0 ? decel.rmse() : kUndefined});
    mx.mode.push_back({"regen_energy_j", car_state.regen_energy});
    mx.mode.push_back({"friction_energy_j", car_state.friction_energy});
    mx.mode.push_back({"pedal_feel_error_n", feel.count() > 0 ? feel.rmse() : kUndefined});
  }
  run.result.metrics = mx;
  run.result.duration_s = duration;
  return run;
}

}  // namespace

bool is_ehb_mode_scenario(const std::string& s) {
  return s == "ehb-boost" || s == "ehb-regen" || s == "ehb-failsafe";
}

double ehb_mode_scenario_duration(const std::string& s) {
  if (s == "ehb-boost") return kBoostPedalForce.end_time();
  if (s == "ehb-regen") return kRegenPedal.end_time();
  return kFailSafePedal.end_time();
}

plant::EhbMode ehb_working_mode(const std::string& s) {
  if (s == "ehb-boost") return plant::EhbMode::kBoost;
  // Under the driver's pedal the EHB runs brake-by-wire: the simulator takes the pedal.
  if (s == "ehb-regen" || s == "ehb-failsafe" || s == "ehb-pedal") return plant::EhbMode::kBrakeByWire;
  return plant::EhbMode::kActive;
}

double ehb_failsafe_pedal_stroke(double t) { return kFailSafePedal.value(t); }
double ehb_failsafe_release_time() { return kFailSafeReleaseEnd; }

bool ehb_inject_controller_fault(const EhbModeScenarioParams& p, const std::string& scenario,
                                 double t, double& torque, bool& fault) {
  if (scenario != "ehb-failsafe" || t < p.fault_time) return true;
  switch (p.fault) {
    case EhbControllerFault::kNone: return true;
    case EhbControllerFault::kSilent: return false;
    case EhbControllerFault::kFaultFlag:
      torque = 0;
      fault = true;
      return true;
    case EhbControllerFault::kNonFinite:
      torque = kUndefined;
      return true;
  }
  return true;
}

double ehb_simulator_rod_force(const plant::EhbParams<double>& p, double x_r) {
  const auto& pc = p.pedal_cylinder;
  double f = pc.return_force(x_r);
  if (x_r > pc.port_stroke) {
    // The pedal's fluid past the port fills the simulator (its chamber stiff, the
    // pedal cylinder's compression neglected beside the springs).
    const double travel = (x_r - pc.port_stroke) * pc.area / p.simulator.area;
    f += p.simulator.spring_force(travel) * pc.area / p.simulator.area;
  }
  return f;
}

EhbFailSafeScoring::EhbFailSafeScoring(const plant::EhbParams<double>& plant,
                                       const EhbModeScenarioParams& p)
    : settle_s_(p.backup_settle_time) {
  // The relation on a 0.05 MPa grid up to 30 MPa (0.1 % of a 5 MPa reading between
  // points: the curve is smooth).
  const plant::EhbBackupRelation<double> relation(plant);
  for (int i = 0; i <= 600; ++i) {
    const double p_m = 0.05e6 * i;
    force_n_.push_back(relation.at_pressure(p_m).push_rod_force);
    pressure_pa_.push_back(p_m);
  }
}

double EhbFailSafeScoring::backup_pressure(double f) const {
  if (!(f > force_n_.front())) return 0.0;
  if (!(f < force_n_.back())) return pressure_pa_.back();
  const auto hi = std::upper_bound(force_n_.begin(), force_n_.end(), f);
  const std::size_t i = static_cast<std::size_t>(hi - force_n_.begin());
  const double w = (f - force_n_[i - 1]) / (force_n_[i] - force_n_[i - 1]);
  return pressure_pa_[i - 1] + w * (pressure_pa_[i] - pressure_pa_[i - 1]);
}

void EhbFailSafeScoring::add(std::int64_t k, double t, plant::EhbCommandHealth health,
                             bool backup, double push_rod_force_n, double p_m) {
  if (health == plant::EhbCommandHealth::kHealthy)
    first_unhealthy_ = -1;
  else if (first_unhealthy_ < 0)
    first_unhealthy_ = k;
  // The last entry into backup counts (a realtime run on a stalled host may have
  // tripped and recovered before the fault that matters).
  if (backup && !backup_) {
    trip_tick_ = k;
    trip_time_ = t;
    ticks_to_backup_ = double(k - first_unhealthy_ + 1);
  }
  backup_ = backup;
  if (backup) ++backup_ticks_;
  const double relation = backup_pressure(push_rod_force_n);
  if (backup && t >= trip_time_ + settle_s_ && t < kFailSafeReleaseStart &&
      relation >= kBackupJudgedFrom)
    max_rel_error_ = std::max(max_rel_error_, std::abs(p_m - relation) / relation);
  if (t >= kFailSafeReleaseEnd + kResidualAfter) residual_ = std::max(residual_, p_m);
}

std::vector<EhbNamedMetric> EhbFailSafeScoring::metrics() const {
  std::vector<EhbNamedMetric> m;
  m.push_back({"ticks_to_backup", ticks_to_backup()});
  m.push_back({"backup_pressure_error_pct", backup_pressure_error_pct()});
  m.push_back({"residual_pressure_mpa", residual_pressure_mpa()});
  return m;
}

double EhbFailSafeScoring::ticks_to_backup() const { return trip_tick_ >= 0 ? ticks_to_backup_ : kUndefined; }
double EhbFailSafeScoring::backup_pressure_error_pct() const {
  return max_rel_error_ >= 0 ? 100.0 * max_rel_error_ : kUndefined;
}
double EhbFailSafeScoring::residual_pressure_mpa() const {
  return residual_ >= 0 ? residual_ * 1e-6 : kUndefined;
}

EhbRunResult run_ehb_mode_scenario(const EhbScenarioOptions& options) {
  return run_ehb_mode_scenario_traced(options).result;
}

EhbModeRunResult run_ehb_mode_scenario_traced(const EhbScenarioOptions& options) {
  if (!is_ehb_mode_scenario(options.scenario))
    throw cli::InputError("unknown EHB mode scenario '" + options.scenario + "'");
  return options.scalar == Scalar::kFloat ? run_modes<float>(options) : run_modes<double>(options);
}

}  // namespace ehctl::sim
