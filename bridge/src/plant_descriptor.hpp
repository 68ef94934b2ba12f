#pragma once
/// @file
/// What the bridge knows of one plant, in one value: its name (also its parameter
/// set), scenarios, controllers, LCM channels and types, and the factories of its two
/// nodes. The executables and `--help` read only this table; adding a plant to the
/// bridge means one descriptor (and its node classes and LCM conversions) in
/// plant_descriptor.cpp, nothing else.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "controller_loop.hpp"
#include "node_main.hpp"
#include "plant_loop.hpp"

namespace ehctl::bridge {

struct PlantDescriptor {
  const char* name;         ///< "ehb" | "ehs": the parameter set as well
  const char* description;  ///< one line for --help
  const std::vector<std::string>& (*scenarios)();
  const char* controllers;  ///< as `ehctl sim` takes them, default first
  const char* sensors_channel;
  const char* command_channel;
  const char* status_channel;
  const char* sensors_type;  ///< the generated LCM types (package ehctl_lcm)
  const char* command_type;
  const char* status_type;
  /// The plant node; throws cli::InputError for invalid parameters.
  std::unique_ptr<PlantLoop> (*make_plant)(LcmInterface&, const CommonNodeOptions&,
                                           const PlantLoopOptions&);
  /// The controller node; throws cli::InputError for invalid parameters.
  std::unique_ptr<ControllerLoop> (*make_controller)(LcmInterface&, const CommonNodeOptions&,
                                                     const MessageAuth&);
  /// The plant node's scenario metrics so far, as `ehctl sim` prints them.
  nlohmann::json (*metrics_json)(const PlantLoop&);
};

/// Every plant the bridge serves.
const std::vector<const PlantDescriptor*>& plant_descriptors();
/// The plant whose scenarios hold `scenario`; cli::InputError naming the known ones.
const PlantDescriptor& plant_for_scenario(const std::string& scenario);
/// Every scenario of every plant (--scenario's choices).
std::vector<std::string> all_scenarios();

}  // namespace ehctl::bridge
