#include "dcm_plant_node.hpp"

#include <cmath>

namespace ehctl::bridge {
namespace {
static_assert(sim::kDcmTick == kPlantTick, "the loop's status clock assumes a 1 ms tick");

// The scenario samples t = 0..duration inclusive (n + 1 samples, as `ehctl sim`);
// a longer --duration runs to its end the same way.
std::int64_t run_ticks(const DcmPlantNodeOptions& o) {
  if (!(o.duration_s > 0)) return sim::dcm_scenario_ticks(o.scenario) + 1;
  return static_cast<std::int64_t>(std::llround(o.duration_s / sim::kDcmTick)) + 1;
}

const sim::DcmScenarioOptions& checked(const sim::DcmScenarioOptions& o) {
  sim::make_dcm_controller<double>(o);  // sensors and controller parameters: InputError
  return o;
}
}  // namespace

DcmPlantNode::DcmPlantNode(LcmInterface& lcm, const DcmPlantNodeOptions& options)
    : PlantLoop(lcm, options, run_ticks(options)),
      options_(options),
      plant_(sim::make_dcm_plant(options.scenario.plant, options.scenario.plant_friction,
                                 options.scenario.friction_scale)),
      state_(plant_.initial_state(sim::dcm_position_reference(options.scenario, 0.0))),
      sensors_(checked(options.scenario).sensors, options.scenario.seed),
      scoring_(options.scenario),
      scenario_ticks_(sim::dcm_scenario_ticks(options.scenario)) {
  using Command = DcmCommandMessage;
  const double supply = options.scenario.plant.supply_voltage;
  subscribe_commands<Command>(
      kDcmCommandChannel, [supply](const Command& c) { return dcm_command_usable(c, supply); },
      [this](const Command& c) { voltage_ = c.voltage_v; });
}

// As `ehctl sim`: the reference at t_k, then the sample of the state at t_k.
void DcmPlantNode::publish_sample(std::int64_t k) {
  // Runs longer than the scenario repeat its reference.
  const std::int64_t k_ref = k <= scenario_ticks_ || scenario_ticks_ == 0 ? k : k % scenario_ticks_;
  const double t = double(k_ref) * sim::kDcmTick;
  const double reference = sim::dcm_position_reference(options_.scenario, t);
  const auto m = sensors_.sample(state_);
  if (k <= scenario_ticks_) scoring_.add(t, reference, state_.position);

  auto msg = dcm_sensors_message(k, reference, m);
  send_sample(k, msg.utime, kDcmSensorsChannel, msg);
}

void DcmPlantNode::publish_status(std::int64_t k) {
  status_.mode = fail_safe() ? kDcmModeFailSafe : kDcmModeActive;
  status_.position_rad = state_.position;
  send_status(k, kDcmPlantStatusChannel, status_);
}

// The fail-safe: 0 V, the armature shorted.
void DcmPlantNode::watchdog_changed(bool tripped) {
  if (tripped) voltage_ = 0;
}

void DcmPlantNode::apply_tick(std::int64_t, bool) {
  applied_ = watchdog_.tripped() ? 0.0 : voltage_;
  plant_.step(state_, applied_, sim::kDcmTick);
}

}  // namespace ehctl::bridge
