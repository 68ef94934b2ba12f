#pragma once
// The EHB compensator parameter file (keys controller.compensator.*): what `ehctl
// identify rig ehb --out` writes and `--compensator FILE` reads (YAML, host tool).
#include <string>
#include <vector>

#include "ehctl/friction/four_line.hpp"

namespace ehctl::cli {

/// The file's text, with `header` lines as comments.
std::string ehb_compensator_yaml(const friction::FourLine<double>::Params& four_line,
                                 const std::vector<std::string>& header);
/// Reads such a file; InputError naming file:line for anything else in it.
friction::FourLine<double>::Params read_ehb_compensator_file(const std::string& path);

}  // namespace ehctl::cli
