#include "ehs_controller_node.hpp"

#include <cmath>

namespace ehctl::bridge {

EhsControllerNode::EhsControllerNode(LcmInterface& lcm, const sim::EhsScenarioOptions& options)
    : ControllerLoop(lcm),
      options_(options),
      controller_(sim::make_ehs_controller<float>(options)),
      state_(controller_.initial_state()) {
  answer_samples<ehctl_lcm::lcmt_ehctl_ehs_sensors, ehctl_lcm::lcmt_ehctl_ehs_command>(
      kEhsSensorsChannel, kEhsCommandChannel,
      [this](const auto& m, auto& cmd) { compute(m, cmd); });
}

bool EhsControllerNode::sample_in_range(const ehctl_lcm::lcmt_ehctl_ehs_sensors& m) const {
  return ehs_sample_in_range(m, options_);
}

bool ehs_sample_in_range(const ehctl_lcm::lcmt_ehctl_ehs_sensors& m,
                         const sim::EhsScenarioOptions& options) {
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

void EhsControllerNode::compute(const ehctl_lcm::lcmt_ehctl_ehs_sensors& m,
                                ehctl_lcm::lcmt_ehctl_ehs_command& cmd) {
  if (!sample_in_range(m)) {
    cmd.valve_command = 0;  // safe command: valve centre, the cylinder holds (DESIGN §6)
    cmd.fault = true;
  } else {
    plant::EhsMeasurement<double> sample;
    sample.p1 = m.p1_pa;
    sample.p2 = m.p2_pa;
    sample.supply_pressure = m.supply_pressure_pa;
    sample.encoder_counts = m.encoder_counts;
    sample.position = double(m.encoder_counts) * options_.sensors.encoder_resolution;
    sample.load_cell = m.load_cell_n;
    const float u = controller_.step(
        state_,
        sim::ehs_controller_input<float>(m.force_command_n, m.force_command_rate_n_s, sample),
        float(sim::kEhsTick));
    cmd.valve_command = double(u);
    cmd.fault = state_.fault;
    if (!std::isfinite(cmd.valve_command) || state_.fault) {
      cmd.valve_command = 0;
      cmd.fault = true;
    }
  }
  cmd.pressure_force_n = double(state_.pressure_force);
  cmd.friction_estimate_n = double(state_.friction_estimate);
}

}  // namespace ehctl::bridge
