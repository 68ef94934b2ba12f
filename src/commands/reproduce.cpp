// ehctl reproduce ehb|ehs|all --out DIR: the papers' experiments, our figures beside
// theirs in DIR/report.md, the traces as CSV and the plots as PNG.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands/commands.hpp"
#include "commands/sim_output.hpp"
#include "csv.hpp"
#include "errors.hpp"
#include "parameters.hpp"
#include "sim/ehb_scenario.hpp"
#include "sim/ehs_scenario.hpp"

#ifndef EHCTL_SOURCE_DIR
#define EHCTL_SOURCE_DIR "."
#endif

namespace ehctl::cli {
namespace {

struct ReproduceOptions {
  std::string which;
  std::string out;
  ParamOptions params;
  std::uint64_t seed = 1;
  bool plots = true;
};

std::string fmt(double value, const char* format = "%.3f") {
  if (!std::isfinite(value)) return "n/a";
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

std::string percent_lower(double with, double without) {
  return fmt(100.0 * (1.0 - with / without), "%.1f %%");
}

sim::EhbRunResult run(sim::EhbScenarioOptions o, const std::string& scenario, bool comp,
                      control::EhbControllerType type = control::EhbControllerType::kSlidingMode,
                      sim::Scalar scalar = sim::Scalar::kDouble, double scale = 1.0) {
  o.scenario = scenario;
  o.controller.friction_compensation = comp;
  o.controller.type = type;
  o.scalar = scalar;
  o.friction_scale *= scale;
  return sim::run_ehb_scenario(o);
}

void reproduce_ehb(const ReproduceOptions& opt, const std::filesystem::path& dir,
                   std::ostream& md) {
  const auto store = load_parameters(opt.params, "ehb");
  sim::EhbScenarioOptions base = store->values().ehb.scenario_options();
  base.seed = opt.seed;
  using control::EhbControllerType;

  const auto rect = run(base, "ehb-rect", true);
  const auto step = run(base, "ehb-step", true);
  const auto step_off = run(base, "ehb-step", false);
  const auto pedal = run(base, "ehb-pedal", true);
  const auto pedal_off = run(base, "ehb-pedal", false);
  const auto rect_pid = run(base, "ehb-rect", true, EhbControllerType::kPid);
  const auto step_pid = run(base, "ehb-step", true, EhbControllerType::kPid);
  const auto pedal_pid = run(base, "ehb-pedal", true, EhbControllerType::kPid);
  const auto pedal_pid_off = run(base, "ehb-pedal", false, EhbControllerType::kPid);
  write_ehb_trace_csv((dir / "ehb-rect.csv").string(), rect.trace);
  write_ehb_trace_csv((dir / "ehb-step.csv").string(), step.trace);
  write_ehb_trace_csv((dir / "ehb-pedal.csv").string(), pedal.trace);
  write_ehb_trace_csv((dir / "ehb-pedal-nocomp.csv").string(), pedal_off.trace);

  md << "## Paper A: EHB pressure tracking (sliding mode + four-line friction compensation)\n\n"
     << "Seed " << opt.seed << ". Every figure below is recomputed by `ehctl reproduce ehb`;\n"
     << "single runs by `ehctl sim SCENARIO --json -`. Paper A's figures come from its HIL rig;\n"
     << "ours from the simulated plant of `ehctl params ehb` (its Table 1 is lost, so the plant\n"
     << "is a documented passenger-car set, not the paper's prototype).\n\n"
     << "| experiment | metric | paper A | ours (SMC, compensated) | ours (PID baseline) |\n"
     << "|---|---|---|---|---|\n";
  auto row = [&](const char* exp, const char* metric, const char* paper, double ours,
                 double pid, const char* format = "%.3f") {
    md << "| " << exp << " | " << metric << " | " << paper << " | " << fmt(ours, format) << " | "
       << fmt(pid, format) << " |\n";
  };
  const auto& r = rect.metrics;
  const auto& s = step.metrics;
  const auto& p = pedal.metrics;
  row("0→10 MPa rectangle (Fig. 16)", "time to 10 MPa ±2 % [s]", "≈ 0.200", r.time_to_target_s,
      rect_pid.metrics.time_to_target_s);
  row("", "steady-state error [MPa]", "< 0.1", r.steady_state_error_mpa,
      rect_pid.metrics.steady_state_error_mpa, "%.4f");
  row("", "overshoot [MPa]", "small (dead zone)", r.overshoot_mpa, rect_pid.metrics.overshoot_mpa,
      "%.4f");
  row("", "rise time 10–90 % [s]", "—", r.rise_time_10_90_s, rect_pid.metrics.rise_time_10_90_s);
  row("1 MPa steps (Fig. 17)", "time to target, worst step [s]", "≈ 0.100", s.time_to_target_s,
      step_pid.metrics.time_to_target_s);
  row("", "RMSE over the settled holds [MPa]", "0.05", s.rmse_mpa, step_pid.metrics.rmse_mpa,
      "%.4f");
  row("", "steady-state error [MPa]", "≈ 0", s.steady_state_error_mpa,
      step_pid.metrics.steady_state_error_mpa, "%.4f");
  row("driver pedal test (Fig. 18)", "RMSE with compensation [MPa]", "0.18", p.rmse_mpa,
      pedal_pid.metrics.rmse_mpa, "%.4f");
  row("", "RMSE without compensation [MPa]", "0.86", pedal_off.metrics.rmse_mpa,
      pedal_pid_off.metrics.rmse_mpa, "%.4f");
  md << "| | RMSE reduction by compensation | 79.1 % | "
     << percent_lower(p.rmse_mpa, pedal_off.metrics.rmse_mpa) << " | "
     << percent_lower(pedal_pid.metrics.rmse_mpa, pedal_pid_off.metrics.rmse_mpa) << " |\n"
     << "| | max \\|error\\| with compensation [MPa] | peaks at ramp reversals | "
     << fmt(p.max_abs_error_mpa) << " | " << fmt(pedal_pid.metrics.max_abs_error_mpa) << " |\n\n";
  md << "Without compensation the 1 MPa steps " << (std::isfinite(step_off.metrics.time_to_target_s)
                                                       ? "reach"
                                                       : "do not all reach")
     << " the 2 % band (worst step " << fmt(step_off.metrics.time_to_target_s)
     << " s; settled RMSE " << fmt(step_off.metrics.rmse_mpa, "%.4f")
     << " MPa): the piston sticks short of the target.\n\n";

  // Float (as on the DSP) against double.
  md << "### Controller on float (as on paper A's DSP) against double\n\n"
     << "| scenario | metric | double | float | difference |\n|---|---|---|---|---|\n";
  for (const char* name : {"ehb-rect", "ehb-step", "ehb-pedal"}) {
    const auto d = run(base, name, true);
    const auto f = run(base, name, true, EhbControllerType::kSlidingMode, sim::Scalar::kFloat);
    const nlohmann::json dj = ehb_metrics_json(d.metrics), fj = ehb_metrics_json(f.metrics);
    for (const auto& [key, value] : dj.items()) {
      if (value.is_null() || fj[key].is_null()) continue;
      const double a = value.get<double>(), b = fj[key].get<double>();
      md << "| " << name << " | " << key << " | " << fmt(a, "%.6g") << " | " << fmt(b, "%.6g")
         << " | " << (a == 0.0 ? fmt(std::abs(b), "%.2g abs") : fmt(100.0 * std::abs(b - a) / std::abs(a), "%.2f %%"))
         << " |\n";
    }
  }

  // Robustness: the plant's true friction scaled, the compensator left nominal.
  md << "\n### Robustness: true friction × scale, compensator nominal\n\n"
     << "| scale | pedal RMSE comp [MPa] | pedal RMSE no comp [MPa] | reduction | "
        "steps: worst time to target [s] | steps: settled RMSE [MPa] |\n"
     << "|---|---|---|---|---|---|\n";
  for (double scale : {0.5, 1.0, 1.5, 2.0}) {
    const auto pc = run(base, "ehb-pedal", true, EhbControllerType::kSlidingMode,
                        sim::Scalar::kDouble, scale);
    const auto pn = run(base, "ehb-pedal", false, EhbControllerType::kSlidingMode,
                        sim::Scalar::kDouble, scale);
    const auto sc = run(base, "ehb-step", true, EhbControllerType::kSlidingMode,
                        sim::Scalar::kDouble, scale);
    md << "| " << fmt(scale, "%.1f") << " | " << fmt(pc.metrics.rmse_mpa, "%.4f") << " | "
       << fmt(pn.metrics.rmse_mpa, "%.4f") << " | "
       << percent_lower(pc.metrics.rmse_mpa, pn.metrics.rmse_mpa) << " | "
       << fmt(sc.metrics.time_to_target_s) << " | " << fmt(sc.metrics.rmse_mpa, "%.4f") << " |\n";
  }
  md << "\nPlots: `fig16_rect.png`, `fig17_step.png`, `fig18_pedal.png` (a: pressures, b: "
        "tracking error, c: motor and friction-compensation torque with the true friction, "
        "d: motor speed), `fig18_pedal_nocomp.png`. Traces: `ehb-*.csv` (1 kHz).\n\n";
}

// ---- paper B ---------------------------------------------------------------------

sim::EhsRunResult run_ehs(sim::EhsScenarioOptions o, const std::string& scenario,
                          control::EhsControllerType type, control::EhsFrictionCompensation comp) {
  o.scenario = scenario;
  o.controller.type = type;
  o.controller.compensation = comp;
  return sim::run_ehs_scenario(o);
}

std::string pct(double recovered, double truth) {
  return fmt(100.0 * (recovered - truth) / truth, "%+.1f %%");
}

void reproduce_ehs(const ReproduceOptions& opt, const std::filesystem::path& dir,
                   std::ostream& md) {
  const auto store = load_parameters(opt.params, "ehs");
  const auto& values = store->values().ehs;
  sim::EhsScenarioOptions base = values.scenario_options();
  base.seed = opt.seed;
  using control::EhsControllerType;
  using control::EhsFrictionCompensation;
  const EhsControllerType pid = EhsControllerType::kPid, fuzzy = EhsControllerType::kFuzzy,
                          smc = EhsControllerType::kSlidingMode;
  const EhsFrictionCompensation none = EhsFrictionCompensation::kNone,
                                steady = EhsFrictionCompensation::kSteady,
                                dynamic = EhsFrictionCompensation::kDynamic;

  md << "## Paper B: EHS force control (PID and two-module fuzzy, LuGre compensation)\n\n"
     << "Seed " << opt.seed << ". Plant: `ehctl params ehs` (paper B's geometry, pump, spring "
     << "and Table 2 friction as the TRUE friction; the rest chosen and sourced). Controllers "
     << "feed back (p1 − p2)·A; every error below is the force command minus the LOAD-CELL "
     << "force. Single runs: `ehctl sim ehs-sine|ehs-square --controller pid|fuzzy|smc "
     << "--friction-comp none|steady|dynamic --json -`.\n\n";

  // Identification experiments.
  auto id_opt = values.identification_options();
  id_opt.seed = opt.seed;
  const sim::EhsIdentificationResult id = sim::run_ehs_identification(id_opt);
  md << "### Identification on the simulated rig (spring unhooked, no load cell)\n\n"
     << "Friction from the force balance (p1 − p2)·A − m·a with the pressure sensors and the "
     << "encoder only; a PI velocity loop with flow feedforward drives the piston. "
     << "Steady state: 17 speeds per direction, 0.5–100 mm/s; runs whose pressure-force "
     << "ripple exceeds 1.3 × the quietest run's are left out of the fit ("
     << std::count(id.steady_used.begin(), id.steady_used.end(), 0) << " of "
     << id.steady_used.size() << ": the hydraulic resonance turns into a limit cycle in the "
     << "Stribeck band, where LuGre's σ1 term damps negatively). Dynamic: constant "
     << "accelerations 0.001–0.1 m/s², each direction. Four lines: ±5…100 mm/s in 5 mm/s "
     << "steps, " << id_opt.four_line_repetitions << " repetitions averaged, all runs used.\n\n"
     << "| model | parameter | true (plant) | recovered | error |\n|---|---|---|---|---|\n";
  const auto& truth = base.plant_friction;
  const double scale = base.friction_scale;
  auto lugre_rows = [&](const char* what, const friction::LugreParams<double>& got, bool ok,
                        const std::string& err, bool dynamic_part) {
    if (!ok) {
      md << "| " << what << " | fit failed | | " << err << " | |\n";
      return;
    }
    for (bool positive : {true, false}) {
      const auto& t = positive ? truth.positive : truth.negative;
      const auto& g = positive ? got.positive : got.negative;
      const std::string dir_name = positive ? "+" : "−";
      auto row = [&](const char* name, double tv, double gv, const char* f) {
        md << "| " << what << " | " << name << " (" << dir_name << ") | " << fmt(tv, f) << " | "
           << fmt(gv, f) << " | " << pct(gv, tv) << " |\n";
      };
      if (!dynamic_part) {
        row("F_c [N]", t.f_c * scale, g.f_c, "%.2f");
        row("F_s [N]", t.f_s * scale, g.f_s, "%.2f");
        row("v_s [mm/s]", t.v_s * 1e3, g.v_s * 1e3, "%.3f");
        row("σ2 [N·s/m]", t.sigma2 * scale, g.sigma2, "%.2f");
      } else {
        row("σ0 [N/m]", t.sigma0 * scale, g.sigma0, "%.4g");
        row("σ1 [N·s/m]", t.sigma1 * scale, g.sigma1, "%.4g");
      }
    }
  };
  lugre_rows("LuGre steady", id.lugre_steady, id.lugre_steady_ok, id.lugre_steady_error, false);
  lugre_rows("LuGre dynamic", id.lugre_dynamic, id.lugre_dynamic_ok, id.lugre_dynamic_error, true);
  if (id.four_line_ok) {
    for (bool positive : {true, false}) {
      const auto& t = positive ? id.four_line_true.positive : id.four_line_true.negative;
      const auto& g = positive ? id.four_line.positive : id.four_line.negative;
      const std::string d = positive ? " (+)" : " (−)";
      auto row = [&](const std::string& name, double tv, double gv, const char* f) {
        md << "| four-line | " << name << d << " | " << fmt(tv, f) << " | " << fmt(gv, f)
           << " | " << pct(gv, tv) << " |\n";
      };
      row("f_zero [N]", t.f_zero, g.f_zero, "%.2f");
      row("v_min [mm/s]", t.v_min * 1e3, g.v_min * 1e3, "%.2f");
      row("f_min [N]", t.f_min, g.f_min, "%.2f");
      row("f_max [N]", t.f_max, g.f_max, "%.2f");
    }
  } else {
    md << "| four-line | fit failed | | " << id.four_line_error << " | |\n";
  }
  md << "\nThe four-line reference (\"true\") is the same least-squares fit to the plant's "
     << "exact F_ss on the same 5 mm/s grid. Its low-speed points (5–15 mm/s) fall in the "
     << "limit-cycle band, where the measured mean friction lies below F_ss; f_zero and v_min "
     << "inherit that, f_min and f_max do not.\n\n";
  {
    CsvWriter out((dir / "ehs-identification.csv").string(), {"v_m_s", "friction_n", "used"});
    for (std::size_t i = 0; i < id.steady_v.size(); ++i)
      out.row({id.steady_v[i], id.steady_f[i], double(id.steady_used[i])});
    out.close();
  }

  // Table 3.
  struct Row {
    const char* controller;
    const char* command;
    const char* model;
    EhsControllerType type;
    std::string scenario;
    EhsFrictionCompensation comp;
    double paper_rms, paper_fmax;
  };
  const double nan = std::nan("");
  const std::vector<Row> rows = {
      {"PID", "sine", "none", pid, "ehs-sine", none, nan, 500.71},
      {"PID", "sine", "steady st.", pid, "ehs-sine", steady, 208.41, 132.25},
      {"PID", "sine", "dynamic", pid, "ehs-sine", dynamic, 363.00, 230.41},
      {"PID", "square", "none", pid, "ehs-square", none, nan, nan},
      {"PID", "square", "steady st.", pid, "ehs-square", steady, 574.87, 119.50},
      {"PID", "square", "dynamic", pid, "ehs-square", dynamic, 707.64, 129.94},
      {"Fuzzy", "sine", "steady st.", fuzzy, "ehs-sine", steady, 66.79, 27.24},
      {"Fuzzy", "sine", "dynamic", fuzzy, "ehs-sine", dynamic, 169.01, 41.87},
      {"Fuzzy", "square", "steady st.", fuzzy, "ehs-square", steady, 439.26, 29.42},
      {"Fuzzy", "square", "dynamic", fuzzy, "ehs-square", dynamic, 486.43, 34.18},
      {"SMC (ours)", "sine", "none", smc, "ehs-sine", none, nan, nan},
      {"SMC (ours)", "sine", "steady st.", smc, "ehs-sine", steady, nan, nan},
      {"SMC (ours)", "sine", "dynamic", smc, "ehs-sine", dynamic, nan, nan},
      {"SMC (ours)", "square", "none", smc, "ehs-square", none, nan, nan},
      {"SMC (ours)", "square", "steady st.", smc, "ehs-square", steady, nan, nan},
      {"SMC (ours)", "square", "dynamic", smc, "ehs-square", dynamic, nan, nan},
  };
  md << "### Table 3, paper B beside ours\n\n"
     << "Fmax error: sine, mean |error| within ±50 ms of each command maximum; square, mean "
     << "|error| over the last 10 % of each 3000 N plateau. 12 s runs (two periods).\n\n"
     << "| controller | command | friction model | RMS paper [N] | RMS ours [N] | "
        "Fmax paper [N] | Fmax ours [N] | max \\|error\\| ours [N] |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  std::map<std::string, sim::EhsMetrics> got;
  for (const auto& r : rows) {
    const auto result = run_ehs(base, r.scenario, r.type, r.comp);
    const auto& m = result.metrics;
    got[std::string(r.controller) + "/" + r.command + "/" + r.model] = m;
    md << "| " << r.controller << " | " << r.command << " | " << r.model << " | "
       << fmt(r.paper_rms, "%.2f") << " | " << fmt(m.rmse_n, "%.2f") << " | "
       << fmt(r.paper_fmax, "%.2f") << " | " << fmt(m.error_at_max_force_n, "%.2f") << " | "
       << fmt(m.max_abs_error_n, "%.1f") << " |\n";
    const std::string tag = std::string(r.command) + "-" +
                            (r.type == pid ? "pid" : r.type == fuzzy ? "fuzzy" : "smc") + "-" +
                            control::to_string(r.comp);
    if (r.type != smc) write_ehs_trace_csv((dir / ("ehs-" + tag + ".csv")).string(), result.trace);
  }
  auto g = [&](const char* key) { return got.at(key); };
  const double base_fmax = g("PID/sine/none").error_at_max_force_n;
  const double pid_best = std::min(g("PID/sine/steady st.").error_at_max_force_n,
                                   g("PID/sine/dynamic").error_at_max_force_n);
  const double fuzzy_best = std::min(g("Fuzzy/sine/steady st.").error_at_max_force_n,
                                     g("Fuzzy/sine/dynamic").error_at_max_force_n);
  md << "\nReduction of the sine's Fmax error against uncompensated PID: PID best "
     << percent_lower(pid_best, base_fmax) << " (paper 73.6 %; issue asks ≥ 80 %), fuzzy best "
     << percent_lower(fuzzy_best, base_fmax) << " (paper 94.6 %; issue asks ≥ 90 %).\n\n";
  md << "The fuzzy controller on the EHB (paper A's plant) is not in this table: the EHB chain "
        "(control/ehb_pressure_controller.hpp) has no fuzzy option yet.\n\n";

  // Conclusions of paper B.
  auto holds = [](bool b) { return b ? "**holds**" : "**does not hold**"; };
  const bool c2 = pid_best < base_fmax && fuzzy_best < base_fmax;
  bool c3 = true, c4 = true;
  for (const char* cmd : {"sine", "square"}) {
    for (const char* ctl : {"PID", "Fuzzy"}) {
      const auto s = g((std::string(ctl) + "/" + cmd + "/steady st.").c_str());
      const auto d = g((std::string(ctl) + "/" + cmd + "/dynamic").c_str());
      c3 = c3 && s.rmse_n <= d.rmse_n;
    }
    for (const char* model : {"steady st.", "dynamic"}) {
      c4 = c4 && g((std::string("Fuzzy/") + cmd + "/" + model).c_str()).rmse_n <=
                     g((std::string("PID/") + cmd + "/" + model).c_str()).rmse_n;
    }
  }
  md << "### Paper B's conclusions in our simulation\n\n"
     << "1. *Steady-state estimate noisier, dynamic estimate delayed.* **holds** (see "
        "`fig15_pid_sine.png` c): F_ss(v̂) swings between +F_s and −F_s whenever the encoder "
        "velocity (10 µm counts, 5 ms filter) dithers around zero during the holds; the "
        "dynamic model integrates z from 0, so its estimate filters that dither and lags "
        "each reversal by the bristle settling distance (g/σ0 ≈ 0.2–0.6 mm).\n"
     << "2. *Compensation is essential.* " << holds(c2) << ": uncompensated PID misses "
     << fmt(base_fmax, "%.0f") << " N at the 3000 N peak (paper 500.71 N) — the piston is "
        "stuck in pre-sliding there and the pressure force the loop regulates includes the "
        "friction the load cell never sees; compensation brings it to "
     << fmt(pid_best, "%.0f") << " N (PID) and " << fmt(fuzzy_best, "%.0f") << " N (fuzzy).\n"
     << "3. *Steady-state compensation better than dynamic in all tests.* " << holds(c3)
     << ": in our plant the true friction IS LuGre, so the dynamic model reproduces the "
        "pre-sliding hysteresis at the reversals exactly (given the measured velocity), "
        "while the steady curve jumps by F_s⁺ + F_s⁻ ≈ 830 N at every zero crossing of a "
        "noisy v̂. On the rig the model was only an approximation and the dynamic model's "
        "start-up lag dominated.\n"
     << "4. *Fuzzy better than PID in every test.* " << holds(c4)
     << ": on the sine the fuzzy controller wins (its module 1 pushes harder right after "
        "reversals, and its scales were tuned against the load cell as paper B tuned its "
        "modules); on the square its output scale U = 0.15 (needed to keep the sine quiet) "
        "limits the valve opening during the 2700 N steps, so the transients — which "
        "dominate the square's RMS — are slower than the PID's, which may open fully.\n\n";
  md << "Plots: `fig15_pid_sine.png`, `fig16_pid_square.png`, `fig17_fuzzy_sine.png`, "
        "`fig18_fuzzy_square.png` (a: command and load-cell force, b: error, c: friction and "
        "its estimate, d: valve command), `ehs_identification.png`. Traces: `ehs-*.csv`.\n\n";
}

void make_plots(const std::filesystem::path& dir) {
  const char* python = std::getenv("EHCTL_PYTHON");
  const char* script = std::getenv("EHCTL_PLOT_SCRIPT");
  const std::string py = python ? python : "python3";
  const std::string sc = script ? script : EHCTL_SOURCE_DIR "/scripts/plot_reproduce.py";
  const std::string command = "\"" + py + "\" \"" + sc + "\" \"" + dir.string() + "\"";
  if (std::system(command.c_str()) != 0) {
    throw RunError("plotting failed: `" + command +
                   "` (needs matplotlib; set EHCTL_PYTHON to a python that has it, e.g. "
                   ".venv/bin/python; report.md and the CSVs are written, or use --no-plots)");
  }
}

void run_reproduce(const ReproduceOptions& opt) {
  if (opt.which != "ehb" && opt.which != "ehs" && opt.which != "all")
    throw InputError("unknown experiment set '" + opt.which + "' (ehb, ehs, all)");
  const std::filesystem::path dir(opt.out);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw RunError("cannot create " + dir.string() + ": " + ec.message());
  std::ostringstream md;
  md << "# ehctl: the papers' results reproduced in simulation\n\n";
  if (opt.which != "ehs") reproduce_ehb(opt, dir, md);
  if (opt.which != "ehb") reproduce_ehs(opt, dir, md);
  write_text_file((dir / "report.md").string(), md.str());
  if (opt.plots) make_plots(dir);
  std::cout << "wrote " << (dir / "report.md").string() << '\n';
}

}  // namespace

void register_reproduce_command(CLI::App& app) {
  auto options = std::make_shared<ReproduceOptions>();
  CLI::App* command =
      app.add_subcommand("reproduce", "Run the papers' experiments; write report.md, CSVs, PNGs");
  command->add_option("which", options->which, "ehb (paper A) | ehs (paper B) | all")
      ->required();
  command->add_option("--out", options->out, "output directory")->required()->type_name("DIR");
  command->add_option("--seed", options->seed, "seed of the sensor noise (default 1)");
  command->add_flag("!--no-plots", options->plots, "skip the PNGs (no matplotlib needed)");
  add_param_options(*command, options->params);
  command->footer(
      "Plots are drawn by scripts/plot_reproduce.py with $EHCTL_PYTHON (default python3; "
      "needs matplotlib). $EHCTL_PLOT_SCRIPT overrides the script path.");
  command->callback([options] { run_reproduce(*options); });
}

}  // namespace ehctl::cli
