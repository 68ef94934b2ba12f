#pragma once
/// @file Umbrella header: the whole ehctl library.
#include "ehctl/can/can.hpp"
#include "ehctl/control/control.hpp"
#include "ehctl/core/core.hpp"
#include "ehctl/estimation/estimation.hpp"
#include "ehctl/friction/friction.hpp"
#include "ehctl/identification/identification.hpp"
#include "ehctl/metrics.hpp"
#include "ehctl/plant/plant.hpp"
#include "ehctl/reference/reference.hpp"
#include "ehctl/vehicle/vehicle.hpp"
#include "ehctl/version.hpp"
