#pragma once
// The EHS controllers' friction compensator, from paper B §3.2's experiments on the
// simulated rig (sim/ehs_identification.hpp) and never from the plant's true friction:
// the steady part (F_c, F_s, v_s, σ2) from the constant-velocity runs, σ0 and σ1 from
// the constant-acceleration runs, both from the pressure sensors and the encoder only.
// `ehctl identify rig ehs` writes it; `ehctl sim` and `ehctl reproduce ehs` use it,
// identified once per parameter set and cached by the hash of everything the
// experiments depend on.
#include <cstdint>
#include <string>

#include "ehctl/friction/lugre.hpp"
#include "sim/ehs_identification.hpp"

namespace ehctl::sim {

struct EhsRigCompensator {
  friction::LugreParams<double> lugre{};
  std::size_t steady_runs = 0, steady_damped = 0, steady_left_out = 0;
  double dynamic_rms_positive = 0, dynamic_rms_negative = 0;  // fit residual [N]
  double ripple_floor = 0;                                    // [N rms]
  std::string source;  // "identified" or "cache FILE"
};

/// Runs the steady-state and dynamic experiments (no diagnostics, no four lines) and
/// returns the compensator. Throws cli::RunError if a fit fails.
EhsRigCompensator identify_ehs_rig(EhsIdentificationOptions options);

/// Hex digest of everything identify_ehs_rig() depends on (plant, true friction and
/// its family, sensors, the identification loop, the seed, the experiment version).
std::string ehs_rig_key(const EhsIdentificationOptions& options);

/// identify_ehs_rig() through the cache: `$EHCTL_CACHE_DIR`, else
/// `$XDG_CACHE_HOME/ehctl`, else `$HOME/.cache/ehctl`; no caching if none is set.
/// A cache entry is written atomically (temporary file, then rename).
EhsRigCompensator cached_ehs_rig_compensator(const EhsIdentificationOptions& options);

}  // namespace ehctl::sim
