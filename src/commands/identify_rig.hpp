#pragma once
// `ehctl identify rig ehb|ehs --out FILE`: the simulated rig's identification
// experiments, with the rig's sensors only, written as the compensator's parameter
// file. One function per plant, each in its own file; identify.cpp dispatches.
#include <string>

#include "parameters.hpp"

namespace ehctl::cli {

/// Paper A §5.2 on the EHB rig (identify_rig_ehb.cpp): keys controller.compensator.*.
void identify_rig_ehb(const ParamOptions& params, const std::string& out);
/// Paper B §3.2 on the EHS rig (ehs_compensator.cpp).
void identify_rig_ehs(const ParamOptions& params, const std::string& out);

}  // namespace ehctl::cli
