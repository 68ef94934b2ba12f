#pragma once
/// @file Umbrella header for ehctl/vehicle: the longitudinal vehicle the brake decelerates
/// and the electric machine's regenerative limit.
#include "ehctl/vehicle/longitudinal.hpp"
#include "ehctl/vehicle/regen_limit.hpp"
