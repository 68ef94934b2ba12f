#pragma once
/// @file
/// The controller side of the bridge for the DC-motor servo:
/// DcmPositionController<float> (the embedded side on float, as the other plants')
/// behind LCM, built as `ehctl sim dcm-* --scalar float` builds it. One accepted
/// EHCTL_DCM_SENSORS message → one EHCTL_DCM_COMMAND echoing its seq and utime.
#include "controller_loop.hpp"
#include "dcm_lcm.hpp"

namespace ehctl::bridge {

class DcmControllerNode final
    : public ScenarioControllerNode<sim::DcmScenarioOptions, control::DcmPositionController<float>> {
 public:
  /// Subscribes to EHCTL_DCM_SENSORS of `lcm`. Throws cli::InputError for invalid
  /// parameters.
  DcmControllerNode(LcmInterface& lcm, const sim::DcmScenarioOptions& options,
                    const MessageAuth& auth = MessageAuth{});

  /// Every value finite and within the sensors' ranges; otherwise the safe command
  /// (0 V) and the fault flag, the controller's state untouched.
  bool sample_in_range(const DcmSensorsMessage& m) const;

 private:
  void compute(const DcmSensorsMessage& m, DcmCommandMessage& cmd);
};

}  // namespace ehctl::bridge
