// controller_node: EhbPressureController<float> (ehb-* scenarios) or
// EhsForceController<float> (ehs-*) behind LCM (DESIGN §4). Runs until
// SIGINT/SIGTERM, then writes its summary. See --help.
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>

#include "controller_node.hpp"
#include "ehs_controller_node.hpp"
#include "csv.hpp"
#include "errors.hpp"
#include "node_main.hpp"

using namespace ehctl;
using namespace ehctl::bridge;

int main(int argc, char** argv) {
  CLI::App app{"controller_node: the ECU's EHB pressure controller on float (answers each "
               "EHCTL_SENSORS message with an EHCTL_COMMAND echoing its seq), or with an ehs-* "
               "scenario the EHS force controller on float (EHCTL_EHS_SENSORS -> "
               "EHCTL_EHS_COMMAND)"};
  CommonNodeOptions common;
  double duration = 0;
  add_common_options(app, common);
  app.add_option("--duration", duration, "stop after this many seconds (default: until SIGINT/SIGTERM)");

  return run_node(app, argc, argv, [&]() -> int {
    const bool ehs = scenario_choice(common).ehs;
    // Parameters checked (exit 2) before anything starts.
    const auto ehb_options = ehs ? sim::EhbScenarioOptions{} : scenario_options(common);
    const auto ehs_options = ehs ? ehs_scenario_options(common) : sim::EhsScenarioOptions{};
    install_stop_handlers();
    const nlohmann::json rt = apply_rt(common, "controller");  // before LCM's threads exist
    Lcm lcm(common.lcm_url);
    std::unique_ptr<ControllerLoop> controller;
    if (ehs)
      controller = std::make_unique<EhsControllerNode>(lcm, ehs_options);
    else
      controller = std::make_unique<ControllerNode>(lcm, ehb_options);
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
        {"faults", node.fault_count()},
        {"rejected_messages", r.total()},
        {"rejected", {{"garbage", r.garbage}, {"duplicate", r.duplicate},
                      {"out_of_order", r.stale + r.out_of_order}}},
        {"compute_us", percentiles_json(compute_us)},
        {"missed_samples", node.missed_samples()},
        {"sample_interval_us", percentiles_json(interval_us)},
        {"rt", rt}};
    if (!common.summary.empty()) cli::write_text_file(common.summary, summary.dump(2) + "\n");
    return cli::kExitOk;
  });
}
