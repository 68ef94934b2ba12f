#include "ehs_plant_node.hpp"

#include <cmath>

namespace ehctl::bridge {
namespace {
static_assert(sim::kEhsTick == kPlantTick, "the loop's status clock assumes a 1 ms tick");

// The scenario samples t = 0..duration inclusive (n + 1 samples, as `ehctl sim`);
// a longer --duration runs to its end the same way.
std::int64_t run_ticks(const EhsPlantNodeOptions& o) {
  if (!(o.duration_s > 0)) return sim::ehs_scenario_ticks(o.scenario) + 1;
  return static_cast<std::int64_t>(std::llround(o.duration_s / sim::kEhsTick)) + 1;
}

const sim::EhsScenarioOptions& checked(const sim::EhsScenarioOptions& o) {
  sim::make_ehs_controller<double>(o);  // sensors and controller parameters: InputError
  return o;
}
}  // namespace

EhsPlantNode::EhsPlantNode(LcmInterface& lcm, const EhsPlantNodeOptions& options)
    : PlantLoop(lcm, options, run_ticks(options)),
      options_(options),
      plant_(sim::make_ehs_plant(options.scenario.plant, options.scenario.plant_friction,
                                 options.scenario.friction_scale)),
      state_(plant_.equilibrium_state(sim::ehs_force_command(options.scenario, 0.0))),
      sensors_(checked(options.scenario).sensors, options.scenario.seed),
      scoring_(options.scenario),
      scenario_ticks_(sim::ehs_scenario_ticks(options.scenario)) {
  using Command = EhsCommandMessage;
  subscribe_commands<Command>(
      kEhsCommandChannel, [](const Command& c) { return ehs_command_usable(c); },
      [this](const Command& c) { valve_ = c.valve_command; });
}

// As `ehctl sim`: the force command at t_k, then the DAQ sample of the state at t_k.
void EhsPlantNode::publish_sample(std::int64_t k) {
  // Runs longer than the scenario repeat its command (two whole periods by default).
  const std::int64_t k_ref = k <= scenario_ticks_ || scenario_ticks_ == 0 ? k : k % scenario_ticks_;
  const double t = double(k_ref) * sim::kEhsTick;
  double rate = 0;
  const double command = sim::ehs_force_command(options_.scenario, t, &rate);
  const auto m = sensors_.sample(state_, plant_.spring_force(state_));
  if (k <= scenario_ticks_) scoring_.add(t, command, m.load_cell);

  auto msg = ehs_sensors_message(k, command, rate, m);
  send_sample(k, msg.utime, kEhsSensorsChannel, msg);
}

void EhsPlantNode::publish_status(std::int64_t k) {
  status_.mode = fail_safe() ? kEhsModeFailSafe : kEhsModeActive;
  status_.load_pressure_pa = state_.p1 - state_.p2;
  send_status(k, kEhsPlantStatusChannel, status_);
}

// The fail-safe: valve to centre; a closed centre seals both chambers.
void EhsPlantNode::watchdog_changed(bool tripped) {
  if (tripped) valve_ = 0;
}

void EhsPlantNode::apply_tick(std::int64_t, bool) {
  applied_ = watchdog_.tripped() ? 0.0 : valve_;
  plant_.step(state_, applied_, sim::kEhsTick);
}

}  // namespace ehctl::bridge
