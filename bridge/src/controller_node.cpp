#include "controller_node.hpp"

#include <cmath>

#include "can_endpoint.hpp"
#include "sim/ehb_mode_scenarios.hpp"

namespace ehctl::bridge {

ControllerNode::ControllerNode(LcmInterface& lcm, const sim::EhbScenarioOptions& options,
                               const MessageAuth& auth)
    : ControllerLoop(lcm, auth),
      options_(options),
      chain_(sim::make_ehb_controller<float>(options)),
      state_(chain_.initial_state()) {
  answer_samples<EhbSensorsMessage, EhbCommandMessage>(
      kEhbSensorsChannel, kEhbCommandChannel,
      [this](const auto& m, auto& cmd) { return compute(m, cmd); });
}

bool ControllerNode::sample_in_range(const EhbSensorsMessage& m) const {
  return sample_in_sensor_range(m, options_.sensors);
}

bool sample_in_sensor_range(const EhbSensorsMessage& m, const plant::EhbSensorParams<double>& sensors) {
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

bool ControllerNode::compute(const EhbSensorsMessage& m, EhbCommandMessage& cmd) {
  double torque = 0;  // the safe command: no torque
  bool fault = true;
  if (sample_in_range(m)) {  // else the chain's state stays as it was
    sim::EhbReference ref;
    plant::EhbMeasurement<double> sample;
    ehb_from_sensors_message(m, ref, sample);
    if (can_) can_->arbitrate(m, ref);  // the vehicle's request replaces the scenario's
    last_ = chain_.step(state_, sim::ehb_controller_input<float>(ref, sample));
    torque = double(last_.command);
    fault = last_.fault;
    if (!std::isfinite(torque)) {
      torque = 0;
      fault = true;
    }
  }
  // ehb-failsafe: the scripted fault at its time (as `ehctl sim` injects it).
  if (!sim::ehb_inject_controller_fault(options_.modes, options_.scenario, double(m.utime) * 1e-6,
                                        torque, fault))
    return false;
  ehb_fill_command(torque, double(last_.reference), double(last_.estimate), fault, cmd);
  if (can_) can_->report(m, cmd.fault);
  return true;
}

}  // namespace ehctl::bridge
