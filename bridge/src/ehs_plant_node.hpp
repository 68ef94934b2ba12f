#pragma once
/// @file
/// The DAQ side of the bridge for paper B's EHS: EhsPlant<double> with its DAQ
/// emulation (EhsSensors, seeded) behind LCM, on the loop the EHB plant uses
/// (PlantLoop). Per tick k, as `ehctl sim ehs-*`: the force command at t_k, the DAQ
/// sample, publish seq k (EHCTL_EHS_SENSORS), then the valve command echoing k
/// (EHCTL_EHS_COMMAND) held over [t_k, t_k+1). Fail-safe when the watchdog trips: the
/// valve to centre (closed centre: the cylinder holds its position).
#include <cstdint>

#include "ehs_lcm.hpp"
#include "plant_loop.hpp"

namespace ehctl::bridge {

struct EhsPlantNodeOptions : PlantLoopOptions {
  sim::EhsScenarioOptions scenario{};
};

class EhsPlantNode final : public PlantLoop {
 public:
  /// Throws cli::InputError for invalid parameters.
  EhsPlantNode(LcmInterface& lcm, const EhsPlantNodeOptions& options);

  bool fail_safe() const { return watchdog_.tripped(); }
  /// The valve command applied over the last tick [-1..1].
  double applied_valve_command() const { return applied_; }
  /// The scenario's metrics (its first pass) so far.
  sim::EhsMetrics metrics() const { return scoring_.metrics(); }

  void publish_sample(std::int64_t k) override;
  void publish_status(std::int64_t k) override;

 private:
  void watchdog_changed(bool tripped) override;
  void apply_tick(std::int64_t k, bool fresh) override;
  const char* mode_name() const override { return fail_safe() ? "fail-safe" : "active"; }

  EhsPlantNodeOptions options_;
  plant::EhsPlant<double> plant_;
  plant::EhsPlant<double>::State state_;
  plant::EhsSensors<double> sensors_;
  sim::EhsMetricsAccumulator scoring_;
  EhsPlantStatusMessage status_{};
  std::int64_t scenario_ticks_ = 0;
  double valve_ = 0;    ///< newest valid valve command
  double applied_ = 0;  ///< what the plant got over the last tick
};

}  // namespace ehctl::bridge
