#pragma once
/// @file
/// What both node executables share: the parameter options of `ehctl sim`, the
/// realtime request, the MAC key, the summary file, and the exit statuses of `ehctl`
/// (0 ok, 2 bad usage or input, 1 failure while running).
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "can_endpoint.hpp"
#include "message_auth.hpp"
#include "message_gate.hpp"
#include "parameters.hpp"
#include "rt_util.hpp"
#include "scenario_choice.hpp"

namespace CLI {
class App;
}

namespace ehctl::bridge {

struct CommonNodeOptions {
  std::string scenario = "ehb-pedal";
  std::uint64_t seed = 1;
  cli::ParamOptions params;
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";
  bool rt = false;
  int rt_priority = 80;
  int cpu = -1;         ///< --cpu: pin to this CPU with --rt
  std::string summary;  ///< write the node's summary JSON here
  std::string controller;     ///< as `ehctl sim` (empty: the scenario's default)
  std::string friction_comp;  ///< as `ehctl sim` (empty: the scenario's default)
  std::string key_file;       ///< the run's MAC key (message_auth.hpp)
  bool no_auth = false;       ///< --no-auth: sign and check nothing
  std::string compensator;    ///< EHB: the four lines (`ehctl hil` always passes them)
};

void add_common_options(CLI::App& app, CommonNodeOptions& options);
/// The scenario, controller and friction compensation checked and resolved as
/// `ehctl sim` does (InputError).
cli::ScenarioChoice scenario_choice(const CommonNodeOptions& options);
/// The `ehb` parameter set with --params/--set applied, scenario and seed set.
sim::EhbScenarioOptions scenario_options(const CommonNodeOptions& options);
/// The same for an EHS scenario (the `ehs` parameter set).
sim::EhsScenarioOptions ehs_scenario_options(const CommonNodeOptions& options);
/// The same for a DC-motor servo scenario (the `dcm` parameter set).
sim::DcmScenarioOptions dcm_scenario_options(const CommonNodeOptions& options);
/// The run's key from --key-file; disabled with --no-auth; InputError without either.
MessageAuth node_auth(const CommonNodeOptions& options);
/// The CAN endpoint's counts, for the controller node's summary.
nlohmann::json can_counts_json(const CanCounts& counts);
/// The reject counts by category, for a node's summary.
nlohmann::json rejected_json(const RejectCounts& r);
/// `--rt` if asked (says on stderr what was refused), as JSON for the summary. Call it
/// before creating the Lcm: its receive thread inherits SCHED_FIFO and the CPU mask.
nlohmann::json apply_rt(const CommonNodeOptions& options, const char* node);
/// {"p50","p99","p999","max","mean"} of samples (reordered).
nlohmann::json percentiles_json(std::vector<double>& samples);
class ControllerLoop;
class LcmInterface;
/// A controller node's main loop: answers samples until SIGINT/SIGTERM or `duration_s`
/// (> 0; 0 = no limit) with a status heartbeat every 100 ms, and returns its summary
/// (commands sent and resent, late copies, faults, rejects by category, whether `auth`
/// is on, compute and sample-interval percentiles, `rt`).
nlohmann::json serve_samples(LcmInterface& lcm, ControllerLoop& node, const MessageAuth& auth,
                             double duration_s, const nlohmann::json& rt);
/// Parse and run `body`, mapping InputError → 2, anything else → 1.
int run_node(CLI::App& app, int argc, char** argv, const std::function<int()>& body);

}  // namespace ehctl::bridge
