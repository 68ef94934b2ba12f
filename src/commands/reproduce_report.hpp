#pragma once
// Shared by the sections of `ehctl reproduce`: the options and the number formats
// of report.md. Each paper's section lives in its own file.
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>

#include "parameters.hpp"
#include "sim/ehb_scenario.hpp"
#include "sim/ehs_scenario.hpp"

namespace ehctl::cli {

struct ReproduceOptions {
  std::string which;
  std::string out;
  ParamOptions params;
  std::uint64_t seed = 1;
  std::string seeds = "1-20";  ///< EHB: the figures are mean ± SE over these seeds
  std::uint64_t sweep_seeds = 20;  ///< EHB: the float table's seed sweep, seeds 1..sweep_seeds
  bool plots = true;
};

/// printf-formatted value, "n/a" when not finite.
std::string fmt(double value, const char* format = "%.3f");
/// "81.7 %": how much lower `with` is than `without`.
std::string percent_lower(double with, double without);
/// "+1.2 %": signed relative error of `recovered` against `truth`.
std::string pct(double recovered, double truth);

/// `base` set up for one run of the EHB tables: scenario, compensation on/off,
/// controller, scalar, and the plant's true friction times `scale`.
sim::EhbScenarioOptions ehb_run_options(sim::EhbScenarioOptions base, const std::string& scenario,
                                        bool comp, control::EhbControllerType type,
                                        sim::Scalar scalar, double scale = 1.0);

/// Paper A (EHB): Figs. 16–18 and the robustness and float tables.
void reproduce_ehb(const ReproduceOptions& opt, const std::filesystem::path& dir, std::ostream& md);
/// Paper A's DSP runs the controller on float: float against double, beside the
/// metrics' own sensitivity (double with the plant perturbed at float's resolution)
/// and the same comparison with a DAQ that does not quantise.
void reproduce_ehb_float(const sim::EhbScenarioOptions& base, std::uint64_t sweep_seeds,
                         std::ostream& md);
/// Paper A §2: the operating modes (regenerative blending, booster, fail-safe).
void reproduce_ehb_modes(const sim::EhbScenarioOptions& base, const std::filesystem::path& dir,
                         std::ostream& md);
/// Paper B (EHS): the identification section, Table 3 and the conclusions.
void reproduce_ehs(const ReproduceOptions& opt, const std::filesystem::path& dir, std::ostream& md);
/// Paper B §3.2 / paper A §5.2 identification on the simulated rig.
void reproduce_ehs_identification(const ReproduceOptions& opt, const std::filesystem::path& dir,
                                  std::ostream& md, const EhsParameters& values,
                                  const sim::EhsScenarioOptions& base);

}  // namespace ehctl::cli
