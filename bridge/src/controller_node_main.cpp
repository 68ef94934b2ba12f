// controller_node: the scenario's controller on float (its plant's descriptor,
// plant_descriptor.hpp) behind LCM. Runs until SIGINT/SIGTERM, then writes its
// summary. See --help.
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>

#include "can_endpoint.hpp"
#include "controller_node.hpp"
#include "csv.hpp"
#include "errors.hpp"
#include "node_main.hpp"
#include "plant_descriptor.hpp"

using namespace ehctl;
using namespace ehctl::bridge;

int main(int argc, char** argv) {
  CLI::App app{"controller_node: the scenario's controller on float, answering each sensor "
               "message with a command echoing its seq: EHB EHCTL_EHB_SENSORS -> "
               "EHCTL_EHB_COMMAND, EHS EHCTL_EHS_SENSORS -> EHCTL_EHS_COMMAND, DCM "
               "EHCTL_DCM_SENSORS -> EHCTL_DCM_COMMAND"};
  CommonNodeOptions common;
  double duration = 0;
  add_common_options(app, common);
  bool can = false;
  app.add_flag("--can", can,
               "EHB: take the pressure request from the vehicle's CAN frames on EHCTL_CAN_RX "
               "(BrakeRequest, E2E checked) instead of the scenario, send EhbStatus on "
               "EHCTL_CAN_TX (bridge/can/ehb.dbc)");
  app.add_option("--duration", duration, "stop after this many seconds (default: until SIGINT/SIGTERM)");

  return run_node(app, argc, argv, [&]() -> int {
    scenario_choice(common);  // the combination, as `ehctl sim` checks it (exit 2)
    const PlantDescriptor& descriptor = plant_for_scenario(common.scenario);
    const bool ehb = std::string(descriptor.name) == "ehb";
    if (can && !ehb) throw cli::InputError("--can: the CAN interface is the EHB's (ehb-* scenarios)");
    const MessageAuth auth = node_auth(common);
    install_stop_handlers();
    const nlohmann::json rt = apply_rt(common, "controller");  // before LCM's threads exist
    Lcm lcm(common.lcm_url);
    std::unique_ptr<CanEndpoint> can_endpoint;  // outlives the controller that uses it
    const std::unique_ptr<ControllerLoop> controller =
        descriptor.make_controller(lcm, common, auth);
    if (can) {
      can_endpoint =
          std::make_unique<CanEndpoint>(lcm, scenario_options(common).sensors.pedal_angle_span);
      static_cast<ControllerNode&>(*controller).attach_can(*can_endpoint);
    }
    nlohmann::json summary = serve_samples(lcm, *controller, auth, duration, rt);
    if (can_endpoint) summary["can"] = can_counts_json(can_endpoint->counts());
    if (!common.summary.empty()) cli::write_text_file(common.summary, summary.dump(2) + "\n");
    return cli::kExitOk;
  });
}
