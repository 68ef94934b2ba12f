#include "commands/sim_output.hpp"

#include <cmath>
#include <cstdio>

#include "csv.hpp"
#include "errors.hpp"

namespace ehctl::cli {
namespace {

// A metric's JSON value: the number, or null where `undefined_ok` says the figure does
// not exist for this run (target never reached, not applicable). Any other non-finite
// value means the run itself failed (diverged), and is never shown as a missing figure.
nlohmann::json metric(const char* key, double x, bool undefined_ok) {
  if (std::isfinite(x)) return x;
  if (std::isnan(x) && undefined_ok) return nullptr;
  throw RunError(std::string("metric ") + key + " is " + (std::isnan(x) ? "NaN" : "infinite") +
                 ": the run produced non-finite values (diverged?); check the parameters");
}

}  // namespace

nlohmann::json ehb_metrics_json(const sim::EhbMetrics& m) {
  const bool na = !m.step_figures;
  nlohmann::json j = {{"rmse_mpa", metric("rmse_mpa", m.rmse_mpa, !m.target_reached)},
          {"rmse_total_mpa", metric("rmse_total_mpa", m.rmse_total_mpa, false)},
          {"max_abs_error_mpa", metric("max_abs_error_mpa", m.max_abs_error_mpa, false)},
          {"time_to_target_s", metric("time_to_target_s", m.time_to_target_s, na || !m.target_reached)},
          {"rise_time_10_90_s", metric("rise_time_10_90_s", m.rise_time_10_90_s, na || !m.risen)},
          {"overshoot_mpa", metric("overshoot_mpa", m.overshoot_mpa, na)},
          {"steady_state_error_mpa", metric("steady_state_error_mpa", m.steady_state_error_mpa, na || !m.steady_scored)},
          {"rmse_measured_mpa", metric("rmse_measured_mpa", m.rmse_measured_mpa, !m.target_reached)},
          {"rmse_total_measured_mpa",
           metric("rmse_total_measured_mpa", m.rmse_total_measured_mpa, false)},
          {"rmse_settled_mpa", metric("rmse_settled_mpa", m.rmse_settled_mpa, na || !m.target_reached)},
          {"rmse_settled_measured_mpa",
           metric("rmse_settled_measured_mpa", m.rmse_settled_measured_mpa, na || !m.target_reached)}};
  // The mode scenarios' figures: NaN means "does not apply to this run" (never went
  // to backup, no pedal simulator), so null; an infinity is a failed run.
  for (const auto& x : m.mode) j[x.key] = metric(x.key.c_str(), x.value, true);
  return j;
}

void write_ehb_trace_csv(const std::string& path, const sim::EhbTrace& tr) {
  CsvWriter out(path, {"t_s", "pedal_stroke_m", "p_des_mpa", "p_m_mpa", "p_m_measured_mpa",
                       "p_w_mpa", "error_mpa", "motor_torque_nm", "friction_torque_nm",
                       "friction_compensation_nm", "motor_speed_rad_s", "piston_stroke_mm",
                       "fault"});
  for (std::size_t k = 0; k < tr.t_s.size(); ++k) {
    out.row({tr.t_s[k], tr.pedal_stroke_m[k], tr.p_des_pa[k] * 1e-6, tr.p_m_pa[k] * 1e-6,
             tr.p_m_measured_pa[k] * 1e-6, tr.p_w_pa[k] * 1e-6,
             (tr.p_m_pa[k] - tr.p_des_pa[k]) * 1e-6, tr.motor_torque_nm[k],
             tr.friction_torque_nm[k], tr.friction_compensation_nm[k], tr.motor_speed_rad_s[k],
             tr.piston_stroke_m[k] * 1e3, double(tr.fault[k])});
  }
  out.close();
}

nlohmann::json ehs_metrics_json(const sim::EhsMetrics& m) {
  return {{"rmse_n", metric("rmse_n", m.rmse_n, false)},
          {"error_at_max_force_n",
           metric("error_at_max_force_n", m.error_at_max_force_n, !m.max_force_reached)},
          {"max_abs_error_n", metric("max_abs_error_n", m.max_abs_error_n, false)}};
}

void write_ehs_trace_csv(const std::string& path, const sim::EhsTrace& tr) {
  CsvWriter out(path, {"t_s", "force_command_n", "load_cell_n", "error_n", "pressure_force_n",
                       "spring_force_n", "friction_n", "friction_estimate_n", "valve_command",
                       "spool", "position_mm", "velocity_mm_s", "velocity_estimate_mm_s",
                       "p1_mpa", "p2_mpa", "supply_mpa", "fault"});
  for (std::size_t k = 0; k < tr.t_s.size(); ++k) {
    out.row({tr.t_s[k], tr.force_command_n[k], tr.load_cell_n[k],
             tr.force_command_n[k] - tr.load_cell_n[k], tr.pressure_force_n[k],
             tr.spring_force_n[k], tr.friction_n[k], tr.friction_estimate_n[k],
             tr.valve_command[k], tr.spool[k], tr.position_m[k] * 1e3, tr.velocity_m_s[k] * 1e3,
             tr.velocity_estimate_m_s[k] * 1e3, tr.p1_pa[k] * 1e-6, tr.p2_pa[k] * 1e-6,
             tr.supply_pa[k] * 1e-6, double(tr.fault[k])});
  }
  out.close();
}

nlohmann::json dcm_metrics_json(const sim::DcmMetrics& m) {
  const bool na = !m.step_figures;
  return {{"rmse_rad", metric("rmse_rad", m.rmse_rad, na || !m.target_reached)},
          {"rmse_total_rad", metric("rmse_total_rad", m.rmse_total_rad, false)},
          {"max_abs_error_rad", metric("max_abs_error_rad", m.max_abs_error_rad, false)},
          {"time_to_target_s", metric("time_to_target_s", m.time_to_target_s, !m.target_reached)},
          {"rise_time_10_90_s", metric("rise_time_10_90_s", m.rise_time_10_90_s, !m.risen)},
          {"overshoot_rad", metric("overshoot_rad", m.overshoot_rad, na)},
          {"steady_state_error_rad",
           metric("steady_state_error_rad", m.steady_state_error_rad, na || !m.steady_scored)}};
}

void write_dcm_trace_csv(const std::string& path, const sim::DcmTrace& tr) {
  CsvWriter out(path, {"t_s", "position_reference_rad", "position_rad", "position_measured_rad",
                       "error_rad", "velocity_rad_s", "velocity_estimate_rad_s",
                       "velocity_reference_rad_s", "current_a", "current_measured_a", "voltage_v",
                       "friction_torque_nm", "friction_compensation_nm", "fault"});
  for (std::size_t k = 0; k < tr.t_s.size(); ++k) {
    out.row({tr.t_s[k], tr.position_reference_rad[k], tr.position_rad[k],
             tr.position_measured_rad[k], tr.position_rad[k] - tr.position_reference_rad[k],
             tr.velocity_rad_s[k], tr.velocity_estimate_rad_s[k], tr.velocity_reference_rad_s[k],
             tr.current_a[k], tr.current_measured_a[k], tr.voltage_v[k], tr.friction_torque_nm[k],
             tr.friction_compensation_nm[k], double(tr.fault[k])});
  }
  out.close();
}

void print_metrics(std::ostream& out, const nlohmann::json& summary) {
  for (const char* key : {"scenario", "controller", "friction_comp", "scalar", "seed"}) {
    if (!summary.contains(key)) continue;
    const auto& v = summary[key];
    out << key << ' ' << (v.is_string() ? v.get<std::string>() : v.dump()) << '\n';
  }
  for (const auto& [key, value] : summary["metrics"].items()) {
    char text[64];
    if (value.is_null())
      std::snprintf(text, sizeof text, "n/a");
    else
      std::snprintf(text, sizeof text, "%.6g", value.get<double>());
    out << key << ' ' << text << '\n';
  }
}

}  // namespace ehctl::cli
