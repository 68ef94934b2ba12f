#pragma once
// The LCM message types each HIL node decodes from the bus: the one list the decoder
// harnesses use (rename or add a type here, nowhere else).
#include <tuple>

#include "ehctl_lcm/lcmt_ehctl_actuator_command.hpp"
#include "ehctl_lcm/lcmt_ehctl_controller_status.hpp"
#include "ehctl_lcm/lcmt_ehctl_ehs_command.hpp"
#include "ehctl_lcm/lcmt_ehctl_ehs_sensors.hpp"
#include "ehctl_lcm/lcmt_ehctl_plant_status.hpp"
#include "ehctl_lcm/lcmt_ehctl_sensors.hpp"

namespace ehctl::fuzz {

/// What plant_node reads: the two plants' commands and the controller's heartbeat.
using PlantNodeMessages =
    std::tuple<ehctl_lcm::lcmt_ehctl_actuator_command, ehctl_lcm::lcmt_ehctl_ehs_command,
               ehctl_lcm::lcmt_ehctl_controller_status>;
/// What controller_node reads: the two plants' sensor samples and the plant status.
using ControllerNodeMessages =
    std::tuple<ehctl_lcm::lcmt_ehctl_sensors, ehctl_lcm::lcmt_ehctl_ehs_sensors,
               ehctl_lcm::lcmt_ehctl_plant_status>;

}  // namespace ehctl::fuzz
