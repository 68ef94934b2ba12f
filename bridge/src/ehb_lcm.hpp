#pragma once
/// @file
/// The EHB on LCM, in one place: its channels, its message types and every conversion
/// between them and the library's types (the plant node's DAQ sample and the
/// controller node's input, the command both ways).
#include <cmath>
#include <cstdint>

#include "ehctl_lcm/lcmt_ehb_command.hpp"
#include "ehctl_lcm/lcmt_ehb_plant_status.hpp"
#include "ehctl_lcm/lcmt_ehb_sensors.hpp"
#include "sim/ehb_scenario.hpp"

namespace ehctl::bridge {

inline constexpr const char* kEhbSensorsChannel = "EHCTL_EHB_SENSORS";
inline constexpr const char* kEhbCommandChannel = "EHCTL_EHB_COMMAND";
inline constexpr const char* kEhbPlantStatusChannel = "EHCTL_EHB_PLANT_STATUS";
using EhbSensorsMessage = ehctl_lcm::lcmt_ehb_sensors;
using EhbCommandMessage = ehctl_lcm::lcmt_ehb_command;
using EhbPlantStatusMessage = ehctl_lcm::lcmt_ehb_plant_status;

/// The DAQ sample of tick k: the scenario's reference at t_k and the measurement.
inline EhbSensorsMessage ehb_sensors_message(std::int64_t k, const sim::EhbReference& reference,
                                             const plant::EhbMeasurement<double>& m,
                                             int circuit_count) {
  EhbSensorsMessage msg{};
  msg.utime = static_cast<std::int64_t>(std::llround(double(k) * sim::kEhbTick * 1e6));
  msg.seq = k;
  msg.request_source = reference.pedal ? 1 : 0;
  msg.pressure_request_pa = reference.pressure_request_pa;
  msg.pedal_angle_rad = m.pedal_angle;
  msg.encoder_counts = m.encoder_counts;
  msg.master_pressure_pa = m.master_pressure;
  msg.circuit_count = static_cast<std::int8_t>(circuit_count);
  for (int i = 0; i < 4; ++i) msg.wheel_pressure_pa[i] = m.wheel_pressure[i];
  return msg;
}

/// The controller's side of the same sample (range-checked by the controller node).
inline void ehb_from_sensors_message(const EhbSensorsMessage& msg, sim::EhbReference& reference,
                                     plant::EhbMeasurement<double>& m) {
  reference.pedal = msg.request_source == 1;
  reference.pressure_request_pa = msg.pressure_request_pa;
  m.pedal_angle = msg.pedal_angle_rad;
  m.encoder_counts = msg.encoder_counts;
  m.master_pressure = msg.master_pressure_pa;
  for (int i = 0; i < msg.circuit_count && i < 4; ++i) m.wheel_pressure[i] = msg.wheel_pressure_pa[i];
}

/// The controller's answer; utime, seq and compute time are the loop's.
inline void ehb_fill_command(double motor_torque_nm, double pressure_desired_pa,
                             double friction_estimate_nm, bool fault, EhbCommandMessage& cmd) {
  cmd.motor_torque_nm = motor_torque_nm;
  cmd.pressure_desired_pa = pressure_desired_pa;
  cmd.friction_estimate_nm = friction_estimate_nm;
  cmd.fault = fault;
}

/// A command the plant may apply: finite, within the motor's torque limit [N·m] (a
/// command beyond it is refused, not clipped; the relative 1e-6 covers the
/// controller's float copy of the limit).
inline bool command_usable(const EhbCommandMessage& c, double torque_limit_nm) {
  return std::isfinite(c.motor_torque_nm) && std::isfinite(c.pressure_desired_pa) &&
         std::fabs(c.motor_torque_nm) <= torque_limit_nm * (1 + 1e-6);
}

}  // namespace ehctl::bridge
