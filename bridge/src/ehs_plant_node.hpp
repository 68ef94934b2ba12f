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
#include "held_command_plant_node.hpp"

namespace ehctl::bridge {

using EhsPlantNodeOptions = ScenarioPlantNodeOptions<sim::EhsScenarioOptions>;

class EhsPlantNode final
    : public HeldCommandPlantNode<EhsPlantNode, sim::EhsScenarioOptions, plant::EhsPlant<double>,
                                  plant::EhsSensors<double>, sim::EhsMetricsAccumulator,
                                  EhsPlantStatusMessage> {
 public:
  /// Throws cli::InputError for invalid parameters.
  EhsPlantNode(LcmInterface& lcm, const EhsPlantNodeOptions& options);

  /// The valve command applied over the last tick [-1..1].
  double applied_valve_command() const { return applied_; }

  void publish_sample(std::int64_t k) override;
  void publish_status(std::int64_t k) override;

  // The pieces HeldCommandPlantNode asks for.
  static std::int64_t scenario_ticks(const sim::EhsScenarioOptions& o);
  static plant::EhsPlant<double> make_plant(const sim::EhsScenarioOptions& o);
  static plant::EhsPlant<double>::State initial_state(const plant::EhsPlant<double>& plant,
                                                      const sim::EhsScenarioOptions& o);
  static void check(const sim::EhsScenarioOptions& o);
};

}  // namespace ehctl::bridge
