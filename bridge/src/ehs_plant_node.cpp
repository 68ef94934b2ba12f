#include "ehs_plant_node.hpp"

namespace ehctl::bridge {
static_assert(sim::kEhsTick == kPlantTick, "the loop's status clock assumes a 1 ms tick");

std::int64_t EhsPlantNode::scenario_ticks(const sim::EhsScenarioOptions& o) {
  return sim::ehs_scenario_ticks(o);
}

plant::EhsPlant<double> EhsPlantNode::make_plant(const sim::EhsScenarioOptions& o) {
  return sim::make_ehs_plant(o.plant, o.plant_friction, o.friction_scale);
}

plant::EhsPlant<double>::State EhsPlantNode::initial_state(const plant::EhsPlant<double>& plant,
                                                           const sim::EhsScenarioOptions& o) {
  return plant.equilibrium_state(sim::ehs_force_command(o, 0.0));
}

void EhsPlantNode::check(const sim::EhsScenarioOptions& o) {
  sim::make_ehs_controller<double>(o);  // sensors and controller parameters: InputError
}

// The fail-safe (the valve to centre) seals both chambers: a closed centre.
EhsPlantNode::EhsPlantNode(LcmInterface& lcm, const EhsPlantNodeOptions& options)
    : HeldCommandPlantNode(lcm, options) {
  using Command = EhsCommandMessage;
  subscribe_commands<Command>(
      kEhsCommandChannel, [](const Command& c) { return command_usable(c); },
      [this](const Command& c) { command_ = c.valve_command; });
}

// As `ehctl sim`: the force command at t_k, then the DAQ sample of the state at t_k.
// Runs longer than the scenario repeat its command (two whole periods by default).
void EhsPlantNode::publish_sample(std::int64_t k) {
  const double t = scenario_time(k);
  double rate = 0;
  const double command = sim::ehs_force_command(options_.scenario, t, &rate);
  const auto m = sensors_.sample(state_, plant_.spring_force(state_));
  if (scored(k)) scoring_.add(t, command, m.load_cell);

  auto msg = ehs_sensors_message(k, command, rate, m);
  send_sample(k, msg.utime, kEhsSensorsChannel, msg);
}

void EhsPlantNode::publish_status(std::int64_t k) {
  status_.mode = fail_safe() ? kEhsModeFailSafe : kEhsModeActive;
  status_.load_pressure_pa = state_.p1 - state_.p2;
  send_status(k, kEhsPlantStatusChannel, status_);
}

}  // namespace ehctl::bridge
