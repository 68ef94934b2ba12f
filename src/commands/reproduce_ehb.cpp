// `ehctl reproduce ehb`: paper A's experiments on the EHB, our figures beside theirs.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "commands/reproduce_report.hpp"
#include "commands/sim_output.hpp"
#include "csv.hpp"
#include "errors.hpp"
#include "parameters.hpp"
#include "sim/ehb_scenario.hpp"

namespace ehctl::cli {
namespace {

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

  reproduce_ehb_float(base, md);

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
