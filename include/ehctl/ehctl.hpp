#pragma once
/// @file Umbrella header: the whole ehctl library.
#include "ehctl/control/fuzzy/fuzzy.hpp"
#include "ehctl/core/core.hpp"
#include "ehctl/friction/friction.hpp"
#include "ehctl/identification/identification.hpp"
#include "ehctl/version.hpp"
