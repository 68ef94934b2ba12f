#pragma once
// A friction of viscous damping only (no Coulomb level), for plant tests that need a
// linear, analytically solvable load.
#include "ehctl/friction/coulomb_viscous.hpp"

namespace ehctl_test {

/// F = b·v in both directions [N·s/m or N·m·s/rad, as the plant's coordinate].
inline ehctl::friction::CoulombViscous<double> pure_viscous(double b) {
  ehctl::friction::CoulombViscous<double>::Params p;
  p.positive.f_c = p.negative.f_c = 0;
  p.positive.f_v = p.negative.f_v = b;
  return ehctl::friction::CoulombViscous<double>(p);
}

}  // namespace ehctl_test
