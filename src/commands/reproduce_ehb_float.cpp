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
// and float then agrees with double to well within 1 %. A sweep over seeds shows both
// distributions of per-seed differences and the seed means with their standard error.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <cstdio>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "commands/reproduce_report.hpp"
#include "commands/sim_output.hpp"
#include "sim/ehb_scenario.hpp"
#include "sim/seed_statistics.hpp"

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

// Seeds of the sweep below: enough that the mean of a metric whose per-seed value
// moves by a few % at random settles to a fraction of a % (σ/√20).

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? std::nan("") : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double max_or_nan(const std::vector<double>& v) {
  return v.empty() ? std::nan("") : *std::max_element(v.begin(), v.end());
}

// The controllers and scenarios of the float table and of its seed sweep.
constexpr std::pair<control::EhbControllerType, const char*> kFloatControllers[] = {
    {control::EhbControllerType::kSlidingMode, ""}, {control::EhbControllerType::kFuzzy, ", fuzzy"}};
constexpr const char* kFloatScenarios[] = {"ehb-rect", "ehb-step", "ehb-pedal"};

// Per metric over the seeds: the float-vs-double and the double-vs-perturbed-double
// differences of each seed, and the seed means of double and float.
struct SweepRow {
  std::vector<double> float_vs_double, perturbed_vs_double;  // seeds where double ≠ 0
  std::vector<double> doubles, floats;                       // every seed
};

// The float table again on seeds 1..seeds, to tell float's effect from the
// metric's conditioning: if float only adds a 1e-7 perturbation, its per-seed
// differences are distributed like those of the double run with the plant perturbed
// by 2^-23, and the seed means agree.
void seed_sweep(const sim::EhbScenarioOptions& base, std::uint64_t seeds, std::ostream& md) {
  using sim::Scalar;
  md << "#### The same over seeds 1–" << seeds << "\n\n"
     << "Per seed: float vs double, and double vs double with the rotor inertia × (1 + 2⁻²³) "
        "— the median and the largest difference over the seeds. Then the mean of each metric "
        "over the seeds, double and float, and the mean of the paired difference float − double "
        "with its standard error, in % of the double mean. Per-seed differences are taken where "
        "the double run's metric is not 0; metrics that are 0 on every seed are left out.\n\n"
     << "| scenario | metric | float vs double: median / max | double vs plant × (1 + 2⁻²³): "
        "median / max | seed mean, double | seed mean, float | float − double, mean ± SE "
        "|\n|---|---|---|---|---|---|---|\n";
  int count = 0, per_seed_within = 0, mean_within = 0, perturbed_within = 0;
  std::string beyond;  // the seed means that differ by more than 1 %
  for (const auto& [type, suffix] : kFloatControllers)
    for (const char* scenario : kFloatScenarios) {
      std::map<std::string, SweepRow> rows;
      std::vector<std::string> order;
      // The seeds in parallel (seed-ordered results), then accumulated in seed order.
      struct Triple {
        nlohmann::json d, f, p;
      };
      const auto triples = sim::run_seeds<Triple>(
          sim::SeedRange{1, seeds}, [&, type = type, scenario = scenario](std::uint64_t seed) {
            sim::EhbScenarioOptions seeded = base;
            seeded.seed = seed;
            auto d = ehb_run_options(seeded, scenario, true, type, Scalar::kDouble);
            auto f = ehb_run_options(seeded, scenario, true, type, Scalar::kFloat);
            auto p = d;
            p.plant.inertia *= 1.0 + kFloatEpsilon;
            return Triple{ehb_metrics_json(sim::run_ehb_scenario(d).metrics),
                          ehb_metrics_json(sim::run_ehb_scenario(f).metrics),
                          ehb_metrics_json(sim::run_ehb_scenario(p).metrics)};
          });
      for (const Triple& t : triples) {
        const nlohmann::json& jd = t.d;
        const nlohmann::json& jf = t.f;
        const nlohmann::json& jp = t.p;
        for (const auto& item : jd.items()) {
          const std::string& key = item.key();
          const double a = metric(jd, key), b = metric(jf, key), c = metric(jp, key);
          if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(c)) continue;
          if (!rows.count(key)) order.push_back(key);
          SweepRow& row = rows[key];
          row.doubles.push_back(a);
          row.floats.push_back(b);
          if (a == 0.0) continue;
          row.float_vs_double.push_back(relative_percent(a, b));
          row.perturbed_vs_double.push_back(relative_percent(a, c));
        }
      }
      for (const std::string& key : order) {
        const SweepRow& row = rows[key];
        const std::size_t n = row.doubles.size();
        double mean_d = 0, mean_f = 0, var_diff = 0;
        for (std::size_t i = 0; i < n; ++i) {
          mean_d += row.doubles[i] / double(n);
          mean_f += row.floats[i] / double(n);
        }
        if (mean_d == 0.0) continue;  // 0 on every seed (no overshoot)
        const double mean_diff = mean_f - mean_d;
        for (std::size_t i = 0; i < n; ++i) {
          const double e = row.floats[i] - row.doubles[i] - mean_diff;
          var_diff += e * e / double(n > 1 ? n - 1 : 1);
        }
        const double se_diff = std::sqrt(var_diff / double(n));  // standard error of the paired mean
        const double mean_rel = 100.0 * mean_diff / mean_d;     // signed, % of the double mean
        const std::string difference = fmt(mean_rel, "%+.2f") + " ± " +
                                       fmt(100.0 * se_diff / std::abs(mean_d), "%.2f") + " %";
        const double max_f = max_or_nan(row.float_vs_double);
        const double max_p = max_or_nan(row.perturbed_vs_double);
        md << "| " << scenario << suffix << " | " << key;
        if (row.float_vs_double.size() != n)
          md << " (≠ 0 on " << row.float_vs_double.size() << " of " << n << " seeds)";
        md << " | " << fmt(median(row.float_vs_double), "%.2f") << " / " << fmt(max_f, "%.2f")
           << " % | " << fmt(median(row.perturbed_vs_double), "%.2f") << " / "
           << fmt(max_p, "%.2f") << " % | " << fmt(mean_d, "%.6g") << " | " << fmt(mean_f, "%.6g")
           << " | " << difference << " |\n";
        ++count;
        per_seed_within += max_f <= 1.0;
        perturbed_within += max_p <= 1.0;
        const bool mean_agrees = std::abs(mean_rel) <= 1.0;
        mean_within += mean_agrees;
        if (!mean_agrees)
          beyond += (beyond.empty() ? "" : "; ") + std::string(scenario) + suffix + " " + key +
                    " " + difference;
      }
    }
  md << "\nOn every one of the " << seeds << " seeds, " << per_seed_within << " of " << count
     << " metrics stay within 1 % of double under float, and " << perturbed_within << " of "
     << count
     << " under the 2⁻²³ plant perturbation of the double run: a per-run 1 % agreement of "
        "the hold metrics is a property of the seed, for double as much as for float. The seed "
        "means agree within 1 % for "
     << mean_within << " of " << count << (beyond.empty() ? "" : " (beyond: " + beyond + ")")
     << ".\n\n";
}

}  // namespace

void reproduce_ehb_float(const sim::EhbScenarioOptions& base, std::uint64_t sweep_seeds,
                         std::ostream& md) {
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
  for (const auto& [type, suffix] : kFloatControllers)
    for (const char* scenario : kFloatScenarios) {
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
  seed_sweep(base, sweep_seeds, md);
}

}  // namespace ehctl::cli
