#pragma once
/// @file Umbrella header for ehctl/identification: offline friction fits.
/// Setup-time code: these functions allocate; call them before the control loop.
#include "ehctl/identification/four_line_fit.hpp"
#include "ehctl/identification/least_squares.hpp"
#include "ehctl/identification/lugre_dynamic_fit.hpp"
#include "ehctl/identification/lugre_steady_fit.hpp"
