// ehctl sim SCENARIO [--params F] [--set K=V]... [--seed N | --seeds A-B] [--scalar double|float]
//   [--friction-comp on|off] [--controller smc|pid|fuzzy|cascade] [--compensator FILE]
//   [--csv OUT.csv] [--json OUT.json]
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "commands/commands.hpp"
#include "commands/ehs_compensator.hpp"
#include "commands/sim_output.hpp"
#include "csv.hpp"
#include "errors.hpp"
#include "parameters.hpp"
#include "scenario_choice.hpp"
#include "sim/ehb_rig_identification.hpp"
#include "sim/seed_statistics.hpp"

namespace ehctl::cli {
namespace {

struct SimOptions {
  std::string scenario;
  ParamOptions params;
  std::uint64_t seed = 1;
  std::string scalar = "double";
  std::string friction_comp;  // empty: the scenario's default (EHB on, EHS steady, DCM on)
  std::string controller;     // empty: the scenario's default (EHB smc, EHS pid, DCM cascade)
  std::string seeds;        // "A-B": the metrics as mean ± standard error over the seeds
  std::string compensator;  // identify rig ehb|ehs output; empty: identify first (cached)
  std::string csv;
  std::string json;
};

sim::Scalar scalar_of(const SimOptions& o) {
  return o.scalar == "float" ? sim::Scalar::kFloat : sim::Scalar::kDouble;
}

// EHB: --friction-comp on|off, --controller smc|pid|fuzzy; EHS (paper B):
// --friction-comp none|steady|dynamic (off = none), --controller pid|fuzzy|smc.
// The EHB compensator a run used, and where it came from.
nlohmann::json compensator_json(const sim::EhbScenarioOptions& options) {
  const auto c = sim::ehb_compensator(options);
  auto branch = [](const friction::FourLineBranch<double>& b) {
    return nlohmann::json{{"f_zero", b.f_zero}, {"v_min", b.v_min}, {"f_min", b.f_min},
                          {"v_max", b.v_max}, {"f_max", b.f_max}};
  };
  return {{"source", sim::ehb_compensator_source(options)},
          {"positive", branch(c.positive)},
          {"negative", branch(c.negative)}};
}

// One seed's metrics as `ehctl sim --json` writes them.
nlohmann::json seed_metrics(std::uint64_t seed, const sim::EhbScenarioOptions* ehb_base,
                            const sim::EhsScenarioOptions* ehs_base,
                            const sim::DcmScenarioOptions* dcm_base) {
  if (dcm_base) {
    auto options = *dcm_base;
    options.seed = seed;
    return dcm_metrics_json(sim::run_dcm_scenario(options).metrics);
  }
  if (ehs_base) {
    auto options = *ehs_base;
    options.seed = seed;
    return ehs_metrics_json(sim::run_ehs_scenario(options).metrics);
  }
  auto options = *ehb_base;
  options.seed = seed;
  return ehb_metrics_json(sim::run_ehb_scenario(options).metrics);
}

// {key: {"mean", "se", "n"}} over the seeds' metrics; a figure undefined (null) in some
// seeds is averaged over the others and "undefined" counts them.
nlohmann::json seed_table(const std::vector<nlohmann::json>& runs) {
  nlohmann::json table = nlohmann::json::object();
  for (const auto& [key, first] : runs.front().items()) {
    std::vector<double> values;
    std::size_t undefined = 0;
    for (const auto& r : runs) {
      if (r[key].is_null())
        ++undefined;
      else
        values.push_back(r[key].get<double>());
    }
    nlohmann::json entry;
    if (values.empty()) {
      entry = {{"mean", nullptr}, {"se", nullptr}, {"n", 0}};
    } else {
      const sim::SeedStatistic st = sim::seed_statistic(values);
      entry = {{"mean", st.mean}, {"se", st.std_error}, {"n", st.count}};
    }
    if (undefined) entry["undefined"] = undefined;
    table[key] = entry;
  }
  return table;
}

// EHB: --friction-comp on|off, --controller smc|pid|fuzzy; EHS (paper B):
// --friction-comp none|steady|dynamic (off = none), --controller pid|fuzzy|smc.
void run_sim(const SimOptions& o) {
  const ScenarioChoice choice = resolve_scenario_choice(o.scenario, o.controller, o.friction_comp);
  check_outputs({{"--csv", o.csv}, {"--json", o.json}});
  // Usage errors before any work (the compensator may be identified first: seconds).
  std::optional<sim::SeedRange> seed_range;
  if (!o.seeds.empty()) {
    if (!o.csv.empty()) throw InputError("--csv: one trace per run; not with --seeds");
    seed_range = sim::parse_seed_range(o.seeds);
  }
  nlohmann::json summary = {{"scenario", o.scenario},
                            {"seed", o.seed},
                            {"scalar", o.scalar},
                            {"controller", choice.controller},
                            {"friction_comp", choice.friction_comp}};
  // The compensator is resolved once (identified first if no file is given), before
  // any seed runs.
  std::optional<sim::EhbScenarioOptions> ehb;
  std::optional<sim::EhsScenarioOptions> ehs;
  std::optional<sim::DcmScenarioOptions> dcm;
  if (choice.plant == "dcm") {
    if (!o.compensator.empty())
      throw InputError("--compensator: the DC-motor scenarios compensate with the "
                       "controller.compensator parameters");
    dcm = dcm_scenario_options(choice, o.params, o.seed, scalar_of(o));
  } else if (choice.plant == "ehb") {
    ehb = ehb_scenario_options(choice, o.params, o.seed, scalar_of(o), o.compensator);
    summary["compensator"] = compensator_json(*ehb);  // identifies first if needed
  } else {
    ehs = ehs_scenario_options(choice, o.params, o.seed, scalar_of(o));
    const std::string source = use_rig_ehs_compensator(*ehs, o.params, o.compensator);
    nlohmann::json comp = {{"source", source}};
    for (const auto& [name, b] : {std::pair{"positive", &ehs->controller.compensator.positive},
                                  std::pair{"negative", &ehs->controller.compensator.negative}})
      comp[name] = {{"f_c", b->f_c},       {"f_s", b->f_s},       {"v_s", b->v_s},
                    {"sigma0", b->sigma0}, {"sigma1", b->sigma1}, {"sigma2", b->sigma2}};
    summary["compensator"] = comp;
  }
  if (seed_range) {
    const sim::SeedRange range = *seed_range;
    const auto runs = sim::run_seeds<nlohmann::json>(
        range, [&](std::uint64_t seed) {
          return seed_metrics(seed, ehb ? &*ehb : nullptr, ehs ? &*ehs : nullptr,
                              dcm ? &*dcm : nullptr);
        });
    summary.erase("seed");
    summary["seeds"] = {{"first", range.first}, {"last", range.last}, {"count", range.count()}};
    summary["metrics"] = seed_table(runs);
    if (!o.json.empty()) write_text_file(o.json, summary.dump(2) + "\n");
    for (const char* key : {"scenario", "controller", "friction_comp", "scalar"})
      std::cout << key << ' ' << summary[key].get<std::string>() << '\n';
    std::cout << "seeds " << range.first << "-" << range.last << '\n';
    for (const auto& [key, e] : summary["metrics"].items()) {
      char text[96];
      if (e["mean"].is_null())
        std::snprintf(text, sizeof text, "n/a");
      else
        std::snprintf(text, sizeof text, "%.6g ± %.2g (n=%zu)", e["mean"].get<double>(),
                      e["se"].get<double>(), e["n"].get<std::size_t>());
      std::cout << key << ' ' << text << '\n';
    }
    return;
  }
  if (dcm) {
    const sim::DcmRunResult result = sim::run_dcm_scenario(*dcm);
    if (!o.csv.empty()) write_dcm_trace_csv(o.csv, result.trace);
    summary["metrics"] = dcm_metrics_json(result.metrics);
  } else if (ehs) {
    const sim::EhsRunResult result = sim::run_ehs_scenario(*ehs);
    // The trace first: when a metric is not finite (exit 1) it shows what happened.
    if (!o.csv.empty()) write_ehs_trace_csv(o.csv, result.trace);
    summary["metrics"] = ehs_metrics_json(result.metrics);
  } else {
    const sim::EhbRunResult result = sim::run_ehb_scenario(*ehb);
    if (!o.csv.empty()) write_ehb_trace_csv(o.csv, result.trace);
    summary["metrics"] = ehb_metrics_json(result.metrics);
  }
  if (!o.json.empty()) write_text_file(o.json, summary.dump(2) + "\n");
  print_metrics(std::cout, summary);
}

}  // namespace

void register_sim_command(CLI::App& app) {
  auto options = std::make_shared<SimOptions>();
  CLI::App* command = app.add_subcommand("sim", "Run an offline closed-loop scenario");
  command
      ->add_option("scenario", options->scenario,
                   "ehb-rect: 0 -> 10 MPa request at 0.1 s held 1 s (1.5 s run)\n"
                   "ehb-step: 1 MPa pre-fill, then 1 MPa steps 1->5->1 MPa every 0.5 s (5 s)\n"
                   "ehb-pedal: paper A Fig. 18 driver test, pedal ramps with reversals (4.5 s)\n"
                   "ehb-can-aeb: emergency-braking requests 3 MPa at 0.2 s, 9 MPa at 0.5 s, "
                   "released at 1.3 s (1.8 s); over CAN with `ehctl hil --can`\n"
                   "ehb-boost: booster mode, pedal force 150 then 250 N, scenario.boost_ratio (3.5 s)\n"
                   "ehb-regen: brake-by-wire blended with regeneration, 72 km/h to a stop (8 s)\n"
                   "ehb-failsafe: the controller fails mid-pedal (scenario.fault), backup, "
                   "release (2.6 s)\n"
                   "ehs-sine: paper B force command 300-3000 N sine, period 6 s (12 s)\n"
                   "ehs-square: paper B 300/3000 N square wave, period 6 s, starts low (12 s)\n"
                   "dcm-step: DC-motor servo, quarter-turn angle steps 0 -> 90 -> 180 -> 90 -> 0 "
                   "deg every 0.5 s from 0.1 s (2.5 s)")
      ->required()
      ->type_name("SCENARIO");
  add_param_options(*command, options->params);
  add_seed_option(*command, options->seed);
  command->add_option("--seeds", options->seeds,
                      "run every seed of A-B (in parallel, $EHCTL_JOBS threads) and report each "
                      "metric as mean, standard error and count over them")
      ->type_name("A-B")
      ->excludes("--seed");
  command->add_option("--compensator", options->compensator,
                      "the friction compensator, a file of `ehctl identify rig ehb|ehs --out` "
                      "(EHB four lines, EHS LuGre); default: that identification run first on "
                      "this plant, cached in $EHCTL_CACHE_DIR, else $XDG_CACHE_HOME/ehctl or "
                      "~/.cache/ehctl; never the plant's true friction")
      ->type_name("FILE");
  command->add_option("--scalar", options->scalar, "controller scalar, as on the DSP: double|float")
      ->check(CLI::IsMember({"double", "float"}));
  command->add_option("--friction-comp", options->friction_comp,
                      "friction compensation: EHB on|off (default on); EHS none|steady|dynamic "
                      "(off = none; default steady); DCM on|off (default on)");
  command->add_option("--controller", options->controller,
                      "EHB smc (paper A, default) | pid | fuzzy (paper B's, on the EHB); EHS pid "
                      "(default) | fuzzy (paper B) | smc; DCM cascade (default)");
  command->add_option("--csv", options->csv, "write the 1 kHz trace here")->type_name("OUT.csv");
  command->add_option("--json", options->json, "write the summary here")->type_name("OUT.json");
  command->footer(
      "Parameters: `ehctl params ehb` prints every key (plant.*, sensors.*, controller.*);\n"
      "--set plant.friction.scale=2 doubles the plant's true friction, the compensator stays\n"
      "nominal. Metrics (MPa, s): rmse_mpa is the RMS error over the settled part of each\n"
      "hold (ehb-rect, ehb-step: from time_to_target after each step to the next step) or\n"
      "over the whole run (ehb-pedal); rmse_total_mpa includes the transients;\n"
      "time_to_target_s is the worst step's first entry into 2 % of the step size;\n"
      "steady_state_error_mpa is the mean |error| over the last 20 % of the worst hold.\n"
      "The error is judged at each 1 ms sampling instant: true p_m minus p_des.\n"
      "EHS (`ehctl params ehs`): rmse_n and max_abs_error_n over the run, error_at_max_force_n\n"
      "(sine: mean |error| within 50 ms of each maximum; square: last 10 % of each high\n"
      "plateau), all of F_cmd minus the LOAD-CELL force; the controllers feed back (p1-p2)*A.\n"
      "DCM (`ehctl params dcm`): the step figures of ehb-step in rad (rmse_rad settled,\n"
      "rmse_total_rad, max_abs_error_rad, time_to_target_s, rise_time_10_90_s, overshoot_rad,\n"
      "steady_state_error_rad) of the TRUE shaft angle minus the reference.");
  command->callback([options] { run_sim(*options); });
}

}  // namespace ehctl::cli
