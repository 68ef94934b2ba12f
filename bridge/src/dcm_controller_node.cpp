#include "dcm_controller_node.hpp"

#include <cmath>

namespace ehctl::bridge {

DcmControllerNode::DcmControllerNode(LcmInterface& lcm, const sim::DcmScenarioOptions& options,
                                     const MessageAuth& auth)
    : ScenarioControllerNode(lcm, options, auth, sim::make_dcm_controller<float>(options)) {
  answer_samples<DcmSensorsMessage, DcmCommandMessage>(
      kDcmSensorsChannel, kDcmCommandChannel,
      [this](const auto& m, auto& cmd) { compute(m, cmd); });
}

bool DcmControllerNode::sample_in_range(const DcmSensorsMessage& m) const {
  // The current within the sensor's range (1 % slack), an angle reference within a
  // million turns (anything beyond is corrupted), the encoder word plausible.
  const double range = options_.sensors.current_range;
  if (!(std::isfinite(m.current_a) && std::fabs(m.current_a) <= 1.01 * range)) return false;
  if (!(std::isfinite(m.position_reference_rad) && std::fabs(m.position_reference_rad) <= 2e6 * kPi<double>))
    return false;
  return plausible_encoder_counts(m.encoder_counts);
}

void DcmControllerNode::compute(const DcmSensorsMessage& m, DcmCommandMessage& cmd) {
  GuardedCommand sent;  // the safe command: 0 V
  if (sample_in_range(m)) {
    const auto sample =
        dcm_from_sensors_message(m, options_.sensors.encoder_resolution());
    auto input = sim::dcm_controller_input<float>(m.position_reference_rad, sample);
    input.dt = float(sim::kDcmTick);
    last_ = controller_.step(state_, input);
    sent = guarded_command(last_);
  }
  dcm_fill_command(sent.command, double(last_.velocity), double(last_.estimate), sent.fault, cmd);
}

}  // namespace ehctl::bridge
