#include "plant_node.hpp"

#include <cmath>

namespace ehctl::bridge {
namespace {
std::int64_t run_ticks(const PlantNodeOptions& o) {
  const double duration =
      o.duration_s > 0 ? o.duration_s : sim::ehb_scenario_duration(o.scenario.scenario);
  return static_cast<std::int64_t>(std::llround(duration / sim::kEhbTick));
}
static_assert(sim::kEhbTick == kPlantTick, "the loop's status clock assumes a 1 ms tick");
}  // namespace

PlantNode::PlantNode(LcmInterface& lcm, const PlantNodeOptions& options)
    : PlantLoop(lcm, options, run_ticks(options)),
      options_(options),
      plant_(sim::make_ehb_plant(options.scenario)),
      state_(plant_.initial_state()),
      sensors_(options.scenario.sensors, options.scenario.seed),
      scoring_(options.scenario.scenario) {
  using Command = EhbCommandMessage;
  subscribe_commands<Command>(
      kEhbCommandChannel,
      [this](const Command& c) { return ehb_command_usable(c, plant_.params().torque_limit); },
      [this](const Command& c) {
        torque_ = c.motor_torque_nm;
        p_des_ = c.pressure_desired_pa;
        have_command_ = true;
      });
  scenario_ticks_ = static_cast<std::int64_t>(
      std::llround(sim::ehb_scenario_duration(options.scenario.scenario) / sim::kEhbTick));
}

// Sample at t_k and send seq k (as `ehctl sim`: reference, then the DAQ sample).
void PlantNode::publish_sample(std::int64_t k) {
  // Runs longer than the scenario repeat its reference.
  const std::int64_t k_ref = scenario_ticks_ > 0 ? k % scenario_ticks_ : k;
  t_sample_ = double(k_ref) * sim::kEhbTick;
  reference_ = sim::ehb_reference(options_.scenario.scenario, t_sample_);
  p_true_at_sample_ = state_.master_pressure;
  const auto m = sensors_.sample(state_, reference_.pedal_stroke_m,
                                 options_.scenario.plant.circuit_count);
  p_measured_at_sample_ = m.master_pressure;
  auto msg = ehb_sensors_message(k, reference_, m, options_.scenario.plant.circuit_count);
  send_sample(k, msg.utime, kEhbSensorsChannel, msg);
}

void PlantNode::publish_status(std::int64_t k) {
  status_.mode = static_cast<std::int8_t>(state_.mode);
  status_.master_pressure_pa = state_.master_pressure;
  send_status(k, kEhbPlantStatusChannel, status_);
}

// The fail-safe: motor off, the driver brakes through the backup path.
void PlantNode::watchdog_changed(bool tripped) {
  plant_.set_mode(state_, tripped ? plant::EhbMode::kBackup : plant::EhbMode::kActive);
  if (tripped) {
    torque_ = 0;
    have_command_ = false;
  }
}

// Apply tick k's command (or hold the last one; none in backup) over [t_k, t_k+1).
void PlantNode::apply_tick(std::int64_t k, bool fresh) {
  if (fresh && k < scenario_ticks_) scoring_.add(t_sample_, p_des_, p_true_at_sample_, p_measured_at_sample_);

  plant::EhbInput<double> u;
  u.motor_torque = watchdog_.tripped() ? 0.0 : torque_;
  u.push_rod_stroke = plant_.params().push_rod_stroke(reference_.pedal_stroke_m);
  plant_.step(state_, u, sim::kEhbTick);
}

}  // namespace ehctl::bridge
