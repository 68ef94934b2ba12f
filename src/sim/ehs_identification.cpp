#include "sim/ehs_identification.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "ehctl/core/first_order.hpp"
#include "ehctl/core/math.hpp"
#include "ehctl/friction/lugre_steady.hpp"
#include "ehctl/identification/four_line_fit.hpp"
#include "ehctl/identification/lugre_dynamic_fit.hpp"
#include "ehctl/identification/lugre_steady_fit.hpp"
#include "errors.hpp"

namespace ehctl::sim {
namespace {

// Second-order band-pass y/x = (ω/q)·s / (s² + (ω/q)·s + ω²), discretised by Tustin
// with the centre frequency pre-warped (unity gain and zero phase there).
class BandPass {
 public:
  BandPass(double centre_hz, double q, double dt) {
    const double w = 2 * kPi<double> * centre_hz;
    const double k = w / std::tan(w * dt / 2);
    const double a0 = k * k + k * w / q + w * w;
    b0_ = k * w / q / a0;
    a1_ = (2 * w * w - 2 * k * k) / a0;
    a2_ = (k * k - k * w / q + w * w) / a0;
  }
  double step(double x) {
    const double y = b0_ * (x - x2_) - a1_ * y1_ - a2_ * y2_;
    x2_ = x1_;
    x1_ = x;
    y2_ = y1_;
    y1_ = y;
    return y;
  }

 private:
  double b0_, a1_, a2_, x1_ = 0, x2_ = 0, y1_ = 0, y2_ = 0;
};

// A PI velocity loop on the encoder, with flow feedforward from the orifice law
// (the rig's identification loop; paper A §5.2, paper B §3.2), and dynamic
// pressure feedback that damps the hydraulic mode (see EhsIdentificationOptions).
struct Sample {
  double t, y, p_force;  // encoder position [m], (p1 − p2)·A from the pressure sensors [N]
  double v_true, f_true;  // the plant's own velocity and friction (diagnosis only)
};

std::vector<Sample> velocity_run(const EhsIdentificationOptions& o,
                                 const plant::EhsPlant<double>& plant, std::uint64_t seed,
                                 double y0, double duration, double (*v_ref_of)(double, double),
                                 double arg, bool damped) {
  plant::EhsSensors<double> sensors(o.sensors, seed);
  auto s = plant.equilibrium_state(0.0);
  s.position = y0;
  const double area = plant.area();
  const double k_orifice = o.plant.orifice_coefficient();
  double y_ref = y0;
  FilteredDifference<double> velocity;
  std::vector<Sample> out;
  const auto n = static_cast<std::size_t>(std::llround(duration / kEhsTick));
  out.reserve(n + 1);
  const double tau = 0.005;
  BandPass pressure_band(o.pressure_feedback_centre, o.pressure_feedback_q, kEhsTick);
  for (std::size_t k = 0; k <= n; ++k) {
    const double t = double(k) * kEhsTick;
    const auto m = sensors.sample(s, 0.0);
    const double v_hat = velocity.step(m.position, tau, kEhsTick);
    const double v_ref = v_ref_of(t, arg);
    const double p_load = m.p1 - m.p2;
    double ff = 0;
    if (o.feedforward) {
      const double drop = std::max((m.supply_pressure - (v_ref >= 0 ? p_load : -p_load)) / 2, 2e5);
      ff = area * v_ref / (k_orifice * std::sqrt(drop));
    }
    const double band = pressure_band.step(p_load * area);
    const double damping = damped ? o.pressure_feedback_gain * band : 0.0;
    const double u = clamp(ff + o.velocity_kp * (v_ref - v_hat) +
                               o.velocity_ki * (y_ref - m.position) - damping,
                           -1.0, 1.0);
    out.push_back({t, m.position, p_load * area, s.velocity,
                   plant.true_friction(s.friction, s.velocity, s.p1, s.p2, s.position)});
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

// One constant-velocity run measured over [settle, settle + window]. First with the
// plain PI loop; if the pressure-force ripple shows the limit cycle (above
// `ripple_limit`), run again with the damping loop on. At creeping speeds the plain
// loop is kept: there the mode is stable and the damping loop would only feed the
// pressure-sensor noise to the valve (velocity reversals, friction low by up to 4 %).
struct Measurement {
  double v = 0, f = 0, ripple = 0;
  bool damped = false;
};

Measurement constant_velocity_measurement(const EhsIdentificationOptions& o,
                                          const plant::EhsPlant<double>& plant,
                                          std::uint64_t seed, double v_ref, double y0,
                                          double settle, double window,
                                          double ripple_limit) {
  Measurement m;
  for (bool damped : {false, true}) {
    if (damped && (m.ripple <= ripple_limit || o.pressure_feedback_gain == 0)) break;
    const auto run = velocity_run(o, plant, seed, y0, settle + window, &constant_velocity, v_ref,
                                  damped);
    window_average(run, settle, settle + window, o.plant.mass, m.v, m.f, &m.ripple);
    m.damped = damped;
  }
  return m;
}

// Start position of repetition k of n of a constant-velocity run at v_ref that travels
// `travel` [m]: spread evenly over the stroke the run leaves free between ±0.2 m (25 mm
// from the 0.5 m stroke's ends), moving away from the start end.
double repetition_start(double v_ref, double travel, int k, int n) {
  const double free = std::max(0.4 - travel, 0.0);
  const double offset = n > 1 ? free * double(k) / double(n - 1) : 0.0;
  return v_ref > 0 ? -0.2 + offset : 0.2 - offset;
}

// A run limit-cycles if its pressure-force ripple exceeds this multiple of the noise
// floor (the sensor noise alone gives 1.0 ± 0.05; a steady run stays below 1.15).
constexpr double kRippleLimit = 1.2;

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

  // The pressure-force noise floor, which tells a steady run from a limit cycle: the
  // ripple of (p1 − p2)·A with the piston held at rest.
  {
    const auto rest = velocity_run(o, plant, seed++, 0.0, 1.0, &constant_velocity, 0.0, false);
    double v, f;
    window_average(rest, 0.5, 1.0, mass, v, f, &r.ripple_floor);
  }
  // Without pressure noise the pressures at rest are constant, the floor is 0 and every
  // run would count as a limit cycle.
  if (!(r.ripple_floor > 0))
    throw cli::InputError(
        "identify rig ehs: sensors.pressure_noise = 0 leaves no noise floor to tell a steady "
        "run from a limit cycle; identify with pressure noise and pass the file with "
        "--compensator");
  const double ripple_limit = kRippleLimit * r.ripple_floor;

  // 1. Steady state: constant velocities −0.1…0.1 m/s (paper B §3.2): 12 log-spaced
  //    speeds 0.5–20 mm/s and 25, 40, 60, 80, 100 mm/s per direction.
  std::vector<double> speeds;
  for (int i = 0; i < 12; ++i) speeds.push_back(0.0005 * std::pow(40.0, i / 11.0));
  for (double v : {0.025, 0.04, 0.06, 0.08, 0.1}) speeds.push_back(v);
  for (double sign : {1.0, -1.0}) {
    for (double speed : speeds) {
      // Settle over at least 5 mm of travel: from z = 0 the bristles approach their
      // steady deflection as exp(−travel·σ0/g), g/σ0 = 0.62 mm for the negative branch
      // (3 mm left ≈ 1.5 N). Average over 2.5 s (0.25 m at 100 mm/s, inside the
      // stroke): σ2 is the slope of only ≈ 15 N over 20–100 mm/s, and the mean of
      // 2500 samples of the 9 N rms pressure-force noise is good to ≈ 0.2 N.
      // Repeated from start positions spread along the stroke: the friction of a real
      // cylinder varies with position, and a creeping run sees only millimetres of it
      // (0.5 mm/s: 6 mm from its start), so every slow speed measured from one start
      // would carry the friction of the same spot and bend the fitted curve.
      const double settle = std::max(1.5, 0.005 / speed);
      const double window = 2.5;
      for (int k = 0; k < o.steady_repetitions; ++k) {
        const double y0 =
            repetition_start(sign, speed * (settle + window), k, o.steady_repetitions);
        const Measurement m = constant_velocity_measurement(o, plant, seed++, sign * speed, y0,
                                                            settle, window, ripple_limit);
        r.steady_ripple.push_back(m.ripple);
        r.steady_v.push_back(m.v);
        r.steady_f.push_back(m.f);
        r.steady_damped.push_back(m.damped ? 1 : 0);
      }
    }
  }
  // A run is steady only if the pressure force is: a run that still limit-cycles with
  // the damping loop on is left out (its mean friction lies below F_ss(mean v)).
  std::vector<double> fit_v, fit_f;
  for (std::size_t i = 0; i < r.steady_v.size(); ++i) {
    const bool steady_run = r.steady_ripple[i] <= ripple_limit;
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
  //    ±10 ms (zero phase); friction F = (p1 − p2)·A − m·a. Each run is fitted only up
  //    to 3 mm/s: above it the plain loop limit-cycles at the hydraulic mode (≈ 115 Hz,
  //    8.7 ms period), which the ±10 ms differences average away, so the force there
  //    carries an oscillation the model, fed the smoothed velocity, cannot produce.
  //    The same fit is repeated on the plant's own velocity and friction at the same
  //    samples, on noise-free sensors and with only the encoder made fine, to tell the
  //    fit's, the differentiation's, the pressure noise's and the encoder counts'
  //    shares of the σ1 error apart (see EhsIdentificationResult).
  if (r.lugre_steady_ok) {
    constexpr double kFitSpeed = 0.003;  // [m/s]: below the limit-cycle band
    struct Rows {
      std::vector<double> t, v, f;
      std::vector<int> id;
    };
    Rows measured, truth, clean, fine_encoder;
    auto append = [&](const std::vector<Sample>& run, int run_id, Rows& rows, Rows* true_rows) {
      const std::size_t w = 10;
      std::vector<double> vel(run.size(), 0.0);
      for (std::size_t i = w; i + w < run.size(); ++i)
        vel[i] = (run[i + w].y - run[i - w].y) / (run[i + w].t - run[i - w].t);
      for (std::size_t i = 2 * w; i + 2 * w < run.size(); ++i) {
        if (std::abs(vel[i]) > kFitSpeed) break;
        const double acc = (vel[i + w] - vel[i - w]) / (run[i + w].t - run[i - w].t);
        rows.t.push_back(run[i].t);
        rows.v.push_back(vel[i]);
        rows.f.push_back(run[i].p_force - mass * acc);
        rows.id.push_back(run_id);
      }
      if (!true_rows) return;
      for (const Sample& q : run) {
        if (std::abs(q.v_true) > kFitSpeed) break;
        true_rows->t.push_back(q.t);
        true_rows->v.push_back(q.v_true);
        true_rows->f.push_back(q.f_true);
        true_rows->id.push_back(run_id);
      }
    };
    // The fit's own check needs a truth inside its model: the same plant with paper B's
    // LuGre as its friction (the seal family's pressure, stroke and speed terms are not
    // in the fitted model, so on its own truth no σ1 would be "right").
    plant::EhsParams<double> model_params = params;
    model_params.seal_friction.model = plant::EhsFrictionModel::kLugre;
    const auto model_plant = make_ehs_plant(model_params, o.plant_friction, o.friction_scale);
    EhsIdentificationOptions noise_free = o;
    noise_free.sensors.pressure_noise = 0;
    noise_free.sensors.pressure_bits = 24;
    noise_free.sensors.encoder_resolution = 1e-9;
    EhsIdentificationOptions fine = o;  // the rig's pressure sensors, a 1 nm encoder
    fine.sensors.encoder_resolution = 1e-9;
    int run_id = 0;
    for (double sign : {1.0, -1.0}) {
      for (double a : {0.001, 0.003, 0.01, 0.03, 0.1}) {
        // The plain loop, as before the damping loop existed: with it σ0 comes out
        // worse (seed 1: +3.6/−4.4 % against +1.4/−0.3 %) and σ1 stays off by
        // hundreds of percent either way.
        const std::uint64_t run_seed = seed++;
        const auto run = velocity_run(o, plant, run_seed, -sign * 0.2, 1.0,
                                      &constant_acceleration, sign * a, false);
        append(run, run_id, measured, nullptr);
        if (o.diagnostics) {
          const auto on_model = velocity_run(o, model_plant, run_seed, -sign * 0.2, 1.0,
                                             &constant_acceleration, sign * a, false);
          Rows unused;
          append(on_model, run_id, unused, &truth);
          const auto ideal = velocity_run(noise_free, plant, run_seed, -sign * 0.2, 1.0,
                                          &constant_acceleration, sign * a, false);
          append(ideal, run_id, clean, nullptr);
          const auto fine_run = velocity_run(fine, plant, run_seed, -sign * 0.2, 1.0,
                                             &constant_acceleration, sign * a, false);
          append(fine_run, run_id, fine_encoder, nullptr);
        }
        ++run_id;
      }
    }
    auto fit = [&](const Rows& rows, DynamicFit& out,
                   const friction::LugreParams<double>& steady_part) {
      const auto dyn = identification::fit_lugre_dynamic(
          rows.t.data(), rows.v.data(), rows.f.data(), rows.id.data(), rows.t.size(),
          steady_part);
      out.params = dyn.params;
      out.ok = bool(dyn.status);
      if (!dyn.status) out.error = status_text(dyn.status);
      out.rms_positive = dyn.rms_residual_positive;
      out.rms_negative = dyn.rms_residual_negative;
    };
    DynamicFit main_fit;
    fit(measured, main_fit, r.lugre_steady);
    r.lugre_dynamic = main_fit.params;
    r.lugre_dynamic_ok = main_fit.ok;
    r.lugre_dynamic_error = main_fit.error;
    r.dynamic_rms_positive = main_fit.rms_positive;
    r.dynamic_rms_negative = main_fit.rms_negative;
    if (o.diagnostics) {
    fit(truth, r.dynamic_on_plant_truth, scaled_lugre(o.plant_friction, o.friction_scale));
    fit(truth, r.dynamic_on_plant_truth_fitted_steady, r.lugre_steady);
    fit(clean, r.dynamic_noise_free_sensors, r.lugre_steady);
    fit(fine_encoder, r.dynamic_fine_encoder, r.lugre_steady);
    }
    // What the data can say about σ1. F is linear in σ1 with ∂F/∂σ1 = ż (z does not
    // depend on σ1), so along the measured rows σ1 1000 → 8000 moves the modelled
    // friction by 7000·ż. With ∂F/∂σ0 (central difference) the two-parameter
    // Cramér–Rao bound for white pressure-force noise of the rms measured at rest is
    // SE(σ1) = noise·sqrt([(JᵀJ)⁻¹]₁₁): the scatter a perfect velocity would still leave.
    if (main_fit.ok && o.diagnostics) {
      for (bool positive : {true, false}) {
        DynamicInformation& info = positive ? r.sigma1_info_positive : r.sigma1_info_negative;
        const auto& fitted = positive ? main_fit.params.positive : main_fit.params.negative;
        const double eps = 1e-4;
        friction::LugreParams<double> up = main_fit.params, down = main_fit.params;
        (positive ? up.positive : up.negative).sigma0 *= 1 + eps;
        (positive ? down.positive : down.negative).sigma0 *= 1 - eps;
        const friction::Lugre<double> model(main_fit.params), model_up(up), model_down(down);
        double jtj00 = 0, jtj01 = 0, jtj11 = 0, zdot_sq = 0, zdot_peak = 0;
        std::size_t rows = 0, begin = 0;
        while (begin < measured.t.size()) {
          std::size_t end = begin;
          double v_sum = 0;
          while (end < measured.t.size() && measured.id[end] == measured.id[begin])
            v_sum += measured.v[end++];
          if ((v_sum > 0) == positive) {
            auto s0 = model.initial_state(), s_up = s0, s_down = s0;
            for (std::size_t k = begin; k < end; ++k) {
              const double v = measured.v[k];
              const bool fitted_branch =
                  friction::Lugre<double>::positive_branch(s0, v) == positive;
              const double z_dot = fitted_branch ? model.bristle_rate(s0, v) : 0.0;
              const double d_sigma0 = (model_up.force(s_up, v) - model_down.force(s_down, v)) /
                                      (2 * eps * fitted.sigma0);
              jtj00 += d_sigma0 * d_sigma0;
              jtj01 += d_sigma0 * z_dot;
              jtj11 += z_dot * z_dot;
              zdot_sq += z_dot * z_dot;
              zdot_peak = std::max(zdot_peak, std::abs(z_dot));
              ++rows;
              if (k + 1 < end) {
                const double vh = (v + measured.v[k + 1]) / 2;
                const double h = measured.t[k + 1] - measured.t[k];
                model.step(s0, vh, h);
                model_up.step(s_up, vh, h);
                model_down.step(s_down, vh, h);
              }
            }
          }
          begin = end;
        }
        info.rows = rows;
        info.change_rms = rows ? 7000 * std::sqrt(zdot_sq / double(rows)) : 0.0;
        info.change_peak = 7000 * zdot_peak;
        const double det = jtj00 * jtj11 - jtj01 * jtj01;
        info.sigma1_bound = det > 0 ? r.ripple_floor * std::sqrt(jtj00 / det) : 0.0;
      }
    }
  } else {
    r.lugre_dynamic_error = "needs the steady-state fit";
  }

  // 3. Four lines (paper A §5.2): −100…100 mm/s in 5 mm/s steps, repetitions averaged;
  //    a repetition that still limit-cycles with the damping loop on is left out.
  if (!o.four_line) return r;
  const int reps = std::max(1, o.four_line_repetitions);
  std::vector<double> grid, true_f;
  const friction::LugreSteady<double> truth(scaled_lugre(o.plant_friction, o.friction_scale));
  for (int i = -20; i <= 20; ++i) {
    if (i == 0) continue;
    const double v_ref = 0.005 * i;
    double v_sum = 0, f_sum = 0;
    int used = 0;
    for (int rep = 0; rep < reps; ++rep) {
      const Measurement m = constant_velocity_measurement(
          o, plant, seed++, v_ref, repetition_start(v_ref, std::abs(v_ref) * 2.5, rep, reps),
          1.5, 1.0, ripple_limit);
      ++r.four_line_runs;
      if (m.damped) ++r.four_line_damped_runs;
      if (m.ripple > ripple_limit) continue;
      v_sum += m.v;
      f_sum += m.f;
      ++used;
    }
    r.four_line_excluded_runs += reps - used;
    if (used == 0) continue;
    r.four_line_v.push_back(v_sum / used);
    r.four_line_f.push_back(f_sum / used);
    grid.push_back(v_ref);
    true_f.push_back(truth.force({}, v_ref));
  }
  const auto fit = identification::fit_four_line(r.four_line_v.data(), r.four_line_f.data(),
                                                 r.four_line_v.size());
  r.four_line = fit.params;
  r.four_line_ok = bool(fit.status);
  if (!fit.status) r.four_line_error = status_text(fit.status);
  const auto ref = identification::fit_four_line(grid.data(), true_f.data(), grid.size());
  r.four_line_true = ref.params;
  return r;
}

}  // namespace ehctl::sim
