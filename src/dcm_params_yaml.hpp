#pragma once
/// @file
/// The DC-motor servo's parameter set (`ehctl params dcm`, `ehctl sim dcm-*`): plant,
/// true friction, sensors and controller as the keys `plant.*`, `sensors.*`,
/// `controller.*`. Keys, defaults, units and sources are the Params' field lists; this
/// file adds the section comments and the host's own values.

#include <string>
#include <vector>

#include "sim/dcm_scenario.hpp"

namespace ehctl::cli {

class ParamSchema;

struct DcmParameters {
  sim::DcmScenarioOptions options{};

  /// The scenario options, the controller's model of the motor derived from the plant.
  sim::DcmScenarioOptions scenario_options() const;
};

void register_dcm_parameters(ParamSchema& schema, DcmParameters& params);
std::vector<std::string> dcm_parameter_header();

}  // namespace ehctl::cli
