#include "plant_descriptor.hpp"

#include "commands/sim_output.hpp"
#include "controller_node.hpp"
#include "dcm_controller_node.hpp"
#include "dcm_plant_node.hpp"
#include "ehs_controller_node.hpp"
#include "ehs_plant_node.hpp"
#include "errors.hpp"
#include "plant_node.hpp"

namespace ehctl::bridge {
namespace {

template <typename NodeOptions>
NodeOptions with_loop(const PlantLoopOptions& loop) {
  NodeOptions o;
  static_cast<PlantLoopOptions&>(o) = loop;
  return o;
}

const PlantDescriptor kEhb{
    "ehb",
    "paper A's electro-hydraulic brake",
    &sim::ehb_scenarios,
    "smc (default) | pid | fuzzy",
    kEhbSensorsChannel,
    kEhbCommandChannel,
    kEhbPlantStatusChannel,
    "lcmt_ehb_sensors",
    "lcmt_ehb_command",
    "lcmt_ehb_plant_status",
    [](LcmInterface& lcm, const CommonNodeOptions& common, const PlantLoopOptions& loop)
        -> std::unique_ptr<PlantLoop> {
      auto o = with_loop<PlantNodeOptions>(loop);
      o.scenario = scenario_options(common);
      return std::make_unique<PlantNode>(lcm, o);
    },
    [](LcmInterface& lcm, const CommonNodeOptions& common, const MessageAuth& auth)
        -> std::unique_ptr<ControllerLoop> {
      return std::make_unique<ControllerNode>(lcm, scenario_options(common), auth);
    },
    [](const PlantLoop& p) {
      return cli::ehb_metrics_json(static_cast<const PlantNode&>(p).metrics());
    }};

const PlantDescriptor kEhs{
    "ehs",
    "paper B's valve-controlled cylinder",
    &sim::ehs_scenarios,
    "pid (default) | fuzzy | smc",
    kEhsSensorsChannel,
    kEhsCommandChannel,
    kEhsPlantStatusChannel,
    "lcmt_ehs_sensors",
    "lcmt_ehs_command",
    "lcmt_ehs_plant_status",
    [](LcmInterface& lcm, const CommonNodeOptions& common, const PlantLoopOptions& loop)
        -> std::unique_ptr<PlantLoop> {
      auto o = with_loop<EhsPlantNodeOptions>(loop);
      o.scenario = ehs_scenario_options(common);
      return std::make_unique<EhsPlantNode>(lcm, o);
    },
    [](LcmInterface& lcm, const CommonNodeOptions& common, const MessageAuth& auth)
        -> std::unique_ptr<ControllerLoop> {
      return std::make_unique<EhsControllerNode>(lcm, ehs_scenario_options(common), auth);
    },
    [](const PlantLoop& p) {
      return cli::ehs_metrics_json(static_cast<const EhsPlantNode&>(p).metrics());
    }};

const PlantDescriptor kDcm{
    "dcm",
    "the DC-motor position servo",
    &sim::dcm_scenarios,
    "cascade (default)",
    kDcmSensorsChannel,
    kDcmCommandChannel,
    kDcmPlantStatusChannel,
    "lcmt_dcm_sensors",
    "lcmt_dcm_command",
    "lcmt_dcm_plant_status",
    [](LcmInterface& lcm, const CommonNodeOptions& common, const PlantLoopOptions& loop)
        -> std::unique_ptr<PlantLoop> {
      auto o = with_loop<DcmPlantNodeOptions>(loop);
      o.scenario = dcm_scenario_options(common);
      return std::make_unique<DcmPlantNode>(lcm, o);
    },
    [](LcmInterface& lcm, const CommonNodeOptions& common, const MessageAuth& auth)
        -> std::unique_ptr<ControllerLoop> {
      return std::make_unique<DcmControllerNode>(lcm, dcm_scenario_options(common), auth);
    },
    [](const PlantLoop& p) {
      return cli::dcm_metrics_json(static_cast<const DcmPlantNode&>(p).metrics());
    }};

}  // namespace

const std::vector<const PlantDescriptor*>& plant_descriptors() {
  static const std::vector<const PlantDescriptor*> plants{&kEhb, &kEhs, &kDcm};
  return plants;
}

const PlantDescriptor& plant_for_scenario(const std::string& scenario) {
  for (const PlantDescriptor* p : plant_descriptors())
    for (const auto& s : p->scenarios())
      if (s == scenario) return *p;
  std::string known;
  for (const auto& s : all_scenarios()) known += (known.empty() ? "" : ", ") + s;
  throw cli::InputError("unknown scenario '" + scenario + "' (available: " + known + ")");
}

std::vector<std::string> all_scenarios() {
  std::vector<std::string> all;
  for (const PlantDescriptor* p : plant_descriptors())
    for (const auto& s : p->scenarios()) all.push_back(s);
  return all;
}

}  // namespace ehctl::bridge
