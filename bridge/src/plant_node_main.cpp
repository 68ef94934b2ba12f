// plant_node: the plant of the scenario (its descriptor, plant_descriptor.hpp) and its
// DAQ behind LCM. See --help.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <memory>

#include "csv.hpp"
#include "errors.hpp"
#include "node_main.hpp"
#include "plant_descriptor.hpp"

using namespace ehctl;
using namespace ehctl::bridge;

int main(int argc, char** argv) {
  CLI::App app{"plant_node: the scenario's plant (double) + DAQ emulation at 1 kHz on LCM: "
               "EHB EHCTL_EHB_SENSORS -> EHCTL_EHB_COMMAND, EHS EHCTL_EHS_SENSORS -> "
               "EHCTL_EHS_COMMAND, DCM EHCTL_DCM_SENSORS -> EHCTL_DCM_COMMAND"};
  CommonNodeOptions common;
  PlantLoopOptions loop;
  std::string mode = "lockstep";
  add_common_options(app, common);
  app.add_option("--mode", mode,
                 "lockstep: wait for tick k's command before tick k+1 (deterministic, equals "
                 "`ehctl sim --scalar float`); realtime: absolute-deadline clock, a late "
                 "command is a deadline miss")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--duration", loop.duration_s,
                 "run length [s] (default: the scenario's; longer runs repeat it, metrics "
                 "cover the first pass)");
  app.add_option("--rate-hz", loop.rate_hz,
                 "wall-clock tick rate (default 1000; the model's tick stays 1 ms)")
      ->check(CLI::Range(1.0, 20000.0));
  app.add_option("--watchdog-ticks", loop.watchdog_ticks,
                 "ticks without a valid command before the fail-safe: EHB backup mode, EHS valve "
                 "centred, DCM 0 V (default 5)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--lockstep-timeout", loop.lockstep_timeout_s,
                 "lockstep: seconds to wait for a command before counting a miss (default 1)");
  app.add_option("--wait-controller", loop.wait_controller_s,
                 "seconds to wait for a controller heartbeat before tick 0 (default 10; 0: "
                 "start at once)");
  app.add_flag("--progress", loop.progress, "progress lines on stderr");
  app.add_option("--spin-us", loop.spin_us,
                 "realtime: busy-wait this long before each deadline instead of sleeping "
                 "through it (default 80; 0: sleep only)")
      ->check(CLI::Range(0.0, 900.0));

  return run_node(app, argc, argv, [&]() -> int {
    cli::check_run_duration(loop.duration_s);
    loop.mode = mode == "realtime" ? TimingMode::kRealtime : TimingMode::kLockstep;
    scenario_choice(common);  // the combination, as `ehctl sim` checks it (exit 2)
    const PlantDescriptor& descriptor = plant_for_scenario(common.scenario);
    loop.auth = node_auth(common);
    install_stop_handlers();
    const nlohmann::json rt = apply_rt(common, "plant");  // before LCM's threads exist
    Lcm lcm(common.lcm_url);
    const std::unique_ptr<PlantLoop> plant = descriptor.make_plant(lcm, common, loop);
    std::string error;
    if (!plant->run(error)) {
      std::cerr << "error: " << error << '\n';
      return cli::kExitRunFailure;
    }
    const nlohmann::json metrics = descriptor.metrics_json(*plant);
    auto stats = plant->stats();
    const auto& r = stats.rejected;
    nlohmann::json summary = {
        {"plant", descriptor.name},
        {"ticks", stats.ticks},
        {"deadline_misses", stats.deadline_misses},
        {"schedule_slips", stats.schedule_slips},
        {"slipped_ms", stats.slipped_us * 1e-3},
        {"missed_windows_ns", stats.missed_windows},
        {"run_window_ns", {stats.first_tick_ns, stats.end_ns}},
        {"rtt_us", percentiles_json(stats.rtt_us)},
        {"jitter_us", percentiles_json(stats.jitter_us)},
        {"watchdog_trips", stats.watchdog_trips},
        {"rejected_messages", r.total()},
        {"rejected", rejected_json(r)},
        {"authenticated", loop.auth.enabled()},
        {"commands_applied", stats.commands_applied},
        {"samples_resent", stats.samples_resent},
        {"extra_copies", stats.extra_copies},
        {"overruns", stats.overruns},
        {"final_mode", stats.final_mode},
        {"interrupted", stats.interrupted},
        {"scenario", common.scenario},
        {"seed", common.seed},
        {"mode", mode},
        {"rate_hz", loop.rate_hz},
        {"rt", rt},
        {"metrics", metrics}};
    if (!common.summary.empty()) cli::write_text_file(common.summary, summary.dump(2) + "\n");
    return stats.interrupted ? cli::kExitRunFailure : cli::kExitOk;
  });
}
