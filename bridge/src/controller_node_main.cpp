// controller_node: the scenario's controller on float (its plant's descriptor,
// plant_descriptor.hpp) behind LCM. Runs until SIGINT/SIGTERM, then writes its
// summary. See --help.
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>

#include "csv.hpp"
#include "errors.hpp"
#include "node_main.hpp"
#include "plant_descriptor.hpp"

using namespace ehctl;
using namespace ehctl::bridge;

int main(int argc, char** argv) {
  CLI::App app{"controller_node: the scenario's controller on float, answering each sensor "
               "message with a command echoing its seq: EHB EHCTL_EHB_SENSORS -> "
               "EHCTL_EHB_COMMAND, EHS EHCTL_EHS_SENSORS -> EHCTL_EHS_COMMAND"};
  CommonNodeOptions common;
  double duration = 0;
  add_common_options(app, common);
  app.add_option("--duration", duration, "stop after this many seconds (default: until SIGINT/SIGTERM)");

  return run_node(app, argc, argv, [&]() -> int {
    scenario_choice(common);  // the combination, as `ehctl sim` checks it (exit 2)
    const PlantDescriptor& descriptor = plant_for_scenario(common.scenario);
    const MessageAuth auth = node_auth(common);
    install_stop_handlers();
    const nlohmann::json rt = apply_rt(common, "controller");  // before LCM's threads exist
    Lcm lcm(common.lcm_url);
    const std::unique_ptr<ControllerLoop> controller =
        descriptor.make_controller(lcm, common, auth);
    ControllerLoop& node = *controller;
    const std::int64_t heartbeat_ns = 100000000;
    const std::int64_t end_ns =
        duration > 0 ? monotonic_ns() + static_cast<std::int64_t>(duration * 1e9) : INT64_MAX;
    std::int64_t next_heartbeat = monotonic_ns();
    while (!stop_requested() && monotonic_ns() < end_ns) {
      if (monotonic_ns() >= next_heartbeat) {
        node.publish_status();
        next_heartbeat = monotonic_ns() + heartbeat_ns;
      }
      if (lcm.handle_until(std::min(next_heartbeat, end_ns)) < 0)
        throw std::runtime_error("LCM receive failed");
    }
    node.publish_status();
    const auto& r = node.rejected();
    auto compute_us = node.compute_times_ns();
    for (auto& x : compute_us) x *= 1e-3;
    auto interval_us = node.sample_intervals_ns();
    for (auto& x : interval_us) x *= 1e-3;
    const nlohmann::json summary = {
        {"commands_sent", node.commands_sent()},
        {"commands_resent", node.commands_resent()},
        {"late_copies", node.late_copies()},
        {"faults", node.fault_count()},
        {"rejected_messages", r.total()},
        {"rejected", rejected_json(r)},
        {"authenticated", auth.enabled()},
        {"compute_us", percentiles_json(compute_us)},
        {"missed_samples", node.missed_samples()},
        {"sample_interval_us", percentiles_json(interval_us)},
        {"rt", rt}};
    if (!common.summary.empty()) cli::write_text_file(common.summary, summary.dump(2) + "\n");
    return cli::kExitOk;
  });
}
