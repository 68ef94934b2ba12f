#pragma once
// Where the EHS controllers' friction compensator comes from: a file written by
// `ehctl identify rig ehs`, or that identification run first (cached), never the
// plant's true friction.
#include <string>

#include "parameters.hpp"
#include "sim/ehs_rig_identification.hpp"
#include "sim/ehs_scenario.hpp"

namespace ehctl::cli {

/// `ehctl identify rig ehs [--params F] [--set K=V]... --out FILE`: writes the
/// `controller.compensator` block (parameter-file format, usable as --params or
/// --compensator).
void identify_rig_ehs(const ParamOptions& params, const std::string& out);

/// The compensator in `file` (its controller.compensator keys; exit 2 naming the file
/// on bad input).
friction::LugreParams<double> read_ehs_compensator(const std::string& file);

/// Sets `options.controller.compensator`: from `compensator_file` if not empty, else
/// from the cached rig identification on the parameter set `params`. Returns where it
/// came from (for the summary).
/// The EHS rig's compensator (identified first, cached) written to `out` as
/// identify rig ehs writes it; returns where it came from.
std::string write_rig_ehs_compensator(const ParamOptions& params, const std::string& out);

std::string use_rig_ehs_compensator(sim::EhsScenarioOptions& options, const ParamOptions& params,
                                    const std::string& compensator_file);

}  // namespace ehctl::cli
