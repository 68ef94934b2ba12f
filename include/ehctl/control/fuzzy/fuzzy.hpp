#pragma once
/// @file Umbrella header: the Mamdani fuzzy engine (ehctl::control::fuzzy).
#include "ehctl/control/fuzzy/centroid.hpp"
#include "ehctl/control/fuzzy/engine.hpp"
#include "ehctl/control/fuzzy/norms.hpp"
#include "ehctl/control/fuzzy/rule.hpp"
#include "ehctl/control/fuzzy/term.hpp"
#include "ehctl/control/fuzzy/variable.hpp"
