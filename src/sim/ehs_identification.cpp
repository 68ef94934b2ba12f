#include "sim/ehs_identification.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "ehctl/core/math.hpp"
#include "ehctl/friction/lugre_steady.hpp"
#include "ehctl/identification/four_line_fit.hpp"
#include "ehctl/identification/lugre_dynamic_fit.hpp"
#include "ehctl/identification/lugre_steady_fit.hpp"

namespace ehctl::sim {
namespace {

// A PI velocity loop on the encoder, with flow feedforward from the orifice law
// (the rig's identification loop; paper A §5.2, paper B §3.2).
struct Sample {
  double t, y, p_force;  // encoder position [m], (p1 − p2)·A from the pressure sensors [N]
};

std::vector<Sample> velocity_run(const EhsIdentificationOptions& o,
                                 const plant::EhsPlant<double>& plant, std::uint64_t seed,
                                 double y0, double duration, double (*v_ref_of)(double, double),
                                 double arg) {
  plant::EhsSensors<double> sensors(o.sensors, seed);
  auto s = plant.equilibrium_state(0.0);
  s.position = y0;
  const double area = plant.area();
  const double k_orifice = o.plant.orifice_coefficient();
  double y_ref = y0, v_hat = 0, last_y = 0;
  bool first = true;
  std::vector<Sample> out;
  const auto n = static_cast<std::size_t>(std::llround(duration / kEhsTick));
  out.reserve(n + 1);
  const double tau = 0.005;
  for (std::size_t k = 0; k <= n; ++k) {
    const double t = double(k) * kEhsTick;
    const auto m = sensors.sample(s, 0.0);
    if (first) {
      last_y = m.position;
      first = false;
    }
    v_hat = (tau * v_hat + (m.position - last_y)) / (tau + kEhsTick);
    last_y = m.position;
    const double v_ref = v_ref_of(t, arg);
    const double p_load = m.p1 - m.p2;
    double ff = 0;
    if (o.feedforward != 0) {
      const double drop = std::max((m.supply_pressure - (v_ref >= 0 ? p_load : -p_load)) / 2, 2e5);
      ff = area * v_ref / (k_orifice * std::sqrt(drop));
    }
    const double u = clamp(
        ff + o.velocity_kp * (v_ref - v_hat) + o.velocity_ki * (y_ref - m.position), -1.0, 1.0);
    out.push_back({t, m.position, p_load * area});
    y_ref += v_ref * kEhsTick;
    if (k < n) plant.step(s, u, kEhsTick);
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

EhsIdentificationResult run_ehs_identification(const EhsIdentificationOptions& o) {
  plant::EhsParams<double> params = o.plant;
  params.spring_connected = false;  // the rig's spring is unhooked for these runs
  const auto plant = make_ehs_plant(params, o.plant_friction, o.friction_scale);
  if (const Status s = o.sensors.validate(); !s) bad_input("sensors", s);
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
      const auto run =
          velocity_run(o, plant, seed++, -sign * 0.2, settle + 1.0, &constant_velocity, v_ref);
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
        const auto run =
            velocity_run(o, plant, seed++, -sign * 0.2, 1.0, &constant_acceleration, sign * a);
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
  const friction::LugreSteady<double> truth(scaled_lugre(o.plant_friction, o.friction_scale));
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
