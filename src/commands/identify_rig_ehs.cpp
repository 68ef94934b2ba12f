// `ehctl identify rig ehs`: the hook for paper B §3.2's experiments on the EHS rig
// (sim/ehs_identification.hpp); its implementation replaces this file.
#include "commands/identify_rig.hpp"
#include "errors.hpp"

namespace ehctl::cli {

void identify_rig_ehs(const ParamOptions& /*params*/, const std::string& /*out*/) {
  throw RunError("identify rig ehs: not implemented yet (the EHS rig's compensator file)");
}

}  // namespace ehctl::cli
