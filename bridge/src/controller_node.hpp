#pragma once
/// @file
/// The ECU side of the bridge: EhbPressureController<float> (as on paper A's DSP)
/// behind LCM. One accepted sensor message → one command echoing its seq and utime.
#include <cstdint>
#include <vector>

#include "ehctl_lcm/lcmt_ehctl_actuator_command.hpp"
#include "ehctl_lcm/lcmt_ehctl_controller_status.hpp"
#include "ehctl_lcm/lcmt_ehctl_sensors.hpp"
#include "lcm_interface.hpp"
#include "message_gate.hpp"
#include "sim/ehb_scenario.hpp"

namespace ehctl::bridge {

class ControllerNode {
 public:
  using Chain = control::EhbPressureController<float>;

  /// Subscribes to the sensor channel of `lcm`. Throws cli::InputError for invalid
  /// parameters.
  ControllerNode(LcmInterface& lcm, const sim::EhbScenarioOptions& options);

  /// Publish the controller status (heartbeat).
  void publish_status();

  const RejectCounts& rejected() const { return rejected_; }
  std::int64_t commands_sent() const { return commands_sent_; }
  std::int64_t fault_count() const { return fault_count_; }
  /// Compute time of every step so far [ns] (reserved up front).
  std::vector<double>& compute_times_ns() { return compute_ns_; }

  /// The sample bounds beyond which a message is out of range (safe command).
  bool sample_in_range(const ehctl_lcm::lcmt_ehctl_sensors& m) const;

 private:
  void on_sensors(const void* data, int size);

  LcmInterface& lcm_;
  sim::EhbScenarioOptions options_;
  Chain chain_;
  Chain::State state_;
  IncreasingSequence sequence_;
  RejectCounts rejected_;
  std::int64_t commands_sent_ = 0, fault_count_ = 0, last_utime_ = 0;
  bool last_fault_ = false;
  std::int32_t compute_last_ns_ = 0, compute_max_ns_ = 0;
  double compute_sum_ns_ = 0;
  std::vector<double> compute_ns_;
  std::vector<std::uint8_t> buffer_;
};

}  // namespace ehctl::bridge
