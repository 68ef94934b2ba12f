#include "commands/sim_output.hpp"

#include <cmath>
#include <cstdio>

#include "csv.hpp"

namespace ehctl::cli {

nlohmann::json ehb_metrics_json(const sim::EhbMetrics& m) {
  auto value = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
  return {{"rmse_mpa", value(m.rmse_mpa)},
          {"rmse_total_mpa", value(m.rmse_total_mpa)},
          {"max_abs_error_mpa", value(m.max_abs_error_mpa)},
          {"time_to_target_s", value(m.time_to_target_s)},
          {"rise_time_10_90_s", value(m.rise_time_10_90_s)},
          {"overshoot_mpa", value(m.overshoot_mpa)},
          {"steady_state_error_mpa", value(m.steady_state_error_mpa)}};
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
  auto value = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
  return {{"rmse_n", value(m.rmse_n)},
          {"error_at_max_force_n", value(m.error_at_max_force_n)},
          {"max_abs_error_n", value(m.max_abs_error_n)}};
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
