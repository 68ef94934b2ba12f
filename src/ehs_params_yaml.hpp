#pragma once
/// @file
/// The EHS parameter set (`ehctl params ehs`, `ehctl sim ehs-*`, `ehctl reproduce ehs`):
/// plant, true friction, sensors and controllers, as the keys `plant.*`, `sensors.*`,
/// `controller.*`. Defaults are the library's Params defaults (ehs_params.hpp,
/// ehs_sensors.hpp, ehs_force_controller.hpp), whose units and sources the comments repeat.

#include <string>
#include <vector>

#include "sim/ehs_identification.hpp"
#include "sim/ehs_scenario.hpp"

namespace ehctl::cli {

class ParamSchema;

/// The set in double; integer and boolean fields live in doubles so the schema can
/// hold them, and are checked to be whole numbers.
struct EhsParameters {
  sim::EhsScenarioOptions options{};
  double substeps = 20;
  double pressure_bits = 16;
  double spring_connected = 1;
  /// Identification loop settings (`identification.*`); plant, friction and sensors
  /// are taken from the fields above.
  sim::EhsIdentificationOptions identification{};
  double four_line_repetitions = 5;

  /// The scenario options with the integer fields copied in.
  sim::EhsScenarioOptions scenario_options() const;
  /// The identification experiment options (plant, friction, sensors of this set).
  sim::EhsIdentificationOptions identification_options() const;
};

void register_ehs_parameters(ParamSchema& schema, EhsParameters& params);
std::vector<std::string> ehs_parameter_header();

}  // namespace ehctl::cli
