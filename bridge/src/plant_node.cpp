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
  using Command = ehctl_lcm::lcmt_ehctl_actuator_command;
  subscribe_commands<Command>(
      kCommandChannel,
      [](const Command& c) {
        return std::isfinite(c.motor_torque_nm) && std::isfinite(c.pressure_desired_pa);
      },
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
  ehctl_lcm::lcmt_ehctl_sensors msg{};
  msg.utime = static_cast<std::int64_t>(std::llround(double(k) * sim::kEhbTick * 1e6));
  msg.seq = k;
  msg.request_source = reference_.pedal ? 1 : 0;
  msg.pressure_request_pa = reference_.pressure_request_pa;
  msg.pedal_angle_rad = m.pedal_angle;
  msg.encoder_counts = m.encoder_counts;
  msg.master_pressure_pa = m.master_pressure;
  msg.circuit_count = static_cast<std::int8_t>(options_.scenario.plant.circuit_count);
  for (int i = 0; i < 4; ++i) msg.wheel_pressure_pa[i] = m.wheel_pressure[i];
  send_sample(k, msg.utime, kSensorsChannel, msg);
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
  if (fresh && k < scenario_ticks_) scoring_.add(t_sample_, p_des_, p_true_at_sample_);

  plant::EhbInput<double> u;
  u.motor_torque = watchdog_.tripped() ? 0.0 : torque_;
  u.push_rod_stroke = plant_.params().push_rod_stroke(reference_.pedal_stroke_m);
  plant_.step(state_, u, sim::kEhbTick);
}

}  // namespace ehctl::bridge
