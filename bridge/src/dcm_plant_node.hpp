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
#include "held_command_plant_node.hpp"

namespace ehctl::bridge {

using DcmPlantNodeOptions = ScenarioPlantNodeOptions<sim::DcmScenarioOptions>;

class DcmPlantNode final
    : public HeldCommandPlantNode<DcmPlantNode, sim::DcmScenarioOptions, plant::DcmPlant<double>,
                                  plant::DcmSensors<double>, sim::DcmMetricsAccumulator,
                                  DcmPlantStatusMessage> {
 public:
  /// Throws cli::InputError for invalid parameters.
  DcmPlantNode(LcmInterface& lcm, const DcmPlantNodeOptions& options);

  /// The voltage applied over the last tick [V].
  double applied_voltage() const { return applied_; }

  void publish_sample(std::int64_t k) override;
  void publish_status(std::int64_t k) override;

  // The pieces HeldCommandPlantNode asks for.
  static std::int64_t scenario_ticks(const sim::DcmScenarioOptions& o);
  static plant::DcmPlant<double> make_plant(const sim::DcmScenarioOptions& o);
  static plant::DcmPlant<double>::State initial_state(const plant::DcmPlant<double>& plant,
                                                      const sim::DcmScenarioOptions& o);
  static void check(const sim::DcmScenarioOptions& o);
};

}  // namespace ehctl::bridge
