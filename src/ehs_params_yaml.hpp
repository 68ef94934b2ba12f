#pragma once
/// @file
/// The EHS parameter set (`ehctl params ehs`, `ehctl sim ehs-*`, `ehctl reproduce ehs`):
/// plant, true friction, sensors and controllers, as the keys `plant.*`, `sensors.*`,
/// `controller.*`, `identification.*`. Keys, defaults, units and sources are the
/// Params' field lists; this file adds the section comments and the host's own values.

#include <string>
#include <vector>

#include "sim/ehs_identification.hpp"
#include "sim/ehs_scenario.hpp"

namespace ehctl::cli {

class ParamSchema;

struct EhsParameters {
  sim::EhsScenarioOptions options{};
  /// Identification loop settings (`identification.*`); plant, friction and sensors
  /// are taken from the fields above.
  sim::EhsIdentificationOptions identification{};

  /// The scenario options, the controllers' model of the rig derived from the plant.
  sim::EhsScenarioOptions scenario_options() const;
  /// The identification experiment options (plant, friction, sensors of this set).
  sim::EhsIdentificationOptions identification_options() const;
};

void register_ehs_parameters(ParamSchema& schema, EhsParameters& params);
std::vector<std::string> ehs_parameter_header();

}  // namespace ehctl::cli
