#pragma once
/// @file
/// The control computer's side of the bridge for paper B's EHS:
/// EhsForceController<float> (the DSP side on float, as the EHB's) behind LCM, built as
/// `ehctl sim ehs-* --scalar float` builds it. One accepted EHCTL_EHS_SENSORS message →
/// one EHCTL_EHS_COMMAND echoing its seq and utime.
#include "controller_loop.hpp"
#include "ehs_lcm.hpp"

namespace ehctl::bridge {

class EhsControllerNode final
    : public ScenarioControllerNode<sim::EhsScenarioOptions, control::EhsForceController<float>> {
 public:
  /// Subscribes to EHCTL_EHS_SENSORS of `lcm`. Throws cli::InputError for invalid
  /// parameters.
  EhsControllerNode(LcmInterface& lcm, const sim::EhsScenarioOptions& options,
                    const MessageAuth& auth = MessageAuth{});

  /// Every value finite and within the transducers' ranges; otherwise the safe
  /// command (valve centre) and the fault flag, the controller's state untouched.
  bool sample_in_range(const EhsSensorsMessage& m) const;

 private:
  void compute(const EhsSensorsMessage& m, EhsCommandMessage& cmd);
};

/// The bounds of EhsControllerNode::sample_in_range (the PIL adapter checks the same).
bool sample_in_sensor_range(const EhsSensorsMessage& m, const sim::EhsScenarioOptions& options);

}  // namespace ehctl::bridge
