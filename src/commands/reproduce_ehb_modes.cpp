// `ehctl reproduce ehb`, the operating modes of paper A §2 (Fig. 1): regenerative
// blending, the booster and the fail-safe. Paper A describes the modes but reports no
// figures for them, so the tables have no paper column.
#include <cmath>
#include <filesystem>
#include <ostream>
#include <string>

#include "commands/reproduce_report.hpp"
#include "commands/sim_output.hpp"
#include "csv.hpp"
#include "sim/ehb_mode_scenarios.hpp"

namespace ehctl::cli {
namespace {

double figure(const sim::EhbMetrics& m, const char* key) {
  for (const auto& x : m.mode)
    if (x.key == key) return x.value;
  return std::nan("");
}

sim::EhbModeRunResult run_mode(sim::EhbScenarioOptions o, const std::string& scenario) {
  o.scenario = scenario;
  return sim::run_ehb_mode_scenario_traced(o);
}

// The 1 kHz trace of a mode scenario with the columns its plots need.
void write_mode_csv(const std::filesystem::path& path, const sim::EhbModeRunResult& r) {
  const auto& tr = r.result.trace;
  const auto& mt = r.mode;
  CsvWriter out(path.string(), {"t_s", "pedal_stroke_m", "p_des_mpa", "p_m_mpa", "p_w_mpa",
                                "push_rod_force_n", "backup_pressure_mpa", "mode", "unhealthy",
                                "speed_m_s", "demand_decel_m_s2", "decel_m_s2", "regen_torque_nm"});
  for (std::size_t k = 0; k < tr.t_s.size(); ++k)
    out.row({tr.t_s[k], tr.pedal_stroke_m[k], tr.p_des_pa[k] * 1e-6, tr.p_m_pa[k] * 1e-6,
             tr.p_w_pa[k] * 1e-6, mt.push_rod_force_n[k], mt.backup_pressure_pa[k] * 1e-6,
             double(mt.mode[k]), double(tr.fault[k]), mt.speed_m_s[k], mt.demand_decel_m_s2[k],
             mt.decel_m_s2[k], mt.regen_torque_nm[k]});
  out.close();
}

}  // namespace

void reproduce_ehb_modes(const sim::EhbScenarioOptions& base, const std::filesystem::path& dir,
                         std::ostream& md) {
  const auto& mp = base.modes;
  md << "### Operating modes (paper A §2, Fig. 1)\n\n"
     << "Paper A describes four modes and measures none of them; these runs check that the "
        "simulated circuit does what §2 says. Traces: `ehb-regen.csv`, `ehb-failsafe.csv`, "
        "`ehb-boost.csv`; plots `modes_regen.png`, `modes_failsafe.png`.\n\n";

  // Regenerative blending.
  const auto regen = run_mode(base, "ehb-regen");
  auto no_regen_options = base;
  no_regen_options.modes.regen.peak_wheel_torque = 0;
  const auto friction_only = run_mode(no_regen_options, "ehb-regen");
  write_mode_csv(dir / "ehb-regen.csv", regen);
  const auto& rm = regen.result.metrics;
  const double kinetic = 0.5 * mp.vehicle.mass * mp.initial_speed * mp.initial_speed;
  md << "**Regenerative braking / brake-by-wire** (`ehctl sim ehb-regen`): from "
     << fmt(mp.initial_speed * 3.6, "%.0f") << " km/h the driver holds 60 mm of pedal until the "
     << "car stops; the machine takes what its limit allows (" << fmt(mp.regen.max_power * 1e-3, "%.0f")
     << " kW, " << fmt(mp.regen.peak_wheel_torque, "%.0f") << " N·m at the wheels, faded out below "
     << fmt(mp.regen.full_speed * 3.6, "%.0f") << " km/h), the EHB supplies the rest as friction "
        "pressure while the pedal simulator gives the feel.\n\n"
     << "| figure | blended | friction brakes only |\n|---|---|---|\n"
     << "| deceleration RMSE (demand − vehicle) [m/s²] | " << fmt(figure(rm, "decel_rmse_mps2"), "%.4f")
     << " | " << fmt(figure(friction_only.result.metrics, "decel_rmse_mps2"), "%.4f") << " |\n"
     << "| energy recovered at the wheels [kJ] | " << fmt(figure(rm, "regen_energy_j") * 1e-3, "%.1f")
     << " | " << fmt(figure(friction_only.result.metrics, "regen_energy_j") * 1e-3, "%.1f") << " |\n"
     << "| energy into the friction brakes [kJ] | "
     << fmt(figure(rm, "friction_energy_j") * 1e-3, "%.1f") << " | "
     << fmt(figure(friction_only.result.metrics, "friction_energy_j") * 1e-3, "%.1f") << " |\n"
     << "| share of the kinetic energy (" << fmt(kinetic * 1e-3, "%.0f") << " kJ) recovered | "
     << fmt(100 * figure(rm, "regen_energy_j") / kinetic, "%.1f %%") << " | "
     << fmt(100 * figure(friction_only.result.metrics, "regen_energy_j") / kinetic, "%.1f %%")
     << " |\n"
     << "| pedal feel: RMS deviation from the simulator's curve [N at the pad] | "
     << fmt(figure(rm, "pedal_feel_error_n"), "%.2f") << " | "
     << fmt(figure(friction_only.result.metrics, "pedal_feel_error_n"), "%.2f") << " |\n"
     << "| friction pressure tracking RMSE [MPa] | " << fmt(rm.rmse_mpa, "%.4f") << " | "
     << fmt(friction_only.result.metrics.rmse_mpa, "%.4f") << " |\n\n"
     << "Energies are at the wheels, before the machine's and battery's losses. The pedal-feel "
        "deviation includes the simulator's damping (its curve is the springs' alone).\n\n";

  // Booster.
  md << "**Brake booster** (`ehctl sim ehb-boost`, `--set scenario.boost_ratio=R`): a "
        "pedal-force profile (150 N, then 250 N at the pad); the achieved ratio p_m·A_m / "
        "F_rod over the two holds.\n\n"
     << "| booster ratio | mean \\|achieved − set\\| / set | max p_m [MPa] |\n|---|---|---|\n";
  for (double ratio : {2.0, 4.0, 6.0}) {
    auto o = base;
    o.modes.boost_ratio = ratio;
    const auto b = run_mode(o, "ehb-boost");
    if (ratio == mp.boost_ratio) write_mode_csv(dir / "ehb-boost.csv", b);
    double p_max = 0;
    for (double p : b.result.trace.p_m_pa) p_max = std::fmax(p_max, p);
    md << "| " << fmt(ratio, "%.0f") << " | " << fmt(figure(b.result.metrics, "boost_ratio_error_pct"), "%.2f %%")
       << " | " << fmt(p_max * 1e-6, "%.2f") << " |\n";
  }

  // Fail-safe.
  md << "\n**Fail-safe** (`ehctl sim ehb-failsafe --set scenario.fault=F`): the controller fails "
        "at "
     << fmt(mp.fault_time, "%.1f") << " s mid-pedal; the supervisor "
        "(`plant/ehb_failsafe.hpp`) opens the NO valve, closes the NC valve and unpowers the "
        "motor after 5 unhealthy ticks; the driver brakes on and releases by "
     << fmt(sim::ehb_failsafe_release_time(), "%.1f")
     << " s. Acceptance: backup within 5 ticks, p_m within 5 % of the backup relation at the "
        "driver's push-rod force while braking, < 0.05 MPa 300 ms after the release. The HIL "
        "runs the same (`ehctl hil --scenario ehb-failsafe`; realtime with the controller "
        "killed by SIGKILL in bridge/python/tests/test_hil_failsafe.py).\n\n"
     << "| fault | ticks to backup | max deviation from the backup relation | residual p_m "
        "after release [MPa] |\n|---|---|---|---|\n";
  for (auto fault : {sim::EhbControllerFault::kSilent, sim::EhbControllerFault::kFaultFlag,
                     sim::EhbControllerFault::kNonFinite}) {
    auto o = base;
    o.modes.fault = fault;
    const auto f = run_mode(o, "ehb-failsafe");
    if (fault == sim::EhbControllerFault::kSilent) write_mode_csv(dir / "ehb-failsafe.csv", f);
    const auto& m = f.result.metrics;
    md << "| " << sim::kEhbControllerFaultNames[static_cast<int>(fault)] << " | "
       << fmt(figure(m, "ticks_to_backup"), "%.0f") << " | "
       << fmt(figure(m, "backup_pressure_error_pct"), "%.2f %%") << " | "
       << fmt(figure(m, "residual_pressure_mpa"), "%.4f") << " |\n";
  }
  md << "\n";
}

}  // namespace ehctl::cli
