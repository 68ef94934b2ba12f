#pragma once
/// @file Umbrella header for ehctl/control: PID, sliding mode, the pressure map, the
/// fuzzy engine and the EHB / EHS controller chains and the DC-motor servo's
/// position controller built on them.
#include "ehctl/control/brake_blending.hpp"
#include "ehctl/control/ehb_booster.hpp"
#include "ehctl/control/control_output.hpp"
#include "ehctl/control/dcm_controller.hpp"
#include "ehctl/control/ehb_pressure_controller.hpp"
#include "ehctl/control/ehs_force_controller.hpp"
#include "ehctl/control/ehs_force_smc.hpp"
#include "ehctl/control/fuzzy/fuzzy.hpp"
#include "ehctl/control/fuzzy_friction_controller.hpp"
#include "ehctl/control/pid.hpp"
#include "ehctl/control/pressure_map.hpp"
#include "ehctl/control/rest_compensation.hpp"
#include "ehctl/control/sliding_mode.hpp"
