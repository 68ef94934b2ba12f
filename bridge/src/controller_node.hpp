#pragma once
/// @file
/// The ECU side of the bridge: EhbPressureController<float> (as on paper A's DSP)
/// behind LCM. One accepted sensor message → one command echoing its seq and utime.
#include "ehctl_lcm/lcmt_ehctl_actuator_command.hpp"
#include "ehctl_lcm/lcmt_ehctl_sensors.hpp"
#include "controller_loop.hpp"
#include "sim/ehb_scenario.hpp"

namespace ehctl::bridge {

class ControllerNode final : public ControllerLoop {
 public:
  using Chain = control::EhbPressureController<float>;

  /// Subscribes to the sensor channel of `lcm`. Throws cli::InputError for invalid
  /// parameters.
  ControllerNode(LcmInterface& lcm, const sim::EhbScenarioOptions& options);

  /// The sample bounds beyond which a message is out of range (safe command).
  bool sample_in_range(const ehctl_lcm::lcmt_ehctl_sensors& m) const;

 private:
  void compute(const ehctl_lcm::lcmt_ehctl_sensors& m, ehctl_lcm::lcmt_ehctl_actuator_command& cmd);

  sim::EhbScenarioOptions options_;
  Chain chain_;
  Chain::State state_;
};

/// The bounds of ControllerNode::sample_in_range (the PIL adapter checks the same).
bool ehb_sample_in_range(const ehctl_lcm::lcmt_ehctl_sensors& m,
                         const plant::EhbSensorParams<double>& sensors);

}  // namespace ehctl::bridge
