#pragma once
/// @file
/// The two centroid algorithms of piecewise-linear Mamdani aggregates: the general
/// exact one (exact_centroid.hpp) and the closed form for partitions
/// (partition_centroid.hpp). Curved aggregates: defuzzify.hpp.
#include "ehctl/control/fuzzy/exact_centroid.hpp"
#include "ehctl/control/fuzzy/partition_centroid.hpp"
