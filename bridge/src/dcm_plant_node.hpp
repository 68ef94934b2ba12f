#pragma once
/// @file
/// The plant side of the bridge for the DC-motor servo: DcmPlant<double> with its
/// sensors (DcmSensors, seeded) behind LCM, on the loop every plant uses (PlantLoop).
/// Per tick k, as `ehctl sim dcm-*`: the angle reference at t_k, the sample, publish
/// seq k (EHCTL_DCM_SENSORS), then the voltage echoing k (EHCTL_DCM_COMMAND) held over
/// [t_k, t_k+1). Fail-safe when the watchdog trips: 0 V across the armature (the
/// bridge shorts it, so the back-EMF brakes the shaft through R).
#include <cstdint>

#include "dcm_lcm.hpp"
#include "plant_loop.hpp"

namespace ehctl::bridge {

struct DcmPlantNodeOptions : PlantLoopOptions {
  sim::DcmScenarioOptions scenario{};
};

class DcmPlantNode final : public PlantLoop {
 public:
  /// Throws cli::InputError for invalid parameters.
  DcmPlantNode(LcmInterface& lcm, const DcmPlantNodeOptions& options);

  bool fail_safe() const { return watchdog_.tripped(); }
  /// The voltage applied over the last tick [V].
  double applied_voltage() const { return applied_; }
  /// The scenario's metrics (its first pass) so far.
  sim::DcmMetrics metrics() const { return scoring_.metrics(); }

  void publish_sample(std::int64_t k) override;
  void publish_status(std::int64_t k) override;

 private:
  void watchdog_changed(bool tripped) override;
  void apply_tick(std::int64_t k, bool fresh) override;
  const char* mode_name() const override { return fail_safe() ? "fail-safe" : "active"; }

  DcmPlantNodeOptions options_;
  plant::DcmPlant<double> plant_;
  plant::DcmPlant<double>::State state_;
  plant::DcmSensors<double> sensors_;
  sim::DcmMetricsAccumulator scoring_;
  DcmPlantStatusMessage status_{};
  std::int64_t scenario_ticks_ = 0;
  double voltage_ = 0;  ///< newest valid command [V]
  double applied_ = 0;  ///< what the plant got over the last tick [V]
};

}  // namespace ehctl::bridge
