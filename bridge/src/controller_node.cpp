#include "controller_node.hpp"

#include <cmath>

#include "rt_util.hpp"

namespace ehctl::bridge {

ControllerNode::ControllerNode(LcmInterface& lcm, const sim::EhbScenarioOptions& options)
    : lcm_(lcm),
      options_(options),
      chain_(sim::make_ehb_controller<float>(options)),
      state_(chain_.initial_state()) {
  compute_ns_.reserve(1 << 20);
  buffer_.resize(256);
  lcm_.subscribe(kSensorsChannel, [this](const void* data, int size) { on_sensors(data, size); });
}

bool ControllerNode::sample_in_range(const ehctl_lcm::lcmt_ehctl_sensors& m) const {
  const double range = options_.sensors.pressure_range;
  const double angle_span = options_.sensors.pedal_angle_span;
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
  // Far beyond the piston's travel: a corrupted encoder word.
  return m.encoder_counts > -(std::int64_t(1) << 40) && m.encoder_counts < (std::int64_t(1) << 40);
}

void ControllerNode::on_sensors(const void* data, int size) {
  ehctl_lcm::lcmt_ehctl_sensors m;
  if (!decode_message(data, size, m)) {
    rejected_.count(Verdict::kGarbage);
    return;
  }
  if (const Verdict v = sequence_.check(m.seq); v != Verdict::kAccept) {
    rejected_.count(v);
    return;
  }
  sequence_.accept(m.seq);
  last_utime_ = m.utime;

  ehctl_lcm::lcmt_ehctl_actuator_command cmd{};
  cmd.utime = m.utime;
  cmd.seq = m.seq;
  const std::int64_t t0 = monotonic_ns();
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
  const std::int64_t t1 = monotonic_ns();
  cmd.compute_time_ns = static_cast<std::int32_t>(t1 - t0);
  publish_message(lcm_, kCommandChannel, cmd, buffer_);

  ++commands_sent_;
  last_fault_ = cmd.fault;
  if (cmd.fault) ++fault_count_;
  compute_last_ns_ = cmd.compute_time_ns;
  if (compute_last_ns_ > compute_max_ns_) compute_max_ns_ = compute_last_ns_;
  compute_sum_ns_ += double(compute_last_ns_);
  if (compute_ns_.size() < compute_ns_.capacity()) compute_ns_.push_back(double(compute_last_ns_));
  if (commands_sent_ % 100 == 0) publish_status();
}

void ControllerNode::publish_status() {
  ehctl_lcm::lcmt_ehctl_controller_status s{};
  s.utime = last_utime_;
  s.seq = sequence_.last();
  s.fault = last_fault_;
  s.fault_count = fault_count_;
  s.commands_sent = commands_sent_;
  s.rejected_garbage = rejected_.garbage;
  s.rejected_duplicate = rejected_.duplicate;
  s.rejected_out_of_order = rejected_.stale + rejected_.out_of_order;
  s.compute_time_ns_last = compute_last_ns_;
  s.compute_time_ns_max = compute_max_ns_;
  s.compute_time_ns_mean = commands_sent_ ? compute_sum_ns_ / double(commands_sent_) : 0.0;
  publish_message(lcm_, kControllerStatusChannel, s, buffer_);
}

}  // namespace ehctl::bridge
