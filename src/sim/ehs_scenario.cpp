#include "sim/ehs_scenario.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "errors.hpp"
#include "ehctl/friction/lugre_steady.hpp"
#include "ehctl/identification/four_line_fit.hpp"
#include "ehctl/identification/lugre_dynamic_fit.hpp"
#include "ehctl/identification/lugre_steady_fit.hpp"
#include "ehctl/metrics.hpp"
#include "ehctl/reference/sine.hpp"
#include "ehctl/reference/square.hpp"

namespace ehctl::sim {
namespace {

constexpr double kTick = kEhsTick;

[[noreturn]] void bad(const std::string& what, const Status& s) {
  throw cli::InputError(what + "." + s.field() + ": " + s.rule());
}

// The plant's true friction with the mismatch scale: every force term of LuGre
// (f_c, f_s, σ0, σ1, σ2) times `scale`, so z_ss = g/σ0 and v_s are unchanged and
// F(t) is exactly scaled.
friction::LugreParams<double> scaled(friction::LugreParams<double> p, double scale) {
  for (auto* b : {&p.positive, &p.negative}) {
    b->f_c *= scale;
    b->f_s *= scale;
    b->sigma0 *= scale;
    b->sigma1 *= scale;
    b->sigma2 *= scale;
  }
  return p;
}

plant::EhsPlant<double> make_plant(const plant::EhsParams<double>& params,
                                   const friction::LugreParams<double>& truth, double scale) {
  if (const Status s = params.validate(); !s) bad("plant", s);
  if (const Status s = truth.validate(); !s) bad("plant.friction", s);
  if (!(scale > 0) || !std::isfinite(scale))
    throw cli::InputError("plant.friction.scale: must be > 0");
  return plant::EhsPlant<double>(params, friction::Lugre<double>(scaled(truth, scale)));
}

template <typename To>
friction::LugreParams<To> cast_lugre(const friction::LugreParams<double>& p) {
  friction::LugreParams<To> q;
  auto branch = [](const friction::LugreParams<double>::Branch& b) {
    return typename friction::LugreParams<To>::Branch{To(b.f_c),    To(b.f_s),    To(b.v_s),
                                                      To(b.sigma0), To(b.sigma1), To(b.sigma2)};
  };
  q.positive = branch(p.positive);
  q.negative = branch(p.negative);
  return q;
}

template <typename To>
typename control::EhsForceController<To>::Params cast_controller(
    const control::EhsForceController<double>::Params& p) {
  typename control::EhsForceController<To>::Params q;
  q.type = p.type;
  q.compensation = p.compensation;
  q.area = To(p.area);
  q.velocity_filter = To(p.velocity_filter);
  q.compensator = cast_lugre<To>(p.compensator);
  q.pid.kp = To(p.pid.kp);
  q.pid.ki = To(p.pid.ki);
  q.pid.kd = To(p.pid.kd);
  q.pid.derivative_filter = To(p.pid.derivative_filter);
  q.pid.output_min = To(p.pid.output_min);
  q.pid.output_max = To(p.pid.output_max);
  q.pid.anti_windup = p.pid.anti_windup;
  q.pid.tracking_time = To(p.pid.tracking_time);
  q.fuzzy.error_scale = To(p.fuzzy.error_scale);
  q.fuzzy.friction_scale = To(p.fuzzy.friction_scale);
  q.fuzzy.error_rate_scale = To(p.fuzzy.error_rate_scale);
  q.fuzzy.output_scale = To(p.fuzzy.output_scale);
  q.fuzzy.derivative_filter = To(p.fuzzy.derivative_filter);
  q.fuzzy.conjunction = p.fuzzy.conjunction;
  auto& s = q.smc;
  const auto& d = p.smc;
  s.area = To(d.area);
  s.chamber_volume = To(d.chamber_volume);
  s.bulk_modulus = To(d.bulk_modulus);
  s.orifice_coefficient = To(d.orifice_coefficient);
  s.leakage = To(d.leakage);
  s.min_pressure_drop = To(d.min_pressure_drop);
  s.lambda = To(d.lambda);
  s.reaching_rate = To(d.reaching_rate);
  s.switching_gain = To(d.switching_gain);
  s.boundary_layer = To(d.boundary_layer);
  return q;
}

// Error at the maximum force command (paper B's "Fmax error"): for the sine the mean
// |F_cmd − F_loadcell| over ±50 ms around each instant of maximum command; for the
// square the mean over the last 10 % of each high plateau ("at maximum compression").
class MaxForceWindows {
 public:
  explicit MaxForceWindows(const EhsScenarioOptions& o) : o_(o) {}
  bool contains(double t) const {
    const double P = o_.period_s;
    if (o_.scenario == "ehs-sine") {
      const double phase = std::fmod(t, P);  // maxima at P/2 + kP
      return std::abs(phase - P / 2) <= 0.05;
    }
    // square: high on [P/2, P) of each period (starts low)
    const double phase = std::fmod(t, P);
    return phase >= P - 0.1 * P / 2 && phase < P;
  }

 private:
  const EhsScenarioOptions& o_;
};

template <typename T>
EhsRunResult run_typed(const EhsScenarioOptions& o) {
  const auto plant = make_plant(o.plant, o.plant_friction, o.friction_scale);
  if (const Status s = o.sensors.validate(); !s) bad("sensors", s);
  if (const Status s = o.controller.validate(); !s) bad("controller", s);
  const auto params = cast_controller<T>(o.controller);
  const control::EhsForceController<T> controller(params);
  if (const Status s = controller.status(); !s) bad("controller", s);
  plant::EhsSensors<double> sensors(o.sensors, o.seed);

  auto state = plant.equilibrium_state(ehs_force_command(o, 0.0));
  auto ctl = controller.initial_state();
  EhsRunResult r;
  const auto n = static_cast<std::size_t>(std::llround(o.duration_s / kTick));
  auto& tr = r.trace;
  for (auto* v : {&tr.t_s, &tr.force_command_n, &tr.load_cell_n, &tr.spring_force_n,
                  &tr.pressure_force_n, &tr.friction_n, &tr.friction_estimate_n,
                  &tr.valve_command, &tr.spool, &tr.position_m, &tr.velocity_m_s,
                  &tr.velocity_estimate_m_s, &tr.p1_pa, &tr.p2_pa, &tr.supply_pa})
    v->reserve(n + 1);
  metrics::ErrorStatistics<double> all, at_max;
  const MaxForceWindows windows(o);
  for (std::size_t k = 0; k <= n; ++k) {
    const double t = double(k) * kTick;
    double rate = 0;
    const double command = ehs_force_command(o, t, &rate);
    const double spring = plant.spring_force(state);
    const auto m = sensors.sample(state, spring);
    typename control::EhsForceController<T>::Input in;
    in.force_command = T(command);
    in.force_command_rate = T(rate);
    in.p1 = T(m.p1);
    in.p2 = T(m.p2);
    in.supply_pressure = T(m.supply_pressure);
    in.position = T(m.position);
    const double u = double(controller.step(ctl, in, T(kTick)));

    all.add(t, command, m.load_cell);
    if (windows.contains(t)) at_max.add(t, command, m.load_cell);
    tr.t_s.push_back(t);
    tr.force_command_n.push_back(command);
    tr.load_cell_n.push_back(m.load_cell);
    tr.spring_force_n.push_back(spring);
    tr.pressure_force_n.push_back(double(ctl.pressure_force));
    tr.friction_n.push_back(plant.friction().force(state.friction, state.velocity));
    tr.friction_estimate_n.push_back(double(ctl.friction_estimate));
    tr.valve_command.push_back(u);
    tr.spool.push_back(state.spool);
    tr.position_m.push_back(state.position);
    tr.velocity_m_s.push_back(state.velocity);
    tr.velocity_estimate_m_s.push_back(double(ctl.velocity));
    tr.p1_pa.push_back(state.p1);
    tr.p2_pa.push_back(state.p2);
    tr.supply_pa.push_back(state.supply_pressure);
    tr.fault.push_back(ctl.fault ? 1 : 0);
    if (k < n) plant.step(state, u, kTick);
  }
  r.metrics.rmse_n = all.rmse();
  r.metrics.max_abs_error_n = all.max_abs_error();
  r.metrics.error_at_max_force_n = at_max.mean_abs_error();
  return r;
}

// ---- identification ----------------------------------------------------------------

// A PI velocity loop on the encoder, with flow feedforward from the orifice law
// (the rig's identification loop; paper A §5.2, paper B §3.2).
struct Sample {
  double t, y, p_force;  // encoder position [m], (p1 − p2)·A from the pressure sensors [N]
};

std::vector<Sample> velocity_run(const EhsIdentificationOptions& o, const plant::EhsPlant<double>& plant,
                                 std::uint64_t seed, double y0, double duration,
                                 double (*v_ref_of)(double, double), double arg) {
  plant::EhsSensors<double> sensors(o.sensors, seed);
  auto s = plant.equilibrium_state(0.0);
  s.position = y0;
  const double area = plant.area();
  const double k_orifice = o.plant.orifice_coefficient();
  double y_ref = y0, v_hat = 0, last_y = 0;
  bool first = true;
  std::vector<Sample> out;
  const auto n = static_cast<std::size_t>(std::llround(duration / kTick));
  out.reserve(n + 1);
  const double tau = 0.005;
  for (std::size_t k = 0; k <= n; ++k) {
    const double t = double(k) * kTick;
    const auto m = sensors.sample(s, 0.0);
    if (first) {
      last_y = m.position;
      first = false;
    }
    v_hat = (tau * v_hat + (m.position - last_y)) / (tau + kTick);
    last_y = m.position;
    const double v_ref = v_ref_of(t, arg);
    const double p_load = m.p1 - m.p2;
    double ff = 0;
    if (o.feedforward != 0) {
      const double drop = std::max((m.supply_pressure - (v_ref >= 0 ? p_load : -p_load)) / 2, 2e5);
      ff = area * v_ref / (k_orifice * std::sqrt(drop));
    }
    const double u =
        clamp(ff + o.velocity_kp * (v_ref - v_hat) + o.velocity_ki * (y_ref - m.position), -1.0, 1.0);
    out.push_back({t, m.position, p_load * area});
    y_ref += v_ref * kTick;
    if (k < n) plant.step(s, u, kTick);
  }
  return out;
}

double constant_velocity(double /*t*/, double v) { return v; }
double constant_acceleration(double t, double a) { return a * t; }

// Mean velocity and friction over [t0, t1] from the samples: v from the encoder
// displacement, F = mean((p1 − p2)·A) − m·a, a from the velocity change across the
// window (both halves' displacement slopes).
void window_average(const std::vector<Sample>& run, double t0, double t1, double mass, double& v,
                    double& f, double* ripple = nullptr) {
  std::size_t i0 = 0, i1 = run.size() - 1;
  while (i0 < run.size() && run[i0].t < t0) ++i0;
  while (i1 > 0 && run[i1].t > t1) --i1;
  const std::size_t mid = (i0 + i1) / 2;
  v = (run[i1].y - run[i0].y) / (run[i1].t - run[i0].t);
  const double v_a = (run[mid].y - run[i0].y) / (run[mid].t - run[i0].t);
  const double v_b = (run[i1].y - run[mid].y) / (run[i1].t - run[mid].t);
  const double a = (v_b - v_a) / ((run[i1].t - run[i0].t) / 2);
  double sum = 0;
  for (std::size_t i = i0; i <= i1; ++i) sum += run[i].p_force;
  const double mean = sum / double(i1 - i0 + 1);
  f = mean - mass * a;
  if (ripple) {
    double sq = 0;
    for (std::size_t i = i0; i <= i1; ++i) sq += (run[i].p_force - mean) * (run[i].p_force - mean);
    *ripple = std::sqrt(sq / double(i1 - i0 + 1));
  }
}

std::string status_text(const Status& s) { return std::string(s.field()) + ": " + s.rule(); }

}  // namespace

const std::vector<std::string>& ehs_scenarios() {
  static const std::vector<std::string> names = {"ehs-sine", "ehs-square"};
  return names;
}

bool is_ehs_scenario(const std::string& name) {
  const auto& names = ehs_scenarios();
  return std::find(names.begin(), names.end(), name) != names.end();
}

double ehs_force_command(const EhsScenarioOptions& o, double t, double* rate) {
  if (o.scenario == "ehs-square") {
    // Starts low, high for the second half of every period (so the plant starts at rest).
    const reference::Square<double> sq{o.low_n, o.high_n, o.period_s, 0.5, o.period_s / 2};
    if (rate) *rate = 0;
    return sq.value(t);
  }
  const auto sine = reference::Sine<double>::between(o.low_n, o.high_n, o.period_s);
  if (rate) {
    constexpr double kTwoPi = 6.283185307179586;
    *rate = sine.amplitude * kTwoPi / o.period_s *
            std::cos(kTwoPi * t / o.period_s + sine.phase);
  }
  return sine.value(t);
}

EhsRunResult run_ehs_scenario(const EhsScenarioOptions& options) {
  if (!is_ehs_scenario(options.scenario))
    throw cli::InputError("unknown EHS scenario '" + options.scenario + "'");
  if (!(options.duration_s > 0) || !(options.period_s > 0) || !(options.high_n >= options.low_n))
    throw cli::InputError("scenario: duration, period > 0 and high >= low required");
  return options.scalar == Scalar::kFloat ? run_typed<float>(options) : run_typed<double>(options);
}

EhsIdentificationResult run_ehs_identification(const EhsIdentificationOptions& o) {
  plant::EhsParams<double> params = o.plant;
  params.spring_connected = false;  // the rig's spring is unhooked for these runs
  const auto plant = make_plant(params, o.plant_friction, o.friction_scale);
  if (const Status s = o.sensors.validate(); !s) bad("sensors", s);
  const double mass = params.mass;
  EhsIdentificationResult r;
  std::uint64_t seed = o.seed;

  // 1. Steady state: constant velocities −0.1…0.1 m/s (paper B §3.2): 12 log-spaced
  //    speeds 0.5–20 mm/s and 25, 40, 60, 80, 100 mm/s per direction.
  std::vector<double> speeds;
  for (int i = 0; i < 12; ++i) speeds.push_back(0.0005 * std::pow(40.0, i / 11.0));
  for (double v : {0.025, 0.04, 0.06, 0.08, 0.1}) speeds.push_back(v);
  for (double sign : {1.0, -1.0}) {
    for (double speed : speeds) {
      const double v_ref = sign * speed;
      // Settle over at least 3 mm of travel: the bristles need ~5 times g/σ0
      // (0.6 mm for the negative branch) to reach their steady deflection.
      const double settle = std::max(1.5, 0.003 / speed);
      const auto run = velocity_run(o, plant, seed++, -sign * 0.2, settle + 1.0,
                                    &constant_velocity, v_ref);
      double v, f, ripple;
      window_average(run, settle, settle + 1.0, mass, v, f, &ripple);
      r.steady_ripple.push_back(ripple);
      r.steady_v.push_back(v);
      r.steady_f.push_back(f);
    }
  }
  // A run is steady only if the pressure force is: in the Stribeck band (≈ 3–15 mm/s)
  // LuGre's σ1 term damps negatively (dż/dv < 0 there) and the hydraulic resonance
  // (≈ 110 Hz, almost undamped) turns into a limit cycle whose mean friction lies
  // below F_ss(mean v). As on the rig, such runs are recognised by their pressure
  // ripple — above 1.3 × the quietest run's, which is the sensor noise — and left out.
  const double quietest = *std::min_element(r.steady_ripple.begin(), r.steady_ripple.end());
  std::vector<double> fit_v, fit_f;
  for (std::size_t i = 0; i < r.steady_v.size(); ++i) {
    const bool steady_run = r.steady_ripple[i] <= 1.3 * quietest;
    r.steady_used.push_back(steady_run ? 1 : 0);
    if (!steady_run) continue;
    fit_v.push_back(r.steady_v[i]);
    fit_f.push_back(r.steady_f[i]);
  }
  const auto steady = identification::fit_lugre_steady(fit_v.data(), fit_f.data(), fit_v.size());
  r.lugre_steady = steady.params;
  r.lugre_steady_ok = bool(steady.status);
  if (!steady.status) r.lugre_steady_error = status_text(steady.status);

  // 2. Dynamic: constant accelerations 0.001…0.1 m/s² from rest, z = 0 (paper B §3.2).
  //    Velocity and acceleration offline from the encoder by central differences over
  //    ±10 ms (zero phase); friction F = (p1 − p2)·A − m·a.
  if (r.lugre_steady_ok) {
    std::vector<double> t, v, f;
    std::vector<int> id;
    int run_id = 0;
    for (double sign : {1.0, -1.0}) {
      for (double a : {0.001, 0.003, 0.01, 0.03, 0.1}) {
        const auto run = velocity_run(o, plant, seed++, -sign * 0.2, 1.0,
                                      &constant_acceleration, sign * a);
        const std::size_t w = 10;
        std::vector<double> vel(run.size(), 0.0);
        for (std::size_t i = w; i + w < run.size(); ++i)
          vel[i] = (run[i + w].y - run[i - w].y) / (run[i + w].t - run[i - w].t);
        for (std::size_t i = 2 * w; i + 2 * w < run.size(); ++i) {
          const double acc = (vel[i + w] - vel[i - w]) / (run[i + w].t - run[i - w].t);
          t.push_back(run[i].t);
          v.push_back(vel[i]);
          f.push_back(run[i].p_force - mass * acc);
          id.push_back(run_id);
        }
        ++run_id;
      }
    }
    const auto dyn = identification::fit_lugre_dynamic(t.data(), v.data(), f.data(), id.data(),
                                                       t.size(), r.lugre_steady);
    r.lugre_dynamic = dyn.params;
    r.lugre_dynamic_ok = bool(dyn.status);
    if (!dyn.status) r.lugre_dynamic_error = status_text(dyn.status);
  } else {
    r.lugre_dynamic_error = "needs the steady-state fit";
  }

  // 3. Four lines (paper A §5.2): −100…100 mm/s in 5 mm/s steps, repetitions averaged.
  const int reps = std::max(1, o.four_line_repetitions);
  std::vector<double> true_f;
  const friction::LugreSteady<double> truth(scaled(o.plant_friction, o.friction_scale));
  for (int i = -20; i <= 20; ++i) {
    if (i == 0) continue;
    const double v_ref = 0.005 * i;
    double v_sum = 0, f_sum = 0;
    for (int rep = 0; rep < reps; ++rep) {
      const double sign = v_ref > 0 ? 1.0 : -1.0;
      const auto run = velocity_run(o, plant, seed++, -sign * 0.2, 2.5, &constant_velocity, v_ref);
      double v, f;
      window_average(run, 1.5, 2.5, mass, v, f);
      v_sum += v;
      f_sum += f;
    }
    r.four_line_v.push_back(v_sum / reps);
    r.four_line_f.push_back(f_sum / reps);
    true_f.push_back(truth.force({}, v_ref));
  }
  const auto fit = identification::fit_four_line(r.four_line_v.data(), r.four_line_f.data(),
                                                 r.four_line_v.size());
  r.four_line = fit.params;
  r.four_line_ok = bool(fit.status);
  if (!fit.status) r.four_line_error = status_text(fit.status);
  std::vector<double> grid;
  for (int i = -20; i <= 20; ++i)
    if (i != 0) grid.push_back(0.005 * i);
  const auto ref = identification::fit_four_line(grid.data(), true_f.data(), grid.size());
  r.four_line_true = ref.params;
  return r;
}

}  // namespace ehctl::sim
