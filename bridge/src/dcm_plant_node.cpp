#include "dcm_plant_node.hpp"

namespace ehctl::bridge {
static_assert(sim::kDcmTick == kPlantTick, "the loop's status clock assumes a 1 ms tick");

std::int64_t DcmPlantNode::scenario_ticks(const sim::DcmScenarioOptions& o) {
  return sim::dcm_scenario_ticks(o);
}

plant::DcmPlant<double> DcmPlantNode::make_plant(const sim::DcmScenarioOptions& o) {
  return sim::make_dcm_plant(o.plant, o.plant_friction, o.friction_scale);
}

plant::DcmPlant<double>::State DcmPlantNode::initial_state(const plant::DcmPlant<double>& plant,
                                                           const sim::DcmScenarioOptions& o) {
  return plant.initial_state(sim::dcm_position_reference(o, 0.0));
}

void DcmPlantNode::check(const sim::DcmScenarioOptions& o) {
  sim::make_dcm_controller<double>(o);  // sensors and controller parameters: InputError
}

DcmPlantNode::DcmPlantNode(LcmInterface& lcm, const DcmPlantNodeOptions& options)
    : HeldCommandPlantNode(lcm, options) {
  using Command = DcmCommandMessage;
  const double supply = options.scenario.plant.supply_voltage;
  subscribe_commands<Command>(
      kDcmCommandChannel, [supply](const Command& c) { return command_usable(c, supply); },
      [this](const Command& c) { command_ = c.voltage_v; });
}

// As `ehctl sim`: the reference at t_k, then the sample of the state at t_k.
void DcmPlantNode::publish_sample(std::int64_t k) {
  const double t = scenario_time(k);
  const double reference = sim::dcm_position_reference(options_.scenario, t);
  const auto m = sensors_.sample(state_);
  if (scored(k)) scoring_.add(t, reference, state_.position);

  auto msg = dcm_sensors_message(k, reference, m);
  send_sample(k, msg.utime, kDcmSensorsChannel, msg);
}

void DcmPlantNode::publish_status(std::int64_t k) {
  status_.mode = fail_safe() ? kDcmModeFailSafe : kDcmModeActive;
  status_.position_rad = state_.position;
  send_status(k, kDcmPlantStatusChannel, status_);
}

}  // namespace ehctl::bridge
