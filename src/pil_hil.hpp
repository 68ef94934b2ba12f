#pragma once
// `ehctl hil --controller pil`: the ECU image (examples/ecu_m4f) under QEMU takes the
// controller's place, behind bridge/'s pil_adapter; plant_node, pil_adapter and QEMU
// run as three processes. The two functions hil calls for it.
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "scenario_choice.hpp"

namespace ehctl::cli {

struct HilController {
  ScenarioChoice choice;  ///< what the plant is told (pil: the image's chain)
  std::string node;       ///< controller_node, or pil_adapter for --controller pil
  /// Extra plant_node arguments. pil: a 10 s lockstep timeout instead of 1 s, as one
  /// step through QEMU on a loaded host took up to 0.4 s (and the adapter waits 5 s).
  std::vector<std::string> plant_args;
};

/// The controller process for `--controller` (InputError as `ehctl sim`).
HilController hil_controller(const std::string& scenario, const std::string& controller,
                             const std::string& friction_comp);

/// With a PIL run: the image's figures from the adapter's summary into `summary["pil"]`
/// and one line on `out`. Nothing otherwise.
void add_pil_summary(const nlohmann::json& controller_summary, nlohmann::json& summary,
                     std::ostream& out);

}  // namespace ehctl::cli
