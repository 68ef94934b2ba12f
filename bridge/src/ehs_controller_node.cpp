#include "ehs_controller_node.hpp"

#include <cmath>

namespace ehctl::bridge {

EhsControllerNode::EhsControllerNode(LcmInterface& lcm, const sim::EhsScenarioOptions& options,
                                     const MessageAuth& auth)
    : ScenarioControllerNode(lcm, options, auth, sim::make_ehs_controller<float>(options)) {
  answer_samples<EhsSensorsMessage, EhsCommandMessage>(
      kEhsSensorsChannel, kEhsCommandChannel,
      [this](const auto& m, auto& cmd) { compute(m, cmd); });
}

bool EhsControllerNode::sample_in_range(const EhsSensorsMessage& m) const {
  return sample_in_sensor_range(m, options_);
}

bool sample_in_sensor_range(const EhsSensorsMessage& m, const sim::EhsScenarioOptions& options) {
  const double range = options.sensors.pressure_range;
  const auto finite_in = [](double x, double lo, double hi) {
    return std::isfinite(x) && x >= lo && x <= hi;
  };
  for (const double p : {m.p1_pa, m.p2_pa, m.supply_pressure_pa})
    if (!finite_in(p, -0.01 * range, 1.01 * range)) return false;
  // A force command far beyond any the cylinder can exert (A·p_range), its rate beyond
  // a step within one tick, a load cell reading that is not a number: corrupted.
  const double force_bound = 10 * range * options.plant.area();
  if (!finite_in(m.force_command_n, -force_bound, force_bound)) return false;
  if (!finite_in(m.force_command_rate_n_s, -force_bound / 1e-3, force_bound / 1e-3)) return false;
  if (!std::isfinite(m.load_cell_n)) return false;
  return plausible_encoder_counts(m.encoder_counts);
}

void EhsControllerNode::compute(const EhsSensorsMessage& m,
                                EhsCommandMessage& cmd) {
  GuardedCommand sent;  // the safe command: valve centre, the cylinder holds
  if (sample_in_range(m)) {
    const auto sample = ehs_from_sensors_message(m, options_.sensors.encoder_resolution);
    auto input =
        sim::ehs_controller_input<float>(m.force_command_n, m.force_command_rate_n_s, sample);
    input.dt = float(sim::kEhsTick);
    last_ = controller_.step(state_, input);
    sent = guarded_command(last_);
  }
  ehs_fill_command(sent.command, double(last_.pressure_force), double(last_.estimate), sent.fault,
                   cmd);
}

}  // namespace ehctl::bridge
