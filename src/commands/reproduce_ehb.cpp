// `ehctl reproduce ehb`: paper A's experiments on the EHB, our figures beside theirs.
// Every closed-loop figure is the mean ± standard error over the seeds of --seeds
// (sensor noise); the traces and plots are the first seed's.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <ostream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "commands/reproduce_report.hpp"
#include "commands/sim_output.hpp"
#include "csv.hpp"
#include "errors.hpp"
#include "ehctl/friction/lugre_steady.hpp"
#include "parameters.hpp"
#include "sim/ehb_rig_identification.hpp"
#include "sim/ehb_scenario.hpp"
#include "sim/seed_statistics.hpp"

namespace ehctl::cli {

sim::EhbScenarioOptions ehb_run_options(sim::EhbScenarioOptions o, const std::string& scenario,
                                        bool comp, control::EhbControllerType type,
                                        sim::Scalar scalar, double scale) {
  o.scenario = scenario;
  o.controller.friction_compensation = comp;
  o.controller.controller = type;
  o.scalar = scalar;
  o.friction_scale *= scale;
  return o;
}

namespace {

using control::EhbControllerType;

// RMS of the tick-to-tick change of the applied motor torque [N·m]: how hard the loop
// works the motor (torque ripple), which the tracking metrics do not show.
double torque_activity(const sim::EhbTrace& trace) {
  const auto& u = trace.motor_torque_nm;
  double sum = 0;
  for (std::size_t k = 1; k < u.size(); ++k) sum += (u[k] - u[k - 1]) * (u[k] - u[k - 1]);
  return u.size() > 1 ? std::sqrt(sum / double(u.size() - 1)) : 0.0;
}

const char* controller_name(EhbControllerType type) {
  switch (type) {
    case EhbControllerType::kPid:
      return "PID";
    case EhbControllerType::kFuzzy:
      return "Fuzzy (paper B's)";
    default:
      return "SMC";
  }
}

// One configuration over the seeds: each seed's metrics and torque activity, and the
// first seed's trace.
struct SeedRun {
  sim::EhbMetrics m{};
  double activity = 0;
  sim::EhbTrace trace;
};
struct Runs {
  std::vector<SeedRun> seeds;
  const sim::EhbTrace& trace() const { return seeds.front().trace; }
};

Runs run_over(const sim::EhbScenarioOptions& o, const sim::SeedRange& range, bool keep_trace) {
  Runs r;
  r.seeds = sim::run_seeds<SeedRun>(range, [&](std::uint64_t seed) {
    auto x = o;
    x.seed = seed;
    auto res = sim::run_ehb_scenario(x);
    SeedRun out;
    out.m = res.metrics;
    out.activity = torque_activity(res.trace);
    if (keep_trace && seed == range.first) out.trace = std::move(res.trace);
    return out;
  });
  return r;
}

// "mean ± SE" of one figure over the seeds where it is defined; "(k of n)" when some
// seed lacks it (a step never reached its band).
std::string stat(const std::vector<double>& values, const char* format) {
  std::vector<double> finite;
  for (double v : values)
    if (std::isfinite(v)) finite.push_back(v);
  if (finite.empty())
    return values.empty() ? "n/a" : "n/a (0 of " + std::to_string(values.size()) + ")";
  const sim::SeedStatistic s = sim::seed_statistic(finite);
  std::string text = fmt(s.mean, format) + " ± " + fmt(s.std_error, "%.2g");
  if (finite.size() != values.size())
    text += " (" + std::to_string(finite.size()) + " of " + std::to_string(values.size()) + ")";
  return text;
}

template <typename F>
std::vector<double> values(const Runs& r, F f) {
  std::vector<double> v;
  for (const auto& s : r.seeds) v.push_back(f(s));
  return v;
}
std::string stat(const Runs& r, double sim::EhbMetrics::*field, const char* format = "%.4f") {
  return stat(values(r, [&](const SeedRun& s) { return s.m.*field; }), format);
}
double mean_of(const Runs& r, double sim::EhbMetrics::*field) {
  std::vector<double> finite;
  for (const auto& s : r.seeds)
    if (std::isfinite(s.m.*field)) finite.push_back(s.m.*field);
  return finite.size() == r.seeds.size() ? sim::seed_statistic(finite).mean : std::nan("");
}
double mean_reduction(const Runs& with, const Runs& without, double sim::EhbMetrics::*field) {
  std::vector<double> v;
  for (std::size_t i = 0; i < with.seeds.size(); ++i)
    v.push_back(100.0 * (1.0 - with.seeds[i].m.*field / without.seeds[i].m.*field));
  return sim::seed_statistic(v).mean;
}
double c_lambda(const sim::EhbScenarioOptions& o) { return o.controller.smc.lambda; }
const char* holds(bool ok) { return ok ? "**holds**" : "**does not hold**"; }

// Where the pedal test's error peaks sit relative to the motor's reversals: the five
// largest |error| peaks at least 100 ms apart, and for each the distance [s] to the
// nearest sign change of ω.
std::vector<std::pair<double, double>> error_peaks(const sim::EhbTrace& tr) {
  std::vector<std::size_t> order(tr.t_s.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  auto err = [&](std::size_t k) { return std::abs(tr.p_m_pa[k] - tr.p_des_pa[k]); };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return err(a) > err(b); });
  std::vector<double> reversals;
  for (std::size_t k = 1; k < tr.t_s.size(); ++k)
    if (tr.motor_speed_rad_s[k] * tr.motor_speed_rad_s[k - 1] < 0) reversals.push_back(tr.t_s[k]);
  std::vector<std::pair<double, double>> peaks;  // (t, distance to a reversal)
  for (std::size_t k : order) {
    bool apart = true;
    for (const auto& p : peaks) apart = apart && std::abs(p.first - tr.t_s[k]) > 0.1;
    if (!apart) continue;
    double d = std::numeric_limits<double>::infinity();
    for (double r : reversals) d = std::min(d, std::abs(r - tr.t_s[k]));
    peaks.push_back({tr.t_s[k], d});
    if (peaks.size() == 5) break;
  }
  return peaks;
}

// Per-seed reduction 100·(1 − with/without) of one figure, mean ± SE.
std::string reduction(const Runs& with, const Runs& without, double sim::EhbMetrics::*field) {
  std::vector<double> v;
  for (std::size_t i = 0; i < with.seeds.size(); ++i)
    v.push_back(100.0 * (1.0 - with.seeds[i].m.*field / without.seeds[i].m.*field));
  return stat(v, "%.1f") + " %";
}

sim::EhbScenarioOptions with_gains(sim::EhbScenarioOptions o, bool pedal_gains) {
  if (pedal_gains)
    o.controller.smc = o.controller.pedal_smc;
  else
    o.controller.pedal_smc = o.controller.smc;
  return o;
}

// The four lines identified on the rig beside the truth they stand for.
void write_identification(const sim::EhbScenarioOptions& base, std::ostream& md) {
  const auto id = sim::run_ehb_rig_identification(base);
  const auto used = sim::ehb_compensator(base);
  const auto& truth = base.actuator_friction;
  const friction::LoadedLugre<double> model(truth);
  md << "### The compensator: paper A §5.2 on the simulated rig\n\n"
     << "`ehctl identify rig ehb --out FILE` writes it; `ehctl sim` and `ehctl hil` run the same "
        "identification first when `--compensator` is not given (cached by a hash of the plant, "
        "true friction, sensor and identification parameters under `$EHCTL_CACHE_DIR`, else "
        "`$XDG_CACHE_HOME/ehctl`, else `~/.cache/ehctl`). The rig: master cylinder vented, a PI "
        "velocity loop on the encoder at ±5…" << fmt(base.identification.v_max * 1e3, "%.0f")
     << " mm/s, " << base.identification.repetitions << " runs per speed (" << id.runs
     << " runs, " << fmt(id.simulated_s, "%.0f") << " s of rig time); friction = commanded "
        "torque − J·dω/dt − B·ω − c_p·p from the encoder and the pressure ADC only. Source of "
        "the compensator used below: " << sim::ehb_compensator_source(base) << ".\n\n"
     << "| branch | point | identified (four lines) | true friction at 0 MPa (steady LuGre) | "
        "true friction at 10 MPa |\n|---|---|---|---|---|\n";
  for (bool positive : {true, false}) {
    const auto& b = positive ? used.positive : used.negative;
    const double sign = positive ? 1.0 : -1.0;
    auto true_at = [&](double v, double p) {
      auto s = model.initial_state();
      const friction::FrictionContext<double> at{0.0, p};
      // Steady sliding: the bristle state settles in g/(σ0·|v|) ≪ 1 s; the ripple is at
      // its zero crossing (x = 0), so this is the mid-ripple level.
      for (int k = 0; k < 2000; ++k) model.step(s, sign * v, 1e-3, at);
      return std::abs(model.force(s, sign * v, at));
    };
    const char* name = positive ? "v > 0" : "v < 0";
    md << "| " << name << " | F(0+) [N·m] | " << fmt(b.f_zero, "%.4f") << " | "
       << fmt(true_at(1e-4, 0), "%.4f") << " | " << fmt(true_at(1e-4, 1e7), "%.4f") << " |\n"
       << "| | F(v_min = " << fmt(b.v_min * 1e3, "%.1f") << " mm/s) [N·m] | "
       << fmt(b.f_min, "%.4f") << " | " << fmt(true_at(b.v_min, 0), "%.4f") << " | "
       << fmt(true_at(b.v_min, 1e7), "%.4f") << " |\n"
       << "| | F(v_max = " << fmt(b.v_max * 1e3, "%.0f") << " mm/s) [N·m] | "
       << fmt(b.f_max, "%.4f") << " | " << fmt(true_at(b.v_max, 0), "%.4f") << " | "
       << fmt(true_at(b.v_max, 1e7), "%.4f") << " |\n";
  }
  md << "\nWhat the four lines cannot hold (plant/ehb_actuator_friction.hpp, each term sized "
        "from catalogue figures, not from any result): the pre-sliding bristle state (σ0 = "
     << fmt(truth.lugre.positive.sigma0, "%.0f") << " N·m/m, σ1 = "
     << fmt(truth.lugre.positive.sigma1, "%.0f") << " N·m·s/m), the pressure-loaded seals ("
     << fmt(truth.load_coefficient_positive * 1e7, "%.3f")
     << " N·m at 10 MPa) and the back-driven screw on the return stroke (together "
     << fmt(truth.load_coefficient_negative * 1e7, "%.3f")
     << " N·m at 10 MPa), and the preload ripple (±" << fmt(truth.ripple_amplitude, "%.3f")
     << " N·m per 2 mm of stroke, averaged out by the rig's 10-revolution windows). The "
        "SMC's switching gain covers them only as the bound Γ0 of its specification.\n\n";
}

}  // namespace

void reproduce_ehb(const ReproduceOptions& opt, const std::filesystem::path& dir,
                   std::ostream& md) {
  const auto started = std::chrono::steady_clock::now();
  const auto store = load_parameters(opt.params, "ehb");
  sim::EhbScenarioOptions base = store->values().ehb.scenario_options();
  const sim::SeedRange seeds = sim::parse_seed_range(opt.seeds, "--seeds");
  base.seed = seeds.first;
  sim::ehb_compensator(base);  // identify (or load) once, before the parallel runs

  // Runs of `from` (a variant of the base set) over the seeds.
  auto runs_from = [&](const sim::EhbScenarioOptions& from, const std::string& scenario, bool comp,
                       EhbControllerType type = EhbControllerType::kSlidingMode) {
    return run_over(ehb_run_options(from, scenario, comp, type, sim::Scalar::kDouble), seeds,
                    false);
  };
  // Runs of the base set, each set-up once (several tables show the same runs), with the
  // first seed's trace.
  std::map<std::tuple<std::string, bool, EhbControllerType>, Runs> base_runs;
  auto runs = [&](const std::string& scenario, bool comp,
                  EhbControllerType type = EhbControllerType::kSlidingMode) -> const Runs& {
    const auto key = std::make_tuple(scenario, comp, type);
    auto it = base_runs.find(key);
    if (it == base_runs.end())
      it = base_runs
               .emplace(key, run_over(ehb_run_options(base, scenario, comp, type,
                                                      sim::Scalar::kDouble),
                                      seeds, true))
               .first;
    return it->second;
  };
  const Runs& rect = runs("ehb-rect", true);
  const Runs& step = runs("ehb-step", true);
  const Runs& step_off = runs("ehb-step", false);
  const Runs& pedal = runs("ehb-pedal", true);
  const Runs& pedal_off = runs("ehb-pedal", false);
  const Runs& rect_pid = runs("ehb-rect", true, EhbControllerType::kPid);
  const Runs& step_pid = runs("ehb-step", true, EhbControllerType::kPid);
  const Runs& pedal_pid = runs("ehb-pedal", true, EhbControllerType::kPid);
  const Runs& pedal_pid_off = runs("ehb-pedal", false, EhbControllerType::kPid);
  write_ehb_trace_csv((dir / "ehb-rect.csv").string(), rect.trace());
  write_ehb_trace_csv((dir / "ehb-step.csv").string(), step.trace());
  write_ehb_trace_csv((dir / "ehb-pedal.csv").string(), pedal.trace());
  write_ehb_trace_csv((dir / "ehb-pedal-nocomp.csv").string(), pedal_off.trace());

  const std::string n = std::to_string(seeds.count());
  md << "## Paper A: EHB pressure tracking (sliding mode + four-line friction compensation)\n\n"
     << "Every closed-loop figure is the mean ± standard error over seeds " << seeds.first << "–"
     << seeds.last << " (" << n << " runs of the sensor noise; `ehctl sim SCENARIO --seeds "
     << seeds.first << "-" << seeds.last << " --json -` gives one scenario's table); traces and "
        "plots are seed " << seeds.first << ". Paper A's figures come from its HIL rig; ours from "
        "the simulated plant of `ehctl params ehb` (its Table 1 is lost, so the plant is a "
        "documented passenger-car set, not the paper's prototype). Honest conditions: the true "
        "friction is `plant.friction.model = lugre-load-ripple` (below), the compensator is "
        "what the rig identification measured, the SMC gains come from `design_smc` on stated "
        "specifications, and RMSE is scored on the MEASURED pressure as paper A's eq. 53 "
        "defines it (the true-pressure figure beside it).\n\n";
  write_identification(base, md);

  md << "### Paper A's figures\n\n"
     << "| experiment | metric | paper A | SMC, compensated | SMC, uncompensated | PID baseline "
        "(compensated) |\n|---|---|---|---|---|---|\n";
  auto row = [&](const char* exp, const char* metric, const char* paper, const Runs& a,
                 const Runs* b, const Runs& c, double sim::EhbMetrics::*f,
                 const char* format = "%.4f") {
    md << "| " << exp << " | " << metric << " | " << paper << " | " << stat(a, f, format) << " | "
       << (b ? stat(*b, f, format) : "—") << " | " << stat(c, f, format) << " |\n";
  };
  using M = sim::EhbMetrics;
  row("0→10 MPa rectangle (Fig. 16)", "time to 10 MPa ±2 % [s]", "≈ 0.200", rect, nullptr,
      rect_pid, &M::time_to_target_s, "%.3f");
  row("", "steady-state error [MPa]", "< 0.1", rect, nullptr, rect_pid, &M::steady_state_error_mpa);
  row("", "overshoot [MPa]", "small (dead zone)", rect, nullptr, rect_pid, &M::overshoot_mpa);
  row("", "rise time 10–90 % [s]", "—", rect, nullptr, rect_pid, &M::rise_time_10_90_s, "%.3f");
  row("1 MPa steps (Fig. 17)", "time to target, worst step [s]", "≈ 0.100", step, &step_off,
      step_pid, &M::time_to_target_s, "%.3f");
  row("", "RMSE, settled holds, measured p [MPa]", "0.05", step, &step_off, step_pid,
      &M::rmse_settled_measured_mpa);
  row("", "RMSE, settled holds, true p [MPa]", "—", step, &step_off, step_pid,
      &M::rmse_settled_mpa);
  row("", "RMSE, whole run from the first step, measured p [MPa]", "—", step, &step_off,
      step_pid, &M::rmse_total_measured_mpa);
  row("", "steady-state error [MPa]", "≈ 0", step, &step_off, step_pid, &M::steady_state_error_mpa);
  row("driver pedal test (Fig. 18)", "RMSE, measured p (eq. 53) [MPa]", "0.18 (0.86 uncomp.)",
      pedal, &pedal_off, pedal_pid, &M::rmse_measured_mpa);
  row("", "RMSE, true p [MPa]", "—", pedal, &pedal_off, pedal_pid, &M::rmse_mpa);
  row("", "max |error| [MPa]", "peaks at ramp reversals", pedal, &pedal_off, pedal_pid,
      &M::max_abs_error_mpa, "%.3f");
  md << "| | RMSE reduction by compensation, measured p (per seed) | 79.1 % | "
     << reduction(pedal, pedal_off, &M::rmse_measured_mpa) << " | — | "
     << reduction(pedal_pid, pedal_pid_off, &M::rmse_measured_mpa) << " |\n\n";

  // Paper A's claims judged on the seed means.
  {
    const double t_rect = mean_of(rect, &M::time_to_target_s);
    const double sse_rect = mean_of(rect, &M::steady_state_error_mpa);
    const double t_step = mean_of(step, &M::time_to_target_s);
    const double rmse_step = mean_of(step, &M::rmse_settled_measured_mpa);
    const double rmse_pedal = mean_of(pedal, &M::rmse_measured_mpa);
    const double rmse_pedal_off = mean_of(pedal_off, &M::rmse_measured_mpa);
    const double red = mean_reduction(pedal, pedal_off, &M::rmse_measured_mpa);
    const auto peaks = error_peaks(pedal.trace());
    int near = 0;
    std::string where;
    for (const auto& [t, d] : peaks) {
      near += d <= 0.05 ? 1 : 0;
      where += (where.empty() ? "" : ", ") + fmt(t, "%.2f") + " s (" +
               (std::isfinite(d) ? fmt(d * 1e3, "%.0f") + " ms" : std::string("no reversal")) + ")";
    }
    md << "### Paper A's claims under these conditions (seed means)\n\n"
       << "1. *0 → 10 MPa in about 200 ms, steady-state error below 0.1 MPa* (Fig. 16): "
       << holds(t_rect <= 0.200 && sse_rect < 0.1) << " — " << fmt(t_rect, "%.3f") << " s, "
       << fmt(sse_rect, "%.4f") << " MPa. The motor's 3 N·m against ≈ 1.4 N·m of load at "
          "10 MPa leaves enough torque to cross the idle stroke and build the pressure; "
          "friction is a few per cent of that torque, so it hardly matters here.\n"
       << "2. *1 MPa steps in about 100 ms, RMSE 0.05 MPa* (Fig. 17): time "
       << holds(t_step <= 0.100) << " (worst step " << fmt(t_step, "%.3f")
       << " s), RMSE on the measured pressure " << holds(rmse_step <= 0.05) << " ("
       << fmt(rmse_step, "%.4f") << " MPa). The designed active-braking loop has its error "
          "pole at λ = " << fmt(c_lambda(base), "%.0f") << " 1/s, specified from ~10 Hz pressure "
          "modulation, not from paper A's 100 ms; a 2 % band after a 1 MPa step is 20 kPa, "
          "three pressure-sensor noise levels, and the worst step is a downward one, where "
          "the back-driven screw's friction (0.27 N·m at 10 MPa, absent from the four lines) "
          "slows the return.\n"
       << "3. *Pedal test RMSE 0.18 MPa with compensation* (Fig. 18, eq. 53 on the measured "
          "pressure): " << holds(rmse_pedal <= 0.18) << " — " << fmt(rmse_pedal, "%.4f")
       << " MPa.\n"
       << "4. *Compensation lowers that RMSE by 79.1 % (0.86 → 0.18 MPa)*: "
       << holds(red >= 79.1) << " — " << fmt(rmse_pedal_off, "%.4f") << " → "
       << fmt(rmse_pedal, "%.4f") << " MPa, " << fmt(red, "%.1f") << " % per seed on average. "
          "Mechanism: the four lines the rig can measure are the no-load drag, ≈ 0.03–0.04 N·m; "
          "at the designed pedal loop's stiffness that much friction costs little tracking "
          "error with or without its compensation, while the larger terms (pressure-loaded "
          "seals, the back-driven screw on the return stroke) are not in the compensator at "
          "all and are left to the switching gain. Paper A's 79 % needs an uncompensated "
          "error of 0.86 MPa, i.e. friction several times the catalogue figures or a much "
          "softer loop; the ablation below (a Tustin truth four times larger, which four "
          "lines can match) shows what compensation buys then.\n"
       << "5. *The peak errors occur where the motor reverses* (Fig. 18 b, d): "
       << holds(near >= 3) << " for " << near << " of seed " << seeds.first
       << "'s five largest error peaks (at least 100 ms apart) within 50 ms of a reversal of "
          "the motor speed; peaks at " << where
       << " (distance to the nearest reversal). A peak far from any reversal is the first "
          "pedal touch, while the piston still crosses the idle stroke.\n\n";
  }

  // Both SMC gain sets on every scenario.
  const auto& c = base.controller;
  const auto active_spec = sim::EhbChainParams::active_braking_spec();
  const auto pedal_spec = sim::EhbChainParams::pedal_spec();
  md << "### The two SMC gain sets, from `design_smc` (control/smc_design.hpp)\n\n"
     << "The request source selects the set: pressure requests (ehb-rect, ehb-step) the active-"
        "braking set, the driver's pedal the pedal set. They differ only in their "
        "specifications: bandwidth λ " << fmt(active_spec.bandwidth, "%.1f") << " against "
     << fmt(pedal_spec.bandwidth, "%.1f") << " rad/s (pressure modulation to ~10 Hz against a "
        "pedal moved at up to ~2.5 Hz) and torque-noise budget "
     << fmt(active_spec.torque_noise_limit, "%.2f") << " against "
     << fmt(pedal_spec.torque_noise_limit, "%.2f") << " N·m rms; both with Γ0 = "
     << fmt(active_spec.friction_bound, "%.2f") << " N·m (K = 1.25·Γ0), σ_p = "
     << fmt(active_spec.pressure_noise * 1e-3, "%.1f") << " kPa, σ_ω = "
     << fmt(active_spec.speed_noise, "%.3f") << " rad/s. Gains: active λ = "
     << fmt(c.smc.lambda, "%.1f") << " 1/s, η = " << fmt(c.smc.reaching_rate, "%.1f")
     << " 1/s, K = " << fmt(c.smc.switching_gain, "%.3f") << " N·m, Φ = "
     << fmt(c.smc.boundary_layer, "%.3g") << " Pa/s; pedal λ = " << fmt(c.pedal_smc.lambda, "%.1f")
     << ", η = " << fmt(c.pedal_smc.reaching_rate, "%.1f") << ", K = "
     << fmt(c.pedal_smc.switching_gain, "%.3f") << ", Φ = " << fmt(c.pedal_smc.boundary_layer, "%.3g")
     << ". No closed-loop run and no paper figure enters the design.\n\n"
     << "| scenario | metric | active-braking gains | pedal gains |\n|---|---|---|---|\n";
  for (const char* scenario : {"ehb-rect", "ehb-step", "ehb-pedal"}) {
    const auto a = with_gains(base, false), p = with_gains(base, true);
    const Runs ra = runs_from(a, scenario, true);
    const Runs rp = runs_from(p, scenario, true);
    const bool pedal_scenario = std::string(scenario) == "ehb-pedal";
    if (!pedal_scenario)
      md << "| " << scenario << " | time to target [s] | " << stat(ra, &M::time_to_target_s, "%.3f")
         << " | " << stat(rp, &M::time_to_target_s, "%.3f") << " |\n";
    md << "| " << (pedal_scenario ? scenario : "") << " | RMSE, measured p [MPa] | "
       << stat(ra, &M::rmse_measured_mpa) << " | " << stat(rp, &M::rmse_measured_mpa) << " |\n"
       << "| | torque activity [N·m/tick] | "
       << stat(values(ra, [](const SeedRun& s) { return s.activity; }), "%.4f") << " | "
       << stat(values(rp, [](const SeedRun& s) { return s.activity; }), "%.4f") << " |\n";
  }

  // The old case as an ablation: a Tustin truth, which the four lines can match.
  auto tustin = base;
  tustin.friction_model = sim::EhbFrictionModel::kTustin;
  md << "\n### Ablation: the plant's friction a pure Tustin curve (`--set "
        "plant.friction.model=tustin`)\n\n"
     << "The earlier default (f_s 0.20, f_c 0.12 N·m; ehb_plant.hpp), which a four-line fit "
        "can match: the compensator here is the rig identification of that plant ("
     << sim::ehb_compensator_source(tustin) << ").\n\n"
     << "| scenario | metric | SMC, compensated | SMC, uncompensated |\n|---|---|---|---|\n";
  for (const char* scenario : {"ehb-rect", "ehb-step", "ehb-pedal"}) {
    const Runs on = runs_from(tustin, scenario, true);
    const Runs off = runs_from(tustin, scenario, false);
    if (std::string(scenario) != "ehb-pedal")
      md << "| " << scenario << " | time to target [s] | " << stat(on, &M::time_to_target_s, "%.3f")
         << " | " << stat(off, &M::time_to_target_s, "%.3f") << " |\n";
    md << "| " << (std::string(scenario) == "ehb-pedal" ? scenario : "")
       << " | RMSE, measured p [MPa] | " << stat(on, &M::rmse_measured_mpa) << " | "
       << stat(off, &M::rmse_measured_mpa) << " |\n";
    if (std::string(scenario) == "ehb-pedal")
      md << "| | RMSE reduction (per seed) | " << reduction(on, off, &M::rmse_measured_mpa)
         << " | — |\n";
  }
  md << "\n";

  // SMC, PID and fuzzy, Table 3 layout.
  md << "### SMC, PID and paper B's fuzzy controller on the EHB (paper B Table 3 layout)\n\n"
     << "RMS on the measured pressure: ehb-rect and ehb-step over the settled holds, ehb-pedal "
        "over the whole run. Error at target: the steady-state error (mean |error| over the "
        "last 20 % of the worst hold). Torque activity: RMS of the applied motor torque's change "
        "per 1 ms tick. Fuzzy: `--controller fuzzy` (control/ehb_fuzzy_pressure.hpp); no paper "
        "has it.\n\n"
     << "| controller | scenario | compensation | RMS, measured [MPa] | steady-state error [MPa] "
        "| max \\|error\\| [MPa] | time to target [s] | torque activity [N·m/tick] |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (auto type :
       {EhbControllerType::kSlidingMode, EhbControllerType::kPid, EhbControllerType::kFuzzy}) {
    for (const char* scenario : {"ehb-rect", "ehb-step", "ehb-pedal"}) {
      for (bool comp : {true, false}) {
        const bool keep = type == EhbControllerType::kFuzzy &&
                          std::string(scenario) == "ehb-pedal" && comp;
        const Runs& r = runs(scenario, comp, type);
        md << "| " << controller_name(type) << " | " << scenario << " | " << (comp ? "on" : "off")
           << " | " << stat(r, &M::rmse_measured_mpa) << " | "
           << stat(r, &M::steady_state_error_mpa) << " | "
           << stat(r, &M::max_abs_error_mpa, "%.3f") << " | "
           << stat(r, &M::time_to_target_s, "%.3f") << " | "
           << stat(values(r, [](const SeedRun& s) { return s.activity; }), "%.4f") << " |\n";
        if (keep) write_ehb_trace_csv((dir / "ehb-pedal-fuzzy.csv").string(), r.trace());
      }
    }
  }
  md << "\n";

  reproduce_ehb_float(base, opt.sweep_seeds, md);

  reproduce_ehb_modes(base, dir, md);

  // Robustness: the plant's true friction scaled after identification.
  md << "### Robustness: true friction × scale after the rig identification (compensator as "
        "identified at scale 1)\n\n"
     << "| scale | pedal RMSE comp, measured [MPa] | pedal RMSE no comp, measured [MPa] | "
        "reduction (per seed) | steps: worst time to target [s] | steps: settled RMSE, measured "
        "[MPa] |\n|---|---|---|---|---|---|\n";
  for (double scale : {0.5, 1.0, 1.5, 2.0}) {
    auto scaled = base;
    scaled.friction_scale *= scale;
    // at scale 1 the base set's runs
    const auto at_scale = [&](const char* scenario, bool comp) {
      return scale == 1.0 ? runs(scenario, comp) : runs_from(scaled, scenario, comp);
    };
    const Runs pc = at_scale("ehb-pedal", true);
    const Runs pn = at_scale("ehb-pedal", false);
    const Runs sc = at_scale("ehb-step", true);
    md << "| " << fmt(scale, "%.1f") << " | " << stat(pc, &M::rmse_measured_mpa) << " | "
       << stat(pn, &M::rmse_measured_mpa) << " | " << reduction(pc, pn, &M::rmse_measured_mpa)
       << " | " << stat(sc, &M::time_to_target_s, "%.3f") << " | "
       << stat(sc, &M::rmse_settled_measured_mpa) << " |\n";
  }
  md << "\nPlots (seed " << seeds.first << "): `fig16_rect.png`, `fig17_step.png`, "
        "`fig18_pedal.png` (a: pressures, b: tracking error, c: motor and friction-compensation "
        "torque with the true friction, d: motor speed), `fig18_pedal_nocomp.png`. Traces: "
        "`ehb-*.csv` (1 kHz). This section took "
     << fmt(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(),
            "%.0f")
     << " s on " << sim::default_seed_workers() << " worker thread(s).\n\n";
}

}  // namespace ehctl::cli
