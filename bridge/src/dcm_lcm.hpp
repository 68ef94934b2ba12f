#pragma once
/// @file
/// The DC-motor servo on LCM, in one place: its channels, its message types and every
/// conversion between them and the library's types.
#include <cmath>
#include <cstdint>

#include "ehctl_lcm/lcmt_dcm_command.hpp"
#include "ehctl_lcm/lcmt_dcm_plant_status.hpp"
#include "ehctl_lcm/lcmt_dcm_sensors.hpp"
#include "sim/dcm_scenario.hpp"

namespace ehctl::bridge {

inline constexpr const char* kDcmSensorsChannel = "EHCTL_DCM_SENSORS";
inline constexpr const char* kDcmCommandChannel = "EHCTL_DCM_COMMAND";
inline constexpr const char* kDcmPlantStatusChannel = "EHCTL_DCM_PLANT_STATUS";
using DcmSensorsMessage = ehctl_lcm::lcmt_dcm_sensors;
using DcmCommandMessage = ehctl_lcm::lcmt_dcm_command;
using DcmPlantStatusMessage = ehctl_lcm::lcmt_dcm_plant_status;

/// The servo plant's `mode` on EHCTL_DCM_PLANT_STATUS.
inline constexpr std::int8_t kDcmModeActive = 0;
inline constexpr std::int8_t kDcmModeFailSafe = 1;  ///< 0 V across the armature, by the watchdog

/// The sample of tick k: the angle reference at t_k and the measurement.
inline DcmSensorsMessage dcm_sensors_message(std::int64_t k, double position_reference_rad,
                                             const plant::DcmMeasurement<double>& m) {
  DcmSensorsMessage msg{};
  msg.utime = static_cast<std::int64_t>(std::llround(double(k) * sim::kDcmTick * 1e6));
  msg.seq = k;
  msg.position_reference_rad = position_reference_rad;
  msg.encoder_counts = m.encoder_counts;
  msg.current_a = m.current;
  return msg;
}

/// The controller's side of the same sample; the angle from the encoder counts and
/// the encoder's resolution [rad/count].
inline plant::DcmMeasurement<double> dcm_from_sensors_message(const DcmSensorsMessage& msg,
                                                              double encoder_resolution_rad) {
  plant::DcmMeasurement<double> m;
  m.encoder_counts = msg.encoder_counts;
  m.position = double(msg.encoder_counts) * encoder_resolution_rad;
  m.current = msg.current_a;
  return m;
}

/// The controller's answer; utime, seq and compute time are the loop's.
inline void dcm_fill_command(double voltage_v, double velocity_estimate_rad_s,
                             double friction_estimate_nm, bool fault, DcmCommandMessage& cmd) {
  cmd.voltage_v = voltage_v;
  cmd.velocity_estimate_rad_s = velocity_estimate_rad_s;
  cmd.friction_estimate_nm = friction_estimate_nm;
  cmd.fault = fault;
}

/// A voltage the plant may apply: finite and within the bridge's supply (beyond it
/// refused, not clipped).
inline bool command_usable(const DcmCommandMessage& c, double supply_voltage) {
  return std::isfinite(c.voltage_v) && std::fabs(c.voltage_v) <= supply_voltage;
}

}  // namespace ehctl::bridge
