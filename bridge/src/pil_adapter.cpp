#include "pil_adapter.hpp"

#include <cmath>

namespace ehctl::bridge {
namespace {

// ---- the conversion spot: LCM messages <-> link frames ---------------------------
// The casts are controller_node's (sim::ehb_controller_input / ehs_controller_input):
// each double to float once, on the host, so the image sees the very floats the host
// controller would.

pil::EhbSample to_sample(const EhbSensorsMessage& m) {
  pil::EhbSample s;
  s.seq = static_cast<std::uint32_t>(m.seq);
  s.source = m.request_source == 1 ? 1 : 0;
  s.pressure_request = float(m.pressure_request_pa);
  s.pedal_angle = float(m.pedal_angle_rad);
  s.encoder_counts = m.encoder_counts;
  s.master_pressure = float(m.master_pressure_pa);
  return s;
}

void to_command(const pil::Reply& r, EhbCommandMessage& cmd) {
  cmd.motor_torque_nm = double(r.command);
  cmd.fault = r.fault != 0;
  cmd.pressure_desired_pa = double(r.value);
  cmd.friction_estimate_nm = double(r.estimate);
}

pil::EhsSample to_sample(const EhsSensorsMessage& m, double encoder_resolution) {
  pil::EhsSample s;
  s.seq = static_cast<std::uint32_t>(m.seq);
  s.force_command = float(m.force_command_n);
  s.force_command_rate = float(m.force_command_rate_n_s);
  s.p1 = float(m.p1_pa);
  s.p2 = float(m.p2_pa);
  s.supply_pressure = float(m.supply_pressure_pa);
  s.position = float(double(m.encoder_counts) * encoder_resolution);
  return s;
}

void to_command(const pil::Reply& r, EhsCommandMessage& cmd) {
  cmd.valve_command = double(r.command);
  cmd.fault = r.fault != 0;
  cmd.pressure_force_n = double(r.value);
  cmd.friction_estimate_n = double(r.estimate);
}

}  // namespace

void PilStepStats::add(const pil::Reply& r, double instructions_per_count) {
  if (instructions.size() < instructions.capacity())
    instructions.push_back(double(r.step_counts) * instructions_per_count);
  if (r.stack_used > stack_used_max) stack_used_max = r.stack_used;
}

PilEhbNode::PilEhbNode(LcmInterface& lcm, const sim::EhbScenarioOptions& options, PilLink& link,
                       const MessageAuth& auth)
    : ControllerLoop(lcm, auth), options_(options), link_(link) {
  answer_samples<EhbSensorsMessage, EhbCommandMessage>(
      kEhbSensorsChannel, kEhbCommandChannel, [this](const auto& m, auto& cmd) { compute(m, cmd); });
}

void PilEhbNode::compute(const EhbSensorsMessage& m,
                         EhbCommandMessage& cmd) {
  if (!sample_in_sensor_range(m, options_.sensors)) {
    // Safe command, the image's state untouched (as controller_node).
    cmd.motor_torque_nm = 0;
    cmd.fault = true;
    cmd.pressure_desired_pa = double(last_pressure_desired_);
    cmd.friction_estimate_nm = double(last_friction_estimate_);
    return;
  }
  const pil::Reply r =
      link_.exchange(pil::FrameType::kEhbSample, pil::FrameType::kEhbReply, to_sample(m));
  stats_.add(r, link_.instructions_per_count());
  to_command(r, cmd);
  last_pressure_desired_ = r.value;
  last_friction_estimate_ = r.estimate;
  if (!std::isfinite(cmd.motor_torque_nm)) {
    cmd.motor_torque_nm = 0;
    cmd.fault = true;
  }
}

PilEhsNode::PilEhsNode(LcmInterface& lcm, const sim::EhsScenarioOptions& options, PilLink& link,
                       const MessageAuth& auth)
    : ControllerLoop(lcm, auth), options_(options), link_(link) {
  answer_samples<EhsSensorsMessage, EhsCommandMessage>(
      kEhsSensorsChannel, kEhsCommandChannel,
      [this](const auto& m, auto& cmd) { compute(m, cmd); });
}

void PilEhsNode::compute(const EhsSensorsMessage& m,
                         EhsCommandMessage& cmd) {
  if (!sample_in_sensor_range(m, options_)) {
    cmd.valve_command = 0;  // valve centre (as controller_node)
    cmd.fault = true;
    cmd.pressure_force_n = double(last_pressure_force_);
    cmd.friction_estimate_n = double(last_friction_estimate_);
    return;
  }
  const pil::Reply r = link_.exchange(pil::FrameType::kEhsSample, pil::FrameType::kEhsReply,
                                      to_sample(m, options_.sensors.encoder_resolution));
  stats_.add(r, link_.instructions_per_count());
  to_command(r, cmd);
  last_pressure_force_ = r.value;
  last_friction_estimate_ = r.estimate;
  if (!std::isfinite(cmd.valve_command) || cmd.fault) {
    cmd.valve_command = 0;
    cmd.fault = true;
  }
}

}  // namespace ehctl::bridge
