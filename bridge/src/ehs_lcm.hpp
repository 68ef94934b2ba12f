#pragma once
/// @file
/// The EHS on LCM, in one place: its channels, its message types and every conversion
/// between them and the library's types.
#include <cmath>
#include <cstdint>

#include "ehctl_lcm/lcmt_ehs_command.hpp"
#include "ehctl_lcm/lcmt_ehs_plant_status.hpp"
#include "ehctl_lcm/lcmt_ehs_sensors.hpp"
#include "sim/ehs_scenario.hpp"

namespace ehctl::bridge {

inline constexpr const char* kEhsSensorsChannel = "EHCTL_EHS_SENSORS";
inline constexpr const char* kEhsCommandChannel = "EHCTL_EHS_COMMAND";
inline constexpr const char* kEhsPlantStatusChannel = "EHCTL_EHS_PLANT_STATUS";
using EhsSensorsMessage = ehctl_lcm::lcmt_ehs_sensors;
using EhsCommandMessage = ehctl_lcm::lcmt_ehs_command;
using EhsPlantStatusMessage = ehctl_lcm::lcmt_ehs_plant_status;

/// The EHS plant's `mode` on EHCTL_EHS_PLANT_STATUS.
inline constexpr std::int8_t kEhsModeActive = 0;
inline constexpr std::int8_t kEhsModeFailSafe = 1;  ///< valve centred by the watchdog

/// The DAQ sample of tick k: the force command at t_k, its rate, the measurement.
inline EhsSensorsMessage ehs_sensors_message(std::int64_t k, double force_command_n,
                                             double force_command_rate_n_s,
                                             const plant::EhsMeasurement<double>& m) {
  EhsSensorsMessage msg{};
  msg.utime = static_cast<std::int64_t>(std::llround(double(k) * sim::kEhsTick * 1e6));
  msg.seq = k;
  msg.force_command_n = force_command_n;
  msg.force_command_rate_n_s = force_command_rate_n_s;
  msg.p1_pa = m.p1;
  msg.p2_pa = m.p2;
  msg.supply_pressure_pa = m.supply_pressure;
  msg.encoder_counts = m.encoder_counts;
  msg.load_cell_n = m.load_cell;
  return msg;
}

/// The controller's side of the same sample; the position from the encoder counts and
/// the encoder's resolution [m/count].
inline plant::EhsMeasurement<double> ehs_from_sensors_message(const EhsSensorsMessage& msg,
                                                              double encoder_resolution_m) {
  plant::EhsMeasurement<double> m;
  m.p1 = msg.p1_pa;
  m.p2 = msg.p2_pa;
  m.supply_pressure = msg.supply_pressure_pa;
  m.encoder_counts = msg.encoder_counts;
  m.position = double(msg.encoder_counts) * encoder_resolution_m;
  m.load_cell = msg.load_cell_n;
  return m;
}

/// The controller's answer; utime, seq and compute time are the loop's.
inline void ehs_fill_command(double valve_command, double pressure_force_n,
                             double friction_estimate_n, bool fault, EhsCommandMessage& cmd) {
  cmd.valve_command = valve_command;
  cmd.pressure_force_n = pressure_force_n;
  cmd.friction_estimate_n = friction_estimate_n;
  cmd.fault = fault;
}

/// A valve command the plant may apply: finite and within the valve's travel, |u| <= 1
/// (beyond it refused, not clipped).
inline bool command_usable(const EhsCommandMessage& c) {
  return std::isfinite(c.valve_command) && std::fabs(c.valve_command) <= 1.0;
}

}  // namespace ehctl::bridge
