#include "pil_hil.hpp"

#include <cstdio>

#include "ecu_calibration.hpp"

namespace ehctl::cli {

HilController hil_controller(const std::string& scenario, const std::string& controller,
                             const std::string& friction_comp) {
  if (controller == "pil")
    return {pil_scenario_choice(scenario, friction_comp), "pil_adapter", {"--lockstep-timeout", "10"}};
  return {resolve_scenario_choice(scenario, controller, friction_comp), "controller_node", {}};
}

void add_pil_summary(const nlohmann::json& controller_summary, nlohmann::json& summary,
                     std::ostream& out) {
  if (!controller_summary.contains("pil")) return;
  const auto& pil = controller_summary["pil"];
  summary["pil"] = pil;
  const auto& steps = pil["step_instructions"];
  auto num = [](const nlohmann::json& v) {
    char t[32];
    std::snprintf(t, sizeof t, "%.6g", v.is_number() ? v.get<double>() : 0.0);
    return std::string(t);
  };
  out << "pil " << pil["image"].get<std::string>() << " step_instructions mean "
      << num(steps["mean"]) << " p99 " << num(steps["p99"]) << " max " << num(steps["max"])
      << " stack_bytes " << pil["stack_used_bytes"].dump() << "\n";
}

}  // namespace ehctl::cli
