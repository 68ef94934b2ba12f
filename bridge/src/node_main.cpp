#include "node_main.hpp"

#include "commands/ehs_compensator.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <iostream>
#include <numeric>

#include "controller_loop.hpp"
#include "errors.hpp"
#include "plant_descriptor.hpp"

namespace ehctl::bridge {

void add_common_options(CLI::App& app, CommonNodeOptions& o) {
  std::string help;
  for (const PlantDescriptor* p : plant_descriptors()) {
    help += help.empty() ? "" : "; ";
    for (const auto& s : p->scenarios()) help += s + " ";
    help += std::string("(") + p->description + ")";
  }
  app.add_option("--scenario", o.scenario, help + "; default ehb-pedal")
      ->check(CLI::IsMember(all_scenarios()));
  cli::add_seed_option(app, o.seed);
  cli::add_param_options(app, o.params);
  app.add_option("--lcm-url", o.lcm_url,
                 "LCM provider URL (default udpm://239.255.76.67:7667?ttl=0; memq:// in-process)");
  app.add_flag("--rt", o.rt, "ask for SCHED_FIFO and mlockall (says when refused)");
  app.add_option("--rt-priority", o.rt_priority, "SCHED_FIFO priority with --rt (default 80)");
  app.add_option("--cpu", o.cpu, "with --rt: pin the node (and LCM's receive thread) to this CPU");
  app.add_option("--controller", o.controller,
                 "as `ehctl sim`: EHB smc (default) | pid | fuzzy; EHS pid (default) | fuzzy | "
                 "smc; DCM cascade (default)");
  app.add_option("--friction-comp", o.friction_comp,
                 "as `ehctl sim`: EHB on (default) | off; EHS none | steady (default) | dynamic "
                 "(off = none); DCM on (default) | off");
  app.add_option("--summary", o.summary, "write the node's summary JSON here")->type_name("OUT.json");
  app.add_option("--key-file", o.key_file,
                 "the run's 32-byte MAC key (mode 0600; `ehctl hil` makes one per run): every "
                 "message is signed, and one failing its MAC or freshness is dropped")
      ->type_name("FILE");
  app.add_flag("--no-auth", o.no_auth, "sign and check nothing (an unauthenticated bus)");
  app.add_option("--compensator", o.compensator,
                 "the friction compensator (a file of `ehctl identify rig ehb|ehs --out`); "
                 "default: identified on the simulated rig first, cached")
      ->type_name("FILE");
}

MessageAuth node_auth(const CommonNodeOptions& o) {
  if (o.no_auth) {
    if (!o.key_file.empty()) throw cli::InputError("--key-file and --no-auth exclude each other");
    return MessageAuth{};
  }
  if (o.key_file.empty())
    throw cli::InputError("needs --key-file FILE (the run's MAC key; `ehctl hil` makes one) or "
                          "--no-auth");
  return MessageAuth(read_key_file(o.key_file));
}

nlohmann::json can_counts_json(const CanCounts& c) {
  return {{"frames", c.frames}, {"used", c.used}, {"garbage", c.garbage}, {"unknown_id", c.unknown_id},
          {"initial", c.initial}, {"wrong_crc", c.wrong_crc}, {"wrong_counter", c.wrong_counter},
          {"wrong_length", c.wrong_length}, {"out_of_range", c.out_of_range},
          {"unsupported", c.unsupported}, {"timeouts", c.timeouts}, {"status_sent", c.status_sent}};
}

nlohmann::json rejected_json(const RejectCounts& r) {
  return {{"garbage", r.garbage},   {"unauthenticated", r.unauthenticated},
          {"replayed", r.replayed}, {"stale", r.stale},
          {"duplicate", r.duplicate}, {"out_of_order", r.out_of_order},
          {"invalid", r.invalid}};
}

cli::ScenarioChoice scenario_choice(const CommonNodeOptions& o) {
  return cli::resolve_scenario_choice(o.scenario, o.controller, o.friction_comp);
}

sim::EhbScenarioOptions scenario_options(const CommonNodeOptions& o) {
  return cli::ehb_scenario_options(scenario_choice(o), o.params, o.seed, sim::Scalar::kFloat,
                                   o.compensator);
}

sim::EhsScenarioOptions ehs_scenario_options(const CommonNodeOptions& o) {
  auto options = cli::ehs_scenario_options(scenario_choice(o), o.params, o.seed, sim::Scalar::kFloat);
  cli::use_rig_ehs_compensator(options, o.params, o.compensator);
  return options;
}

sim::DcmScenarioOptions dcm_scenario_options(const CommonNodeOptions& o) {
  if (!o.compensator.empty())
    throw cli::InputError("--compensator: the DC-motor scenarios compensate with the "
                          "controller.compensator parameters");
  return cli::dcm_scenario_options(scenario_choice(o), o.params, o.seed, sim::Scalar::kFloat);
}

nlohmann::json apply_rt(const CommonNodeOptions& o, const char* node) {
  if (!o.rt) return {{"requested", false}};
  const RtResult r = request_realtime(o.rt_priority, o.cpu);
  std::fprintf(stderr, "[%s] --rt: %s\n", node, r.message.c_str());
  return {{"requested", true}, {"sched_fifo", r.sched_fifo}, {"mlockall", r.mlockall},
          {"cpu", r.cpu}, {"message", r.message}};
}

nlohmann::json percentiles_json(std::vector<double>& s) {
  if (s.empty()) return {{"p50", nullptr}, {"p99", nullptr}, {"p999", nullptr}, {"max", nullptr},
                         {"mean", nullptr}, {"count", 0}};
  const double mean = std::accumulate(s.begin(), s.end(), 0.0) / double(s.size());
  return {{"p50", percentile(s, 50)},   {"p99", percentile(s, 99)},
          {"p999", percentile(s, 99.9)}, {"max", percentile(s, 100)},
          {"mean", mean},               {"count", s.size()}};
}

nlohmann::json serve_samples(LcmInterface& lcm, ControllerLoop& node, const MessageAuth& auth,
                             double duration_s, const nlohmann::json& rt) {
  const std::int64_t heartbeat_ns = 100000000;
  const std::int64_t end_ns =
      duration_s > 0 ? monotonic_ns() + static_cast<std::int64_t>(duration_s * 1e9) : INT64_MAX;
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
  auto delivery_us = node.sample_deliveries_ns();
  for (auto& x : delivery_us) x *= 1e-3;
  return {{"commands_sent", node.commands_sent()},
          {"commands_resent", node.commands_resent()},
          {"late_copies", node.late_copies()},
          {"faults", node.fault_count()},
          {"rejected_messages", r.total()},
          {"rejected", rejected_json(r)},
          {"authenticated", auth.enabled()},
          {"compute_us", percentiles_json(compute_us)},
          {"missed_samples", node.missed_samples()},
          {"sample_interval_us", percentiles_json(interval_us)},
          {"sample_delivery_us", percentiles_json(delivery_us)},
          {"rt", rt}};
}

int run_node(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? cli::kExitOk : cli::kExitBadInput;
  }
  try {
    return body();
  } catch (const cli::InputError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return cli::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return cli::kExitRunFailure;
  }
}

}  // namespace ehctl::bridge
