#include "plant_node.hpp"

#include <cmath>
#include <string>

#include "errors.hpp"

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
      scoring_(options.scenario.scenario),
      failsafe_(plant::EhbFailSafeParams{options.watchdog_ticks}),
      failsafe_state_(failsafe_.initial_state()),
      working_mode_(sim::ehb_working_mode(options.scenario.scenario)),
      failsafe_scoring_(options.scenario.plant, options.scenario.modes) {
  if (const Status s = failsafe_.status(); !s)
    throw cli::InputError(std::string("--watchdog-ticks: ") + s.rule());
  if (const Status s = options.scenario.modes.validate(); !s)
    throw cli::InputError(std::string("scenario.") + s.field() + ": " + s.rule());
  plant_.set_mode(state_, working_mode_);  // as `ehctl sim` starts it
  plant_.settle_valves(state_);
  using Command = EhbCommandMessage;
  subscribe_commands<Command>(
      kEhbCommandChannel,
      [this](const Command& c) { return command_usable(c, plant_.params().torque_limit); },
      [this](const Command& c) {
        torque_ = c.motor_torque_nm;
        p_des_ = c.pressure_desired_pa;
        fault_flag_ = c.fault;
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
  rod_force_at_sample_ = state_.driver_force;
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

sim::EhbMetrics PlantNode::metrics() const {
  sim::EhbMetrics m = scoring_.metrics();
  if (options_.scenario.scenario == "ehb-failsafe")
    m.mode = failsafe_scoring_.metrics();
  return m;
}

// Tick k's command through the fail-safe supervisor (ehctl/plant/ehb_failsafe.hpp), as
// `ehctl sim` does: a rejected non-finite or out-of-range answer is unusable, a
// flagged one a fault, none at all missing.
bool PlantNode::supervise(std::int64_t /*k*/, bool fresh) {
  plant::EhbCommandHealth health = plant::EhbCommandHealth::kMissing;
  if (fresh)
    health = fault_flag_ ? plant::EhbCommandHealth::kFaultFlag : plant::EhbCommandHealth::kHealthy;
  else if (answered_unusable())
    health = plant::EhbCommandHealth::kUnusable;
  supervised_ = failsafe_.step(failsafe_state_, health, torque_);
  return supervised_.changed;
}

// The fail-safe (backup: valves to the driver, motor off) or back to the working mode.
void PlantNode::watchdog_changed(bool /*tripped*/) {
  failsafe_.apply(plant_, state_, supervised_, working_mode_);
}

// Apply what the supervisor let through (tick k's command, the last healthy one held,
// or nothing in backup) over [t_k, t_k+1).
void PlantNode::apply_tick(std::int64_t k, bool /*fresh*/) {
  const bool healthy = supervised_.health == plant::EhbCommandHealth::kHealthy;
  if (healthy && k < scenario_ticks_) scoring_.add(t_sample_, p_des_, p_true_at_sample_, p_measured_at_sample_);
  if (options_.scenario.scenario == "ehb-failsafe" && k < scenario_ticks_)
    failsafe_scoring_.add(k, t_sample_, supervised_.health, supervised_.backup,
                          rod_force_at_sample_, p_true_at_sample_);

  plant::EhbInput<double> u;
  u.motor_torque = supervised_.motor_torque;
  u.push_rod_stroke = plant_.params().push_rod_stroke(reference_.pedal_stroke_m);
  plant_.step(state_, u, sim::kEhbTick);
}

}  // namespace ehctl::bridge
