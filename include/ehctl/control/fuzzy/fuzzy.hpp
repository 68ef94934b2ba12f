#pragma once
/// @file Umbrella header: the Mamdani / Sugeno fuzzy engine (ehctl::control::fuzzy).
#include "ehctl/control/fuzzy/centroid.hpp"
#include "ehctl/control/fuzzy/defuzzify.hpp"
#include "ehctl/control/fuzzy/engine.hpp"
#include "ehctl/control/fuzzy/norms.hpp"
#include "ehctl/control/fuzzy/partition_engine.hpp"
#include "ehctl/control/fuzzy/partition_rules.hpp"
#include "ehctl/control/fuzzy/rule.hpp"
#include "ehctl/control/fuzzy/sugeno.hpp"
#include "ehctl/control/fuzzy/term.hpp"
#include "ehctl/control/fuzzy/term_bounds.hpp"
#include "ehctl/control/fuzzy/variable.hpp"
