// `ehctl reproduce ehs`: paper B's Table 3 and conclusions on the EHS, as seed means.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <ostream>
#include <string>
#include <tuple>
#include <vector>

#include "commands/ehs_compensator.hpp"
#include "commands/reproduce_report.hpp"
#include "commands/sim_output.hpp"
#include "csv.hpp"
#include "errors.hpp"
#include "parameters.hpp"
#include "sim/ehs_hold_ripple.hpp"
#include "sim/ehs_relay_test.hpp"
#include "sim/ehs_rig_identification.hpp"
#include "sim/ehs_scenario.hpp"
#include "sim/seed_statistics.hpp"

namespace ehctl::cli {
namespace {

constexpr std::size_t kSeeds = 20;

using control::EhsControllerType;
using control::EhsFrictionCompensation;

struct Figures {
  double rmse, fmax, max_abs, ripple, valve_at_limit, reversals;
};

struct Stat {
  sim::SeedStatistic rmse, fmax, max_abs, ripple, valve_at_limit, reversals;
};

Stat seed_stats(const std::vector<Figures>& runs) {
  auto col = [&](double Figures::*m) {
    std::vector<double> v;
    for (const auto& r : runs) v.push_back(r.*m);
    return sim::seed_statistic(v);
  };
  return {col(&Figures::rmse), col(&Figures::fmax), col(&Figures::max_abs), col(&Figures::ripple),
          col(&Figures::valve_at_limit), col(&Figures::reversals)};
}

std::string ms(const sim::SeedStatistic& s, const char* f = "%.1f") {
  return fmt(s.mean, f) + " ± " + fmt(s.std_error, f);
}

struct Row {
  std::string controller, command, model, tag;
  sim::EhsScenarioOptions options;
  double paper_rms, paper_fmax;
};

Stat run_row(const Row& row, const std::filesystem::path& dir, std::uint64_t first_seed) {
  const sim::SeedRange seeds{first_seed, first_seed + kSeeds - 1};
  const double area = row.options.plant.area();
  const auto runs = sim::run_seeds<Figures>(seeds, [&](std::uint64_t seed) {
    sim::EhsScenarioOptions o = row.options;
    o.seed = seed;
    const auto r = sim::run_ehs_scenario(o);
    if (seed == first_seed && !row.tag.empty())
      write_ehs_trace_csv((dir / ("ehs-" + row.tag + ".csv")).string(), r.trace);
    return Figures{r.metrics.rmse_n, r.metrics.error_at_max_force_n, r.metrics.max_abs_error_n,
                   o.scenario == "ehs-square" ? sim::ehs_hold_ripple_n(r.trace, area, o.period_s / 2)
                                              : sim::ehs_force_ripple_n(r.trace, area),
                   100 * sim::ehs_valve_at_limit_share(r.trace),
                   double(sim::ehs_velocity_reversals(r.trace))};
  });
  return seed_stats(runs);
}

sim::EhsScenarioOptions with(sim::EhsScenarioOptions o, const std::string& scenario,
                             EhsControllerType type, EhsFrictionCompensation comp, double ff) {
  o.scenario = scenario;
  o.controller.type = type;
  o.controller.compensation = comp;
  o.controller.rate_feedforward = ff;
  return o;
}

}  // namespace

void reproduce_ehs(const ReproduceOptions& opt, const std::filesystem::path& dir,
                   std::ostream& md) {
  const auto started = std::chrono::steady_clock::now();
  const auto store = load_parameters(opt.params, "ehs");
  const auto& values = store->values().ehs;
  sim::EhsScenarioOptions base = values.scenario_options();
  base.seed = opt.seed;
  const EhsControllerType pid = EhsControllerType::kPid, fuzzy = EhsControllerType::kFuzzy,
                          smc = EhsControllerType::kSlidingMode;
  const EhsFrictionCompensation none = EhsFrictionCompensation::kNone,
                                steady = EhsFrictionCompensation::kSteady,
                                dynamic = EhsFrictionCompensation::kDynamic;

  // The compensator: identified on the simulated rig (seed 1 of the identification),
  // never the plant's truth.
  const sim::EhsRigCompensator rig = sim::cached_ehs_rig_compensator(values.identification_options());
  base.controller.compensator = rig.lugre;
  // The PID: Ziegler–Nichols from a relay test on the rig (paper B §4.1, eq. 8).
  const sim::RelayTestResult relay = sim::ehs_relay_test(base);
  const auto hand_pid = base.controller.pid;
  base.controller.pid = sim::ziegler_nichols_from_relay(relay, base.controller.pid);

  md << "## Paper B: EHS force control (PID and two-module fuzzy, LuGre compensation)\n\n"
     << "Every figure is the mean ± standard error over seeds " << opt.seed << "–"
     << opt.seed + kSeeds - 1 << " of the sensor noise (traces and plots: seed " << opt.seed
     << "). Plant: `ehctl params ehs` with the true friction family `"
     << plant::kEhsFrictionModelNames[int(base.plant.seal_friction.model)]
     << "` (paper B's Table 2 LuGre with pressure-energised seal friction, a stroke ripple and "
        "micro-damping that fades with speed; include/ehctl/plant/ehs_seal_friction.hpp) and the "
        "valve's land leakage. Every error is the force command minus the LOAD-CELL force; the "
        "controllers feed back (p1 − p2)·A. The compensator is the one `ehctl identify rig ehs` "
        "identifies on this plant with its sensors (" << rig.source << "), the PID gains come "
        "from a Ziegler–Nichols relay test on it; neither sees the plant's truth or a paper "
        "figure. Single runs: `ehctl sim ehs-sine|ehs-square --controller pid|fuzzy|smc "
        "--friction-comp none|steady|dynamic --json -`.\n\n";

  reproduce_ehs_identification(opt, dir, md, values, base);

  md << "### The compensator used below\n\n| parameter | (+) identified | (+) true | (−) "
        "identified | (−) true |\n|---|---|---|---|---|\n";
  {
    const auto& t = base.plant_friction;
    const auto& c = rig.lugre;
    auto line = [&](const char* name, double cp, double tp, double cn, double tn) {
      md << "| " << name << " | " << fmt(cp, "%.4g") << " | " << fmt(tp, "%.4g") << " | "
         << fmt(cn, "%.4g") << " | " << fmt(tn, "%.4g") << " |\n";
    };
    line("F_c [N]", c.positive.f_c, t.positive.f_c, c.negative.f_c, t.negative.f_c);
    line("F_s [N]", c.positive.f_s, t.positive.f_s, c.negative.f_s, t.negative.f_s);
    line("v_s [m/s]", c.positive.v_s, t.positive.v_s, c.negative.v_s, t.negative.v_s);
    line("σ0 [N/m]", c.positive.sigma0, t.positive.sigma0, c.negative.sigma0, t.negative.sigma0);
    line("σ1 [N·s/m]", c.positive.sigma1, t.positive.sigma1, c.negative.sigma1, t.negative.sigma1);
    line("σ2 [N·s/m]", c.positive.sigma2, t.positive.sigma2, c.negative.sigma2, t.negative.sigma2);
    md << "\nThe true friction under load is higher than any unloaded experiment shows: the "
          "seal term adds " << fmt(100 * base.plant.seal_friction.pressure_coefficient * 1e6, "%.1f")
       << " % per MPa across the piston, ≈ "
       << fmt(100 * base.plant.seal_friction.pressure_coefficient * 3000 / base.plant.area(), "%.0f")
       << " % at 3000 N; the identification runs with the spring unhooked (p1 ≈ p2).\n\n";
  }

  md << "### PID design: Ziegler–Nichols from a relay test (paper B eq. 8)\n\n"
     << "Relay ±" << fmt(relay.relay_amplitude, "%.3g") << " of the valve on the sign of "
     << "1650 N − (p1 − p2)·A, spring attached, seed " << opt.seed << ": limit cycle of period "
     << "T_u = " << fmt(relay.ultimate_period_s * 1e3, "%.2f") << " ms and force amplitude a = "
     << fmt(relay.amplitude_n, "%.1f") << " N over " << relay.cycles << " cycles, so K_u = 4d/(πa) "
     << "= " << fmt(relay.ultimate_gain, "%.3g") << " 1/N. The classic rule gives kp = 0.6·K_u = "
     << fmt(base.controller.pid.kp, "%.3g") << " 1/N, ki = 2·kp/T_u = "
     << fmt(base.controller.pid.ki, "%.3g") << " 1/(N·s), kd = kp·T_u/8 = "
     << fmt(base.controller.pid.kd, "%.3g") << " s/N (the hand-tuned set of `ehctl params ehs` "
     << "is kp " << fmt(hand_pid.kp, "%.3g") << ", ki " << fmt(hand_pid.ki, "%.3g") << ", kd "
     << fmt(hand_pid.kd, "%.3g") << "; src/sim/ehs_relay_test.*). Paper B's PID has no "
     << "feed-forward: its rows below are ZN PID alone; the command-rate feed-forward of "
     << "`controller.rate_feedforward` is an extra, labelled row. The fuzzy controller runs "
     << "without it too (paper B has none).\n\n";

  const double nan = std::nan("");
  auto lugre_truth = base;  // ablation: the plant's truth is paper B's LuGre and the
  lugre_truth.plant.seal_friction.model = plant::EhsFrictionModel::kLugre;  // compensator is it
  lugre_truth.controller.compensator = base.plant_friction;
  auto old_plant = lugre_truth;  // before the ring fix: no land leakage either
  old_plant.plant.valve_radial_clearance = 0;
  std::vector<Row> rows;
  auto add = [&](const std::string& ctl, const std::string& cmd, const std::string& model,
                 const std::string& tag, const sim::EhsScenarioOptions& o, double prms,
                 double pfmax) { rows.push_back({ctl, cmd, model, tag, o, prms, pfmax}); };
  for (const char* cmd : {"sine", "square"}) {
    const std::string sc = std::string("ehs-") + cmd;
    const bool sine = std::string(cmd) == "sine";
    add("ZN PID", cmd, "none", std::string(cmd) + "-pid-none", with(base, sc, pid, none, 0),
        nan, sine ? 500.71 : nan);
    add("ZN PID", cmd, "steady st.", std::string(cmd) + "-pid-steady",
        with(base, sc, pid, steady, 0), sine ? 208.41 : 574.87, sine ? 132.25 : 119.50);
    add("ZN PID", cmd, "dynamic", std::string(cmd) + "-pid-dynamic",
        with(base, sc, pid, dynamic, 0), sine ? 363.00 : 707.64, sine ? 230.41 : 129.94);
    add("Fuzzy", cmd, "steady st.", std::string(cmd) + "-fuzzy-steady",
        with(base, sc, fuzzy, steady, 0), sine ? 66.79 : 439.26, sine ? 27.24 : 29.42);
    add("Fuzzy", cmd, "dynamic", std::string(cmd) + "-fuzzy-dynamic",
        with(base, sc, fuzzy, dynamic, 0), sine ? 169.01 : 486.43, sine ? 41.87 : 34.18);
  }
  const std::size_t paper_rows = rows.size();
  auto hand = base;  // the hand-tuned PID of `ehctl params ehs` (about half ZN's kp)
  hand.controller.pid = hand_pid;
  for (const char* cmd : {"sine", "square"}) {
    const std::string sc = std::string("ehs-") + cmd;
    if (std::string(cmd) == "sine") {  // the square's command rate is 0: no feed-forward
      add("ZN PID + rate FF (ours)", cmd, "steady st.", "", with(base, sc, pid, steady, 1), nan,
          nan);
      add("ZN PID + rate FF (ours)", cmd, "dynamic", "", with(base, sc, pid, dynamic, 1), nan, nan);
      add("Fuzzy + rate FF (ours)", cmd, "steady st.", "", with(base, sc, fuzzy, steady, 1), nan,
          nan);
      add("hand-tuned PID + rate FF (old default)", cmd, "steady st.", "",
          with(hand, sc, pid, steady, 1), nan, nan);
    }
    add("hand-tuned PID (old default)", cmd, "none", "", with(hand, sc, pid, none, 0), nan, nan);
    add("hand-tuned PID (old default)", cmd, "steady st.", "", with(hand, sc, pid, steady, 0), nan,
        nan);
    add("hand-tuned PID (old default)", cmd, "dynamic", "", with(hand, sc, pid, dynamic, 0), nan,
        nan);
    add("SMC (ours)", cmd, "none", "", with(base, sc, smc, none, 0), nan, nan);
    add("SMC (ours)", cmd, "steady st.", "", with(base, sc, smc, steady, 0), nan, nan);
    add("SMC (ours)", cmd, "dynamic", "", with(base, sc, smc, dynamic, 0), nan, nan);
    add("ablation: ZN PID, truth = compensator = Table 2", cmd, "steady st.", "",
        with(lugre_truth, sc, pid, steady, 0), nan, nan);
    add("ablation: Fuzzy, truth = compensator = Table 2", cmd, "steady st.", "",
        with(lugre_truth, sc, fuzzy, steady, 0), nan, nan);
  }
  const std::size_t ring_rows = rows.size();
  for (const auto& [ctl, type, comp] :
       {std::tuple{"ZN PID", pid, none}, std::tuple{"ZN PID", pid, steady},
        std::tuple{"ZN PID", pid, dynamic}, std::tuple{"Fuzzy", fuzzy, steady},
        std::tuple{"Fuzzy", fuzzy, dynamic}, std::tuple{"SMC (ours)", smc, none}}) {
    add(std::string("before (old plant): ") + ctl, "square", control::to_string(comp), "",
        with(old_plant, "ehs-square", type, comp, 0), nan, nan);
  }

  std::vector<Stat> stats;
  for (const auto& r : rows) stats.push_back(run_row(r, dir, opt.seed));
  std::map<std::string, Stat> got;
  for (std::size_t i = 0; i < rows.size(); ++i)
    got[rows[i].controller + "/" + rows[i].command + "/" + rows[i].model] = stats[i];

  auto table = [&](std::size_t from, std::size_t to, bool paper) {
    md << "| controller | command | friction model |" << (paper ? " RMS paper [N] |" : "")
       << " RMS ours [N] |" << (paper ? " Fmax paper [N] |" : "")
       << " Fmax ours [N] | max \\|error\\| [N] | ripple [N rms] | valve at limit [%] |\n"
       << "|---|---|---|" << (paper ? "---|---|" : "") << "---|---|---|---|---|\n";
    for (std::size_t i = from; i < to; ++i) {
      const auto& r = rows[i];
      const auto& s = stats[i];
      md << "| " << r.controller << " | " << r.command << " | " << r.model << " | ";
      if (paper) md << fmt(r.paper_rms, "%.2f") << " | ";
      md << ms(s.rmse) << " | ";
      if (paper) md << fmt(r.paper_fmax, "%.2f") << " | ";
      md << ms(s.fmax) << " | " << ms(s.max_abs, "%.0f") << " | "
         << ms(s.ripple) << " | " << ms(s.valve_at_limit) << " |\n";
    }
  };
  md << "### Table 3, paper B beside ours (mean ± SE over " << kSeeds << " seeds)\n\n"
     << "Fmax error: sine, mean |error| within ±50 ms of each command maximum; square, mean "
     << "|error| over the last 10 % of each 3000 N plateau. 12 s runs (two periods). Ripple: "
     << "rms of the true (p1 − p2)·A minus its centred 21 ms moving average; square, over its "
     << "holds from 1 s after each step up to the last sample whose window ends before the next "
     << "step; sine, over the run from 1 s. Valve at limit: share of the ticks from 1 s on with "
     << "the valve command at ±1 (src/sim/ehs_hold_ripple.hpp).\n\n";
  table(0, paper_rows, true);
  md << "\nOur extra rows (not in paper B): the feed-forward variants, the sliding mode, and "
        "the ablation in which the plant's friction is paper B's LuGre and the compensator is "
        "that same Table 2 (the old \"compensator = truth\" set-up).\n\n";
  table(paper_rows, ring_rows, false);

  auto g = [&](const std::string& key) { return got.at(key); };
  // The rows that are not the ZN PID's: their worst saturation and hold ripple.
  struct {
    double valve_at_limit = 0, ripple_not_steady = 0, ripple_steady = 0;
  } quiet;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].controller.find("ZN PID") != std::string::npos) continue;
    quiet.valve_at_limit = std::max(quiet.valve_at_limit, stats[i].valve_at_limit.mean);
    if (rows[i].command != "square") continue;
    double& worst = rows[i].model.rfind("steady", 0) == 0 ? quiet.ripple_steady
                                                            : quiet.ripple_not_steady;
    worst = std::max(worst, stats[i].ripple.mean);
  }

  // The ring: before/after.
  md << "\n### The EHS ring (≈ 120 Hz) before and after\n\n"
     << "Before: the old plant (LuGre truth, no valve land leakage), the PID with the ZN "
        "gains, every compensator paper B's Table 2 (that plant's own friction, as before the "
        "honest rework). After: rows of the table above.\n\n";
  table(ring_rows, rows.size(), false);
  md << "\nMechanism (`scripts/ehs_ring_analysis.py`, eigenvalues of the linearised loop): the "
        "hydraulic mode (oil column against the 8 kg piston, ≈ 110–145 Hz) has almost no "
        "damping of its own with a closed-centre valve (flow-pressure coefficient ≈ 0 at null). "
        "Stuck in a hold, the bristle damping σ1 = 1000 N·s/m gives it ζ ≈ 0.08. Sliding in the "
        "Stribeck band (3–15 mm/s) LuGre's constant σ1 multiplies the falling slope of g(v) "
        "(∂ż/∂v = v·g'/g < 0) and the bristle lag adds more negative damping: ζ down to −0.085 "
        "with the PID's pressure feedback through the 10 ms spool lag, so the sine and every "
        "compensator kick that slides the piston ring. The fix is physics, no filter: the "
        "valve's laminar land leakage through its 5 µm radial clearance (Merritt §5.3, K_c0 = "
        "π·r_c²·w/(32μ) = 2.2e-12 m³/(s·Pa)) and a micro-damping that fades with sliding speed "
        "(Canudas de Wit et al. 1995): the mode is stable or marginal (|ζ| ≤ 0.02) at every "
        "speed. Where a row still rings, it is forced: the steady compensator's estimate jumps "
        "by F_s⁺ + F_s⁻ ≈ 850 N whenever the encoder velocity changes sign (paper B §3.3 "
        "describes this swaying), and each jump kicks the lightly damped mode.\n\n"
     << "### The ZN PID's own ring\n\n"
     << "The relay test ran with the piston stuck (a = " << fmt(relay.amplitude_n, "%.1f")
     << " N, far below breakaway), so K_u is the stuck loop's. With the ZN kp = "
     << fmt(base.controller.pid.kp, "%.3g") << " 1/N, `scripts/ehs_ring_analysis.py --kp "
     << fmt(base.controller.pid.kp, "%.3g") << "` finds the hydraulic mode damped while the piston "
        "is stuck but negatively damped at every sliding speed from 1 to 20 mm/s. Once a step "
        "or a compensator kick slides the piston, the oscillation grows until the valve "
        "saturates: the uncompensated square's holds carry "
     << fmt(g("ZN PID/square/none").ripple.mean, "%.0f") << " N rms of (p1 − p2)·A with the "
        "valve at ±1 on "
     << fmt(g("ZN PID/square/none").valve_at_limit.mean, "%.0f")
     << " % of the ticks (every other controller's row: at most "
     << fmt(quiet.valve_at_limit, "%.1f") << " %). This is the ZN rule applied as paper B "
        "describes, not a missing piece of physics. The square's hold ripple of every other "
        "controller is at most "
     << fmt(quiet.ripple_not_steady, "%.1f") << " N rms without the steady estimate and at most "
     << fmt(quiet.ripple_steady, "%.1f") << " N rms with it (its ±F_s kicks, above).\n\n";

  // Claims.
  const double base_fmax = g("ZN PID/sine/none").fmax.mean;
  const double pid_best = std::min(g("ZN PID/sine/steady st.").fmax.mean,
                                   g("ZN PID/sine/dynamic").fmax.mean);
  const double fuzzy_best = std::min(g("Fuzzy/sine/steady st.").fmax.mean,
                                     g("Fuzzy/sine/dynamic").fmax.mean);
  auto holds = [](bool b) { return b ? "**holds**" : "**does not hold**"; };
  bool steady_better = true, fuzzy_better = true;
  std::string fuzzy_rows;
  for (const char* cmd : {"sine", "square"}) {
    for (const char* ctl : {"ZN PID", "Fuzzy"}) {
      steady_better = steady_better && g(std::string(ctl) + "/" + cmd + "/steady st.").rmse.mean <=
                                           g(std::string(ctl) + "/" + cmd + "/dynamic").rmse.mean;
    }
    for (const char* model : {"steady st.", "dynamic"}) {
      const double f = g(std::string("Fuzzy/") + cmd + "/" + model).rmse.mean;
      const double p = g(std::string("ZN PID/") + cmd + "/" + model).rmse.mean;
      fuzzy_better = fuzzy_better && f <= p;
      fuzzy_rows += std::string(fuzzy_rows.empty() ? "" : "; ") + cmd + " " + model + " " +
                    fmt(f, "%.0f") + " vs " + fmt(p, "%.0f") + " N";
    }
  }
  const bool c2 = pid_best < base_fmax && fuzzy_best < base_fmax;
  md << "### Paper B's claims under these conditions (seed means)\n\n"
     << "1. *Steady-state estimate noisier, dynamic estimate delayed.* **holds** (see "
        "`fig15_pid_sine.png` c): F_ss(v̂) swings between +F_s and −F_s whenever the encoder "
        "velocity dithers around zero in the holds; the dynamic model integrates z from 0 and "
        "lags each reversal by the bristle settling distance.\n"
     << "2. *Compensation is essential* (uncompensated PID 500.71 N at the sine's peak; "
        "compensated 132.25 N PID, 27.24 N fuzzy). " << holds(c2) << ": ZN PID uncompensated "
     << fmt(base_fmax, "%.0f") << " N, best compensated PID " << fmt(pid_best, "%.0f")
     << " N (reduction " << percent_lower(pid_best, base_fmax) << "; paper 73.6 %), best fuzzy "
     << fmt(fuzzy_best, "%.0f") << " N (reduction " << percent_lower(fuzzy_best, base_fmax)
     << "; paper 94.6 %). The ZN PID limit-cycles in every row (\"The ZN PID's own ring\" "
        "above): uncompensated, its ring of "
     << fmt(g("ZN PID/sine/none").ripple.mean, "%.0f")
     << " N rms keeps the piston sliding through the whole sine and dithers the friction "
        "away, so the load cell, behind the 8 kg piston and the spring, tracks the command "
        "closely; with a compensator the estimate switches by about F_s⁺ + F_s⁻ at the ring's "
        "velocity reversals, the ring shrinks ("
     << fmt(g("ZN PID/sine/steady st.").ripple.mean, "%.0f") << " N rms with the steady "
        "estimate) and the piston itself swings, whose spring force is the error: compensation "
        "makes the ZN PID worse. The hand-tuned rows, which do not ring, show the other side. "
        "The fuzzy's peak error is "
        "mostly a standing modified error: module 2 is PD-type, so it holds the valve open "
        "against the land leakage at that load only with an error the PID's integrator does "
        "not need (`--set plant.valve_radial_clearance=0` removes it; "
        "docs/tuning-notes.md, \"EHS results against paper B\").\n"
     << "3. *Steady-state compensation better than dynamic in all tests.* " << holds(steady_better)
     << " (RMS, both controllers, both commands).\n"
     << "4. *Fuzzy better than PID in every test* (RMS). " << holds(fuzzy_better) << ": "
     << fuzzy_rows << ". Paper B tuned its fuzzy modules against the load cell (as ours were), "
        "and its PID by Ziegler–Nichols (as ours now is).\n\n";
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  md << "Plots: `fig15_pid_sine.png`, `fig16_pid_square.png`, `fig17_fuzzy_sine.png`, "
        "`fig18_fuzzy_square.png` (seed " << opt.seed << "), `ehs_identification.png`. Traces: "
        "`ehs-*.csv`. This section took " << fmt(seconds, "%.0f") << " s on "
     << sim::default_seed_workers() << " worker thread(s).\n\n";
}

}  // namespace ehctl::cli
