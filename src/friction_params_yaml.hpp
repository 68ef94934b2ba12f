#pragma once
/// @file
/// The `friction:` section of the parameter file ↔ the friction models' C++ Params.
/// Defaults are the Params defaults (paper B Table 2); values are magnitudes and the
/// branch (positive: v > 0, negative: v < 0) gives the sign.

#include <string>
#include <vector>

#include "ehctl/friction/coulomb_viscous.hpp"
#include "ehctl/friction/four_line.hpp"
#include "ehctl/friction/lugre.hpp"
#include "ehctl/friction/tustin.hpp"

namespace ehctl::cli {

class ParamSchema;

/// Every friction model's parameters, in double (the tool computes in double).
struct FrictionParameters {
  friction::CoulombViscousd::Params coulomb_viscous{};
  friction::Tustind::Params tustin{};
  friction::FourLined::Params four_line{};
  friction::LugreParams<double> lugre{};  ///< also lugre-steady's (σ0, σ1 unused there)
};

/// Register the keys "friction.<model>.<branch>.<field>", their comments and the
/// models' validate() calls. `params` must outlive `schema`.
void register_friction_parameters(ParamSchema& schema, FrictionParameters& params);

/// Header comment lines of a file holding the friction section.
std::vector<std::string> friction_parameter_header();

}  // namespace ehctl::cli
