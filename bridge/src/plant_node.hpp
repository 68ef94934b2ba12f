#pragma once
/// @file
/// The DAQ side of the bridge: the simulated EHB plant (sim::EhbSimPlant) with the DAQ emulation (EhbSensors,
/// seeded) behind LCM. Per tick k: sample at t_k, publish seq k, apply the command
/// echoing k over [t_k, t_k+1). The loop of `ehctl sim` split at the wire, so that
/// lockstep reproduces it to the last digit.
#include <cstdint>

#include "ehb_lcm.hpp"
#include "ehctl/plant/ehb_failsafe.hpp"
#include "plant_loop.hpp"
#include "sim/ehb_mode_scenarios.hpp"

namespace ehctl::bridge {

struct PlantNodeOptions : PlantLoopOptions {
  sim::EhbScenarioOptions scenario{};
};

class PlantNode final : public PlantLoop {
 public:
  /// Throws cli::InputError for invalid parameters.
  PlantNode(LcmInterface& lcm, const PlantNodeOptions& options);

  plant::EhbMode mode() const { return state_.mode; }
  /// The scenario's metrics (its first pass) so far; ehb-failsafe adds the fail-safe's.
  sim::EhbMetrics metrics() const;

  void publish_sample(std::int64_t k) override;
  void publish_status(std::int64_t k) override;
  const Watchdog& watchdog() const override { return failsafe_state_.watchdog; }

 private:
  void watchdog_changed(bool tripped) override;
  /// The EHB's fail-safe supervisor: a flagged or unusable command counts as none.
  bool supervise(std::int64_t k, bool fresh) override;
  void apply_tick(std::int64_t k, bool fresh) override;
  const char* mode_name() const override { return plant::to_string(state_.mode); }

  PlantNodeOptions options_;
  sim::EhbSimPlant plant_;
  sim::EhbSimPlant::State state_;
  plant::EhbSensors<double> sensors_;
  sim::EhbMetricsAccumulator scoring_;
  plant::EhbFailSafe<double> failsafe_;
  plant::EhbFailSafe<double>::State failsafe_state_;
  plant::EhbFailSafe<double>::Output supervised_{};
  plant::EhbMode working_mode_ = plant::EhbMode::kActive;
  sim::EhbFailSafeScoring failsafe_scoring_;
  EhbPlantStatusMessage status_{};
  std::int64_t scenario_ticks_ = 0;
  // The tick in flight: its reference, true pressure at t_k.
  sim::EhbReference reference_{};
  double t_sample_ = 0, p_true_at_sample_ = 0, p_measured_at_sample_ = 0, rod_force_at_sample_ = 0;
  // Newest valid command.
  double torque_ = 0, p_des_ = 0;
  bool fault_flag_ = false;  // the newest command's fault flag
};

}  // namespace ehctl::bridge
