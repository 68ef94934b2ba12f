#pragma once
/// @file Umbrella header for ehctl/reference.
#include "ehctl/reference/pedal_profile.hpp"
#include "ehctl/reference/rectangular_pulse.hpp"
#include "ehctl/reference/sine.hpp"
#include "ehctl/reference/square.hpp"
#include "ehctl/reference/staircase.hpp"
#include "ehctl/reference/step.hpp"
