#pragma once
/// @file Umbrella header for ehctl/estimation.
#include "ehctl/estimation/kalman_filter.hpp"
#include "ehctl/estimation/pedal_stroke_filter.hpp"
#include "ehctl/estimation/steady_state_kalman.hpp"
