#include "controller_node.hpp"

#include <cmath>

namespace ehctl::bridge {

ControllerNode::ControllerNode(LcmInterface& lcm, const sim::EhbScenarioOptions& options)
    : ControllerLoop(lcm),
      options_(options),
      chain_(sim::make_ehb_controller<float>(options)),
      state_(chain_.initial_state()) {
  answer_samples<ehctl_lcm::lcmt_ehctl_sensors, ehctl_lcm::lcmt_ehctl_actuator_command>(
      kSensorsChannel, kCommandChannel, [this](const auto& m, auto& cmd) { compute(m, cmd); });
}

bool ControllerNode::sample_in_range(const ehctl_lcm::lcmt_ehctl_sensors& m) const {
  return ehb_sample_in_range(m, options_.sensors);
}

bool ehb_sample_in_range(const ehctl_lcm::lcmt_ehctl_sensors& m,
                         const plant::EhbSensorParams<double>& sensors) {
  const double range = sensors.pressure_range;
  const double angle_span = sensors.pedal_angle_span;
  const auto finite_in = [](double x, double lo, double hi) {
    return std::isfinite(x) && x >= lo && x <= hi;
  };
  if (m.request_source != 0 && m.request_source != 1) return false;
  if (m.circuit_count < 0 || m.circuit_count > 4) return false;
  if (!finite_in(m.master_pressure_pa, -0.01 * range, 1.01 * range)) return false;
  if (!finite_in(m.pedal_angle_rad, -0.01 * angle_span, 1.01 * angle_span)) return false;
  if (!finite_in(m.pressure_request_pa, 0.0, 2.0 * range)) return false;
  for (int i = 0; i < m.circuit_count; ++i)
    if (!finite_in(m.wheel_pressure_pa[i], -0.01 * range, 1.01 * range)) return false;
  return plausible_encoder_counts(m.encoder_counts);
}

void ControllerNode::compute(const ehctl_lcm::lcmt_ehctl_sensors& m,
                             ehctl_lcm::lcmt_ehctl_actuator_command& cmd) {
  if (!sample_in_range(m)) {
    // Safe command: no torque; the chain's state stays as it was (DESIGN §6).
    cmd.motor_torque_nm = 0;
    cmd.fault = true;
  } else {
    sim::EhbReference ref;
    ref.pedal = m.request_source == 1;
    ref.pressure_request_pa = m.pressure_request_pa;
    plant::EhbMeasurement<double> sample;
    sample.pedal_angle = m.pedal_angle_rad;
    sample.encoder_counts = m.encoder_counts;
    sample.master_pressure = m.master_pressure_pa;
    for (int i = 0; i < m.circuit_count; ++i) sample.wheel_pressure[i] = m.wheel_pressure_pa[i];
    const float torque = chain_.step(state_, sim::ehb_controller_input<float>(ref, sample));
    cmd.motor_torque_nm = double(torque);
    cmd.fault = state_.fault;
    if (!std::isfinite(cmd.motor_torque_nm)) {
      cmd.motor_torque_nm = 0;
      cmd.fault = true;
    }
  }
  cmd.pressure_desired_pa = double(state_.pressure_desired);
  cmd.friction_estimate_nm = double(state_.friction_estimate);
}

}  // namespace ehctl::bridge
