#pragma once
/// @file
/// The EHB parameter set (`ehctl params ehb`, `ehctl sim ehb-*`): plant, true
/// friction, sensors and controller, as the keys `plant.*`, `sensors.*`,
/// `controller.*`. Keys, defaults, units and sources are the library Params' field
/// lists; this file adds only the section comments and the host's own values.

#include <string>
#include <vector>

#include "sim/ehb_scenario.hpp"

namespace ehctl::cli {

class ParamSchema;

struct EhbParameters {
  sim::EhbScenarioOptions options{};

  sim::EhbScenarioOptions scenario_options() const { return options; }
};

void register_ehb_parameters(ParamSchema& schema, EhbParameters& params);
std::vector<std::string> ehb_parameter_header();

}  // namespace ehctl::cli
