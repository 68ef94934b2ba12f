#pragma once
// The LCM message types each HIL node decodes from the bus: the one list the decoder
// harnesses use (rename or add a type here, nowhere else).
#include <tuple>

#include "ehctl_lcm/lcmt_controller_status.hpp"
#include "ehctl_lcm/lcmt_dcm_command.hpp"
#include "ehctl_lcm/lcmt_dcm_plant_status.hpp"
#include "ehctl_lcm/lcmt_dcm_sensors.hpp"
#include "ehctl_lcm/lcmt_ehb_command.hpp"
#include "ehctl_lcm/lcmt_ehb_plant_status.hpp"
#include "ehctl_lcm/lcmt_ehb_sensors.hpp"
#include "ehctl_lcm/lcmt_ehs_command.hpp"
#include "ehctl_lcm/lcmt_ehs_plant_status.hpp"
#include "ehctl_lcm/lcmt_ehs_sensors.hpp"

namespace ehctl::fuzz {

/// What plant_node reads: the plants' commands and the controller's heartbeat.
using PlantNodeMessages =
    std::tuple<ehctl_lcm::lcmt_ehb_command, ehctl_lcm::lcmt_ehs_command,
               ehctl_lcm::lcmt_dcm_command, ehctl_lcm::lcmt_controller_status>;
/// What controller_node reads: the plants' sensor samples and plant statuses.
using ControllerNodeMessages =
    std::tuple<ehctl_lcm::lcmt_ehb_sensors, ehctl_lcm::lcmt_ehs_sensors,
               ehctl_lcm::lcmt_dcm_sensors, ehctl_lcm::lcmt_ehb_plant_status,
               ehctl_lcm::lcmt_ehs_plant_status, ehctl_lcm::lcmt_dcm_plant_status>;

}  // namespace ehctl::fuzz
