#pragma once
/// @file
/// The EHB parameter set (`ehctl params ehb`, `ehctl sim ehb-*`): plant, true
/// friction, sensors and controller, as the keys `plant.*`, `sensors.*`,
/// `controller.*`. Defaults are the library's Params defaults, whose units and
/// sources the comments repeat.

#include <string>
#include <vector>

#include "sim/ehb_scenario.hpp"

namespace ehctl::cli {

class ParamSchema;

/// The set in double, as the scenario runner takes it; integer fields live in
/// doubles here so the schema can hold them, and are checked to be whole numbers.
struct EhbParameters {
  sim::EhbScenarioOptions options{};
  double substeps = 50;
  double pedal_bits = 12, encoder_counts_per_rev = 4096, pressure_bits = 12;
  double prefill = 1;

  /// The scenario options with the integer fields copied in.
  sim::EhbScenarioOptions scenario_options() const;
};

void register_ehb_parameters(ParamSchema& schema, EhbParameters& params);
std::vector<std::string> ehb_parameter_header();

}  // namespace ehctl::cli
