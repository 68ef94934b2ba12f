#pragma once
/// @file
/// The ECU side of the bridge: EhbPressureController<float> (as on paper A's DSP)
/// behind LCM. One accepted sensor message → one command echoing its seq and utime.
#include "controller_loop.hpp"
#include "ehb_lcm.hpp"

namespace ehctl::bridge {

class CanEndpoint;

class ControllerNode final : public ControllerLoop {
 public:
  using Chain = control::EhbPressureController<float>;

  /// Subscribes to the sensor channel of `lcm`. Throws cli::InputError for invalid
  /// parameters.
  ControllerNode(LcmInterface& lcm, const sim::EhbScenarioOptions& options,
                 const MessageAuth& auth = MessageAuth{});

  /// The sample bounds beyond which a message is out of range (safe command).
  bool sample_in_range(const EhbSensorsMessage& m) const;

  /// Take the external pressure request from the vehicle's CAN bus (`can`, which
  /// outlives the node) instead of the scenario, and report status there.
  void attach_can(CanEndpoint& can) { can_ = &can; }

 private:
  /// false: no answer (ehb-failsafe's scripted silent controller).
  bool compute(const EhbSensorsMessage& m, EhbCommandMessage& cmd);

  sim::EhbScenarioOptions options_;
  Chain chain_;
  Chain::State state_;
  Chain::Output last_{};  ///< published again (with the safe command) for a rejected sample
  CanEndpoint* can_ = nullptr;
};

/// The bounds of ControllerNode::sample_in_range (the PIL adapter checks the same).
bool sample_in_sensor_range(const EhbSensorsMessage& m, const plant::EhbSensorParams<double>& sensors);

}  // namespace ehctl::bridge
