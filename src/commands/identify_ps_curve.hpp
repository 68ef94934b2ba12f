#pragma once
// `ehctl identify ps-curve [--params F] [--set K=V]... [--out FILE.yaml]`: the P–S
// experiment on the simulated brake (sim/ehb_ps_curve.hpp), printed as the
// controller.map block of the parameter-file format.
#include <string>

#include "parameters.hpp"

namespace ehctl::cli {

void run_identify_ps_curve(const ParamOptions& params, const std::string& out);

}  // namespace ehctl::cli
