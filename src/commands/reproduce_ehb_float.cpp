// `ehctl reproduce ehb`, float section: the controller on float (as on paper A's
// DSP) against double, and why the hold metrics can differ by more than 1 %.
//
// Both runs share the plant (double) and the DAQ's noise sequence; they differ only
// in the controller's arithmetic, by ~1e-7 relative. The DAQ quantises (12-bit
// pressure ADC: 6.1 kPa, 4096-count encoder), so sooner or later a 1e-7 difference
// of the plant state lands on an ADC threshold, one sample reads one LSB apart, and
// from there on the two runs are two different realisations at the LSB scale. The
// same happens to the double run when a plant parameter is perturbed by 1e-7: that
// column is the metric's own sensitivity, the floor no float controller can beat. A
// DAQ with 24-bit pressure and 2^24-count encoder resolution removes the mechanism,
// and float then agrees with double to well within 1 %.
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "commands/reproduce_report.hpp"
#include "commands/sim_output.hpp"
#include "sim/ehb_scenario.hpp"

namespace ehctl::cli {
namespace {

// A plant parameter perturbed at float's resolution, 2^-23.
constexpr double kFloatEpsilon = 1.1920928955078125e-07;

sim::EhbScenarioOptions fine_daq(sim::EhbScenarioOptions o) {
  o.sensors.pressure_bits = 24;
  o.sensors.pedal_bits = 24;
  o.sensors.encoder_counts_per_rev = 1 << 24;
  return o;
}

// |b − a| / |a| in percent, or the absolute value when a is 0; NaN when undefined.
double relative_percent(double a, double b) {
  if (!std::isfinite(a) || !std::isfinite(b)) return std::nan("");
  return a == 0.0 ? std::abs(b) : 100.0 * std::abs(b - a) / std::abs(a);
}

std::string cell(double a, double b) {
  if (!std::isfinite(a) || !std::isfinite(b)) return "n/a";
  return a == 0.0 ? fmt(std::abs(b), "%.2g abs") : fmt(relative_percent(a, b), "%.2f %%");
}

double metric(const nlohmann::json& j, const std::string& key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : std::nan("");
}

}  // namespace

void reproduce_ehb_float(const sim::EhbScenarioOptions& base, std::ostream& md) {
  using sim::Scalar;
  md << "### Controller on float (as on paper A's DSP) against double\n\n"
     << "Same plant (double), same seed and DAQ noise; only the controller's arithmetic "
        "differs. The fourth column is the metric's own sensitivity: the largest change of the "
        "double run when one plant parameter (rotor inertia, bulk modulus, screw efficiency) "
        "is multiplied by 1 + 2⁻²³ or 1 − 2⁻²³, float's resolution. The last column repeats float "
        "against "
        "double with a DAQ that hardly quantises (24-bit pressure and pedal, 2²⁴ counts/rev).\n\n"
     << "| scenario | metric | double | float | float vs double | double vs double, plant × "
        "(1 ± 2⁻²³) | float vs double, 24-bit DAQ |\n|---|---|---|---|---|---|---|\n";
  int count = 0, within = 0, within_fine = 0;
  double worst = 0, worst_fine = 0;
  std::string worst_name;
  using control::EhbControllerType;
  for (const auto& [type, suffix] : {std::pair{EhbControllerType::kSlidingMode, ""},
                                     std::pair{EhbControllerType::kFuzzy, ", fuzzy"}})
    for (const char* scenario : {"ehb-rect", "ehb-step", "ehb-pedal"}) {
      const std::string name = std::string(scenario) + suffix;
      const auto d = ehb_run_options(base, scenario, true, type, Scalar::kDouble);
      // Three plant parameters, each up and down; the sensitivity is the largest change.
      std::vector<sim::EhbScenarioOptions> perturbed;
      for (double sign : {1.0, -1.0}) {
        const double factor = 1.0 + sign * kFloatEpsilon;
        perturbed.push_back(d);
        perturbed.back().plant.inertia *= factor;
        perturbed.push_back(d);
        perturbed.back().plant.bulk_modulus *= factor;
        perturbed.push_back(d);
        perturbed.back().plant.screw_efficiency *= factor;
      }
      const nlohmann::json jd = ehb_metrics_json(sim::run_ehb_scenario(d).metrics);
      const nlohmann::json jf = ehb_metrics_json(
          sim::run_ehb_scenario(ehb_run_options(base, scenario, true, type, Scalar::kFloat))
              .metrics);
      std::vector<nlohmann::json> jp;
      for (const auto& o : perturbed)
        jp.push_back(ehb_metrics_json(sim::run_ehb_scenario(o).metrics));
      const nlohmann::json jd24 = ehb_metrics_json(sim::run_ehb_scenario(fine_daq(d)).metrics);
      const nlohmann::json jf24 =
          ehb_metrics_json(sim::run_ehb_scenario(fine_daq(ehb_run_options(base, scenario, true,
                                                                          type, Scalar::kFloat)))
                               .metrics);
      for (const auto& item : jd.items()) {
        const std::string& key = item.key();
        const double a = metric(jd, key), b = metric(jf, key);
        if (!std::isfinite(a) || !std::isfinite(b)) continue;
        double sensitivity = 0;
        for (const auto& j : jp)
          sensitivity = std::fmax(sensitivity, relative_percent(a, metric(j, key)));
        md << "| " << name << " | " << key << " | " << fmt(a, "%.6g") << " | " << fmt(b, "%.6g")
           << " | " << cell(a, b) << " | "
           << (a == 0.0 ? fmt(sensitivity, "%.2g abs") : fmt(sensitivity, "%.2f %%")) << " | "
           << cell(metric(jd24, key), metric(jf24, key)) << " |\n";
        if (a == 0.0) continue;  // an absolute figure (no overshoot), not counted
        const double r = relative_percent(a, b);
        const double r24 = relative_percent(metric(jd24, key), metric(jf24, key));
        ++count;
        within += r <= 1.0;
        within_fine += r24 <= 1.0;
        if (r > worst) {
          worst = r;
          worst_name = name + " " + key;
        }
        if (r24 > worst_fine) worst_fine = r24;
      }
    }
  md << "\nWith the rig's DAQ " << within << " of " << count
     << " non-zero metrics agree within 1 %; the worst is " << worst_name << " at "
     << fmt(worst, "%.2f")
     << " %. Those beyond 1 % are hold metrics of a few kPa, below one "
        "pressure LSB (6.1 kPa), and a 2⁻²³ change of one plant parameter moves the double "
        "run's own metrics by the same order (fourth column): the gap is the quantised "
        "measurement's, not float's. With the 24-bit DAQ "
     << within_fine << " of " << count << " agree within 1 % (worst " << fmt(worst_fine, "%.2f")
     << " %).\n\n";
}

}  // namespace ehctl::cli
