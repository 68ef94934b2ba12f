#pragma once
/// @file Umbrella header for ehctl/plant: the EHB (paper A) and EHS (paper B) plants,
/// the DC-motor servo, their parameter sets and sensor models, and the EHB's
/// control-oriented model.
#include "ehctl/plant/adc.hpp"
#include "ehctl/plant/dcm_params.hpp"
#include "ehctl/plant/dcm_plant.hpp"
#include "ehctl/plant/dcm_sensors.hpp"
#include "ehctl/plant/ehb_control_model.hpp"
#include "ehctl/plant/ehb_failsafe.hpp"
#include "ehctl/plant/ehb_params.hpp"
#include "ehctl/plant/ehb_plant.hpp"
#include "ehctl/plant/ehb_sensors.hpp"
#include "ehctl/plant/ehs_params.hpp"
#include "ehctl/plant/ehs_plant.hpp"
#include "ehctl/plant/ehs_sensors.hpp"
