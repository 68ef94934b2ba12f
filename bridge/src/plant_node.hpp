#pragma once
/// @file
/// The DAQ side of the bridge: the simulated EHB plant (sim::EhbSimPlant) with the DAQ emulation (EhbSensors,
/// seeded) behind LCM. Per tick k: sample at t_k, publish seq k, apply the command
/// echoing k over [t_k, t_k+1). The loop of `ehctl sim` split at the wire, so that
/// lockstep reproduces it to the last digit.
#include <cstdint>

#include "ehb_lcm.hpp"
#include "plant_loop.hpp"

namespace ehctl::bridge {

struct PlantNodeOptions : PlantLoopOptions {
  sim::EhbScenarioOptions scenario{};
};

class PlantNode final : public PlantLoop {
 public:
  /// Throws cli::InputError for invalid parameters.
  PlantNode(LcmInterface& lcm, const PlantNodeOptions& options);

  plant::EhbMode mode() const { return state_.mode; }
  /// The scenario's metrics (its first pass) so far.
  sim::EhbMetrics metrics() const { return scoring_.metrics(); }

  void publish_sample(std::int64_t k) override;
  void publish_status(std::int64_t k) override;

 private:
  void watchdog_changed(bool tripped) override;
  void apply_tick(std::int64_t k, bool fresh) override;
  const char* mode_name() const override { return plant::to_string(state_.mode); }

  PlantNodeOptions options_;
  sim::EhbSimPlant plant_;
  sim::EhbSimPlant::State state_;
  plant::EhbSensors<double> sensors_;
  sim::EhbMetricsAccumulator scoring_;
  EhbPlantStatusMessage status_{};
  std::int64_t scenario_ticks_ = 0;
  // The tick in flight: its reference, true pressure at t_k.
  sim::EhbReference reference_{};
  double t_sample_ = 0, p_true_at_sample_ = 0, p_measured_at_sample_ = 0;
  // Newest valid command.
  double torque_ = 0, p_des_ = 0;
  bool have_command_ = false;
};

}  // namespace ehctl::bridge
