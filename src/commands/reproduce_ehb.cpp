// `ehctl reproduce ehb`: paper A's experiments on the EHB, our figures beside theirs.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "commands/reproduce_report.hpp"
#include "commands/sim_output.hpp"
#include "csv.hpp"
#include "errors.hpp"
#include "parameters.hpp"
#include "sim/ehb_scenario.hpp"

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

sim::EhbRunResult run(const sim::EhbScenarioOptions& base, const std::string& scenario, bool comp,
                      control::EhbControllerType type = control::EhbControllerType::kSlidingMode,
                      sim::Scalar scalar = sim::Scalar::kDouble, double scale = 1.0) {
  return sim::run_ehb_scenario(ehb_run_options(base, scenario, comp, type, scalar, scale));
}

// RMS of the tick-to-tick change of the applied motor torque [N·m]: how hard the loop
// works the motor (torque ripple), which the tracking metrics do not show.
double torque_activity(const sim::EhbTrace& trace) {
  const auto& u = trace.motor_torque_nm;
  double sum = 0;
  for (std::size_t k = 1; k < u.size(); ++k) sum += (u[k] - u[k - 1]) * (u[k] - u[k - 1]);
  return u.size() > 1 ? std::sqrt(sum / double(u.size() - 1)) : 0.0;
}

const char* controller_name(control::EhbControllerType type) {
  switch (type) {
    case control::EhbControllerType::kPid:
      return "PID";
    case control::EhbControllerType::kFuzzy:
      return "Fuzzy (paper B's)";
    default:
      return "SMC";
  }
}

// Paper B's Table 3 layout for the three EHB controllers (issue 4): every scenario with
// and without the four-line compensation.
void write_controller_table(const sim::EhbScenarioOptions& base, const std::filesystem::path& dir,
                            std::ostream& md) {
  using control::EhbControllerType;
  struct Got {
    sim::EhbMetrics m;
    double activity;
  };
  std::map<std::string, Got> got;
  md << "### SMC, PID and paper B's fuzzy controller on the EHB (paper B Table 3 layout)\n\n"
     << "RMS: ehb-rect and ehb-step over the settled holds, ehb-pedal over the whole run. "
     << "Error at target: the steady-state error (mean |error| over the last 20 % of the worst "
     << "hold; none for the moving pedal reference). Torque activity: RMS of the applied motor "
     << "torque's change per 1 ms tick. Fuzzy: `--controller fuzzy`, rule tables and scales in "
     << "`control/ehb_fuzzy_pressure.hpp` and `ehctl params ehb` (controller.fuzzy.*); no paper "
     << "has it, so there is no paper column.\n\n"
     << "| controller | scenario | compensation | RMS [MPa] | error at target / steady-state "
        "[MPa] | max \\|error\\| [MPa] | time to target [s] | torque activity [N·m/tick] |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (auto type :
       {EhbControllerType::kSlidingMode, EhbControllerType::kPid, EhbControllerType::kFuzzy}) {
    for (const char* scenario : {"ehb-rect", "ehb-step", "ehb-pedal"}) {
      for (bool comp : {true, false}) {
        const auto r = run(base, scenario, comp, type);
        const auto& m = r.metrics;
        const double activity = torque_activity(r.trace);
        got[std::string(controller_name(type)) + scenario + (comp ? "on" : "off")] = {m, activity};
        md << "| " << controller_name(type) << " | " << scenario << " | " << (comp ? "on" : "off")
           << " | " << fmt(m.rmse_mpa, "%.4f") << " | " << fmt(m.steady_state_error_mpa, "%.4f")
           << " | " << fmt(m.max_abs_error_mpa, "%.3f") << " | " << fmt(m.time_to_target_s) << " | "
           << fmt(activity, "%.3f") << " |\n";
        if (type == EhbControllerType::kFuzzy && std::string(scenario) == "ehb-pedal" && comp)
          write_ehb_trace_csv((dir / "ehb-pedal-fuzzy.csv").string(), r.trace);
      }
    }
  }
  auto g = [&](const char* ctl, const char* scenario, const char* comp) {
    return got.at(std::string(ctl) + scenario + comp);
  };
  const char* fz = "Fuzzy (paper B's)";
  const auto& c = base.controller;
  const double fuzzy_slope = c.fuzzy.output_scale / c.fuzzy.error_scale;
  const double j_over_kh = base.plant.inertia / base.plant.hydraulic_gain();
  const double pedal_slope = j_over_kh * c.pedal_smc.reaching_rate * c.pedal_smc.lambda +
                             c.pedal_smc.switching_gain * c.pedal_smc.lambda /
                                 c.pedal_smc.boundary_layer;
  const Got fuzzy_pedal = g(fz, "ehb-pedal", "on"), smc_pedal = g("SMC", "ehb-pedal", "on");
  md << "\nWhere fuzzy stands: on the driver pedal test it tracks "
     << (fuzzy_pedal.m.rmse_mpa < smc_pedal.m.rmse_mpa ? "better" : "worse") << " than the SMC ("
     << fmt(fuzzy_pedal.m.rmse_mpa, "%.4f") << " against " << fmt(smc_pedal.m.rmse_mpa, "%.4f")
     << " MPa compensated, " << fmt(g(fz, "ehb-pedal", "off").m.rmse_mpa, "%.4f") << " against "
     << fmt(g("SMC", "ehb-pedal", "off").m.rmse_mpa, "%.4f")
     << " MPa without), because it is the stiffer loop: its slope at rest U/E = "
     << fmt(fuzzy_slope, "%.2g") << " N·m/Pa is near the active-braking SMC's, while under the "
     << "pedal the SMC runs soft gains ((J/K_h)·η·λ + K·λ/Φ = " << fmt(pedal_slope, "%.2g")
     << " N·m/Pa) chosen to keep the motor quiet under the driver's foot. The price is torque "
        "activity, "
     << fmt(fuzzy_pedal.activity, "%.3f") << " against " << fmt(smc_pedal.activity, "%.3f")
     << " N·m per tick (pressure-sensor noise through the steeper table). For the same "
        "reason compensation matters little to it (breakaway "
     << fmt(base.plant_friction.positive.f_s, "%.2f") << " N·m needs only "
     << fmt(base.plant_friction.positive.f_s / fuzzy_slope * 1e-6, "%.3f")
     << " MPa of error): the 1 MPa steps reach the target with and without. On the 10 MPa "
        "request it is the slowest ("
     << fmt(g(fz, "ehb-rect", "on").m.time_to_target_s) << " s against "
     << fmt(g("SMC", "ehb-rect", "on").m.time_to_target_s)
     << " s for the SMC): the table's PB row, u ≈ 1 + ė/E_d, holds the approach rate near "
        "E_d = "
     << fmt(c.fuzzy.error_rate_scale * 1e-6, "%.0f")
     << " MPa/s (load torque fed forward at the measured pressure, so u = 0 coasts), which "
        "is what keeps it from overshooting: with both universes saturated there is no room "
        "for the SMC's full-torque rise and model-based braking point, and a larger E_d "
        "overshoots (header of ehb_fuzzy_pressure.hpp).\n\n";
}

}  // namespace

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
  auto row = [&](const char* exp, const char* metric, const char* paper, double ours, double pid,
                 const char* format = "%.3f") {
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
  md << "Without compensation the 1 MPa steps "
     << (std::isfinite(step_off.metrics.time_to_target_s) ? "reach" : "do not all reach")
     << " the 2 % band (worst step " << fmt(step_off.metrics.time_to_target_s)
     << " s; settled RMSE " << fmt(step_off.metrics.rmse_mpa, "%.4f")
     << " MPa): the piston sticks short of the target.\n\n";

  write_controller_table(base, dir, md);

  reproduce_ehb_float(base, md);

  reproduce_ehb_modes(base, dir, md);

  // Robustness: the plant's true friction scaled, the compensator left nominal.
  md << "### Robustness: true friction × scale, compensator nominal\n\n"
     << "| scale | pedal RMSE comp [MPa] | pedal RMSE no comp [MPa] | reduction | "
        "steps: worst time to target [s] | steps: settled RMSE [MPa] |\n"
     << "|---|---|---|---|---|---|\n";
  for (double scale : {0.5, 1.0, 1.5, 2.0}) {
    const auto pc =
        run(base, "ehb-pedal", true, EhbControllerType::kSlidingMode, sim::Scalar::kDouble, scale);
    const auto pn =
        run(base, "ehb-pedal", false, EhbControllerType::kSlidingMode, sim::Scalar::kDouble, scale);
    const auto sc =
        run(base, "ehb-step", true, EhbControllerType::kSlidingMode, sim::Scalar::kDouble, scale);
    md << "| " << fmt(scale, "%.1f") << " | " << fmt(pc.metrics.rmse_mpa, "%.4f") << " | "
       << fmt(pn.metrics.rmse_mpa, "%.4f") << " | "
       << percent_lower(pc.metrics.rmse_mpa, pn.metrics.rmse_mpa) << " | "
       << fmt(sc.metrics.time_to_target_s) << " | " << fmt(sc.metrics.rmse_mpa, "%.4f") << " |\n";
  }
  md << "\nPlots: `fig16_rect.png`, `fig17_step.png`, `fig18_pedal.png` (a: pressures, b: "
        "tracking error, c: motor and friction-compensation torque with the true friction, "
        "d: motor speed), `fig18_pedal_nocomp.png`. Traces: `ehb-*.csv` (1 kHz).\n\n";
}

}  // namespace ehctl::cli
