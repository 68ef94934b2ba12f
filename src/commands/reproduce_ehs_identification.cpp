// `ehctl reproduce ehs`, identification section: the friction parameters recovered
// by the simulated rig experiments beside the plant's true ones.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "commands/reproduce_report.hpp"
#include "ehctl/friction/lugre_steady.hpp"
#include "commands/sim_output.hpp"
#include "csv.hpp"
#include "errors.hpp"
#include "parameters.hpp"
#include "sim/ehs_identification.hpp"

namespace ehctl::cli {

void reproduce_ehs_identification(const ReproduceOptions& opt, const std::filesystem::path& dir,
                                  std::ostream& md, const EhsParameters& values,
                                  const sim::EhsScenarioOptions& base) {
  // Identification experiments.
  auto id_opt = values.identification_options();
  id_opt.seed = opt.seed;
  const sim::EhsIdentificationResult id = sim::run_ehs_identification(id_opt);
  const auto count = [](const std::vector<int>& flags, int value) {
    return std::count(flags.begin(), flags.end(), value);
  };
  md << "### Identification on the simulated rig (spring unhooked, no load cell)\n\n"
     << "Friction from the force balance (p1 − p2)·A − m·a with the pressure sensors and the "
     << "encoder only; a PI velocity loop with flow feedforward drives the piston. In the "
     << "Stribeck band (≈ 3–19 mm/s) LuGre's σ1 term damps the hydraulic mode (≈ 115 Hz) "
     << "negatively and that loop alone limit-cycles, so the mean friction there lies below "
     << "F_ss. A run whose pressure-force ripple exceeds 1.2 × the noise floor (measured at "
     << "rest: " << fmt(id.ripple_floor, "%.1f") << " N rms) is therefore re-run with a "
     << "damping loop, band-passed load-pressure feedback to the valve (gain "
     << fmt(id_opt.pressure_feedback_gain * 1e3, "%.2g") << "e-3 per N, centre "
     << fmt(id_opt.pressure_feedback_centre, "%.0f") << " Hz, Q "
     << fmt(id_opt.pressure_feedback_q, "%.2g") << "); a run that still ripples is left out. "
     << "Steady state: 17 speeds per direction, 0.5–100 mm/s, " << id_opt.steady_repetitions
     << " runs each from starts spread along the stroke (the friction varies with position, "
     << "and a creeping run sees only millimetres of it), 2.5 s averages after at least "
     << "5 mm of travel; " << count(id.steady_damped, 1) << " of " << id.steady_damped.size()
     << " runs re-run damped, " << count(id.steady_used, 0) << " left out. Dynamic: constant "
     << "accelerations 0.001–0.1 m/s², each direction, plain loop, each run fitted from rest up "
     << "to 3 mm/s (above it the loop limit-cycles). Four lines: ±5…100 mm/s in "
     << "5 mm/s steps, " << id_opt.four_line_repetitions
     << " repetitions from starts spread along the stroke averaged; "
     << id.four_line_damped_runs << " of " << id.four_line_runs << " runs re-run damped, "
     << id.four_line_excluded_runs << " left out, " << id.four_line_v.size()
     << " of 40 speeds fitted (the reference below uses the same speeds).\n\n"
     << "| model | parameter | true (plant) | recovered | error |\n|---|---|---|---|---|\n";
  const auto& truth = base.plant_friction;
  const double scale = base.friction_scale;
  auto lugre_rows = [&](const char* what, const friction::LugreParams<double>& got, bool ok,
                        const std::string& err, bool dynamic_part) {
    if (!ok) {
      md << "| " << what << " | fit failed | | " << err << " | |\n";
      return;
    }
    for (bool positive : {true, false}) {
      const auto& t = positive ? truth.positive : truth.negative;
      const auto& g = positive ? got.positive : got.negative;
      const std::string dir_name = positive ? "+" : "−";
      auto row = [&](const char* name, double tv, double gv, const char* f) {
        md << "| " << what << " | " << name << " (" << dir_name << ") | " << fmt(tv, f) << " | "
           << fmt(gv, f) << " | " << pct(gv, tv) << " |\n";
      };
      if (!dynamic_part) {
        row("F_c [N]", t.f_c * scale, g.f_c, "%.2f");
        row("F_s [N]", t.f_s * scale, g.f_s, "%.2f");
        row("v_s [mm/s]", t.v_s * 1e3, g.v_s * 1e3, "%.3f");
        row("σ2 [N·s/m]", t.sigma2 * scale, g.sigma2, "%.2f");
      } else {
        row("σ0 [N/m]", t.sigma0 * scale, g.sigma0, "%.4g");
        // σ1 is not identifiable from these runs (see the paragraph below the table):
        // the fit's value is shown with the noise bound, not as a recovered parameter.
        const auto& info = positive ? id.sigma1_info_positive : id.sigma1_info_negative;
        md << "| " << what << " | σ1 [N·s/m] (" << dir_name << ") | "
           << fmt(t.sigma1 * scale, "%.4g") << " | not identifiable: fit "
           << fmt(g.sigma1, "%.4g") << ", SE ≥ " << fmt(info.sigma1_bound, "%.0f")
           << " | (" << pct(g.sigma1, t.sigma1 * scale) << ") |\n";
      }
    }
  };
  lugre_rows("LuGre steady", id.lugre_steady, id.lugre_steady_ok, id.lugre_steady_error, false);
  lugre_rows("LuGre dynamic", id.lugre_dynamic, id.lugre_dynamic_ok, id.lugre_dynamic_error, true);
  if (id.four_line_ok) {
    for (bool positive : {true, false}) {
      const auto& t = positive ? id.four_line_true.positive : id.four_line_true.negative;
      const auto& g = positive ? id.four_line.positive : id.four_line.negative;
      const std::string d = positive ? " (+)" : " (−)";
      auto row = [&](const std::string& name, double tv, double gv, const char* f) {
        md << "| four-line | " << name << d << " | " << fmt(tv, f) << " | " << fmt(gv, f) << " | "
           << pct(gv, tv) << " |\n";
      };
      row("f_zero [N]", t.f_zero, g.f_zero, "%.2f");
      row("v_min [mm/s]", t.v_min * 1e3, g.v_min * 1e3, "%.2f");
      row("f_min [N]", t.f_min, g.f_min, "%.2f");
      row("f_max [N]", t.f_max, g.f_max, "%.2f");
    }
  } else {
    md << "| four-line | fit failed | | " << id.four_line_error << " | |\n";
  }
  {
    // Why σ1 is not identified: the same fit on better and better data.
    const auto& pt = id.dynamic_on_plant_truth;
    const auto& nf = id.dynamic_noise_free_sensors;
    auto s1 = [&](const sim::DynamicFit& f, bool positive) {
      if (!f.ok) return std::string("fit failed (") + f.error + ")";
      const double got = positive ? f.params.positive.sigma1 : f.params.negative.sigma1;
      const double tv = (positive ? truth.positive.sigma1 : truth.negative.sigma1) * scale;
      return fmt(got, "%.4g") + " (" + pct(got, tv) + ")";
    };
    const auto& ip = id.sigma1_info_positive;
    const auto& in = id.sigma1_info_negative;
    const double encoder_count = id_opt.sensors.encoder_resolution;
    const sim::DynamicFit rig{id.lugre_dynamic, id.lugre_dynamic_ok, "", 0, 0};
    md << "\n**σ1 is not identifiable from this experiment; σ0 is.** The same σ0/σ1 fit on "
       << "the same runs, with ever worse data. (1) The plant's own velocity and friction "
       << "at the 1 ms samples: σ1 = " << s1(pt, true) << " (+), " << s1(pt, false)
       << " (−) given the plant's true steady part, on the same runs with paper B's LuGre as "
       << "the plant's friction (the seal family's pressure, stroke and speed terms lie "
       << "outside the fitted model): the fit works on perfect data; given "
       << "the rig's steady fit instead (its errors above), "
       << s1(id.dynamic_on_plant_truth_fitted_steady, true) << " / "
       << s1(id.dynamic_on_plant_truth_fitted_steady, false) << ". (2) Noise-free sensors (1 nm encoder, no "
       << "pressure noise) with the ±10 ms differences: " << s1(nf, true) << " / "
       << s1(nf, false) << ": the differences smear the pre-sliding transient that σ1 "
       << "acts in. (3) The rig's pressure sensors, a 1 nm encoder: "
       << s1(id.dynamic_fine_encoder, true) << " / " << s1(id.dynamic_fine_encoder, false)
       << ": the pressure noise scatters σ1. (4) The rig's sensors (10 µm encoder): "
       << s1(rig, true) << " / " << s1(rig, false) << ": the change from (3) is the "
       << "encoder counts' share. The signal is small: ∂F/∂σ1 = ż, so along the " << ip.rows << " / " << in.rows
       << " fitted rows raising σ1 from 1000 to 8000 N·s/m moves the modelled friction by "
       << fmt(ip.change_rms, "%.2g") << " / " << fmt(in.change_rms, "%.2g") << " N rms (peak "
       << fmt(ip.change_peak, "%.2g") << " / " << fmt(in.change_peak, "%.2g")
       << " N), against a fit residual of " << fmt(id.dynamic_rms_positive, "%.2g") << " / "
       << fmt(id.dynamic_rms_negative, "%.2g") << " N rms, a pressure-force noise of "
       << fmt(id.ripple_floor, "%.2g") << " N rms, and σ0 × one encoder count ("
       << fmt(encoder_count * 1e6, "%.3g") << " µm) = "
       << fmt(id.lugre_dynamic.positive.sigma0 * encoder_count, "%.3g") << " / "
       << fmt(id.lugre_dynamic.negative.sigma0 * encoder_count, "%.3g") << " N. In pre-sliding "
       << "ż ≈ v, a few mm/s at most here, and σ1·ż acts like a shift of σ0·z by σ1/σ0 "
       << "(0.5 / 1.7 ms at the plant's values): below the ±10 ms differentiation and one "
       << "encoder count. Even with the velocity exact, the pressure noise alone leaves σ1 a "
       << "standard error of at least " << fmt(ip.sigma1_bound, "%.0f") << " / "
       << fmt(in.sigma1_bound, "%.0f") << " N·s/m (Cramér–Rao, jointly with σ0, white "
       << "noise of the rms measured at rest; the \"SE ≥\" in the table); the "
       << "differentiation and quantisation errors come on top and do not average out over "
       << "repeated runs. The fitted σ1 is reported for reference only: identifying σ1 "
       << "needs a finer measurement of the pre-sliding motion (displacement far below "
       << "10 µm, or a load cell), not more of these runs.\n";
  }
  md << "\nThe four-line reference (\"true\") is the same least-squares fit applied to the "
     << "plant's exact F_ss on the same 5 mm/s grid: paper A §5.2 defines the four lines by "
     << "that fit to the points measured on that grid, so this is what a perfect measurement "
     << "would give, and the error column is the experiment's alone. It is not the curve's "
     << "geometry (paper A Fig. 5: a line from (0+, F(0+)) to the minimum-friction point): with "
     << "only the 5 and 10 mm/s points on the Stribeck flank, f_zero is the extrapolation of "
     << "their secant and v_min a knot, not the minimum. For comparison, the exact curve's "
     << "points:";
  const friction::LugreSteady<double> exact(sim::scaled_lugre(truth, scale));
  for (double sign : {1.0, -1.0}) {
    double v_at_min = 0, f_at_min = 1e300;
    for (int i = 1; i <= 100000; ++i) {
      const double v = sign * 1e-6 * i;  // 1 µm/s steps to 0.1 m/s
      const double f = std::abs(exact.force({}, v));
      if (f < f_at_min) f_at_min = f, v_at_min = std::abs(v);
    }
    md << (sign > 0 ? " (+)" : "; (−)") << " F(0+) = "
       << fmt(std::abs(exact.force({}, sign * 1e-9)), "%.2f") << " N, minimum "
       << fmt(f_at_min, "%.2f") << " N at " << fmt(v_at_min * 1e3, "%.2f")
       << " mm/s, F(100 mm/s) = " << fmt(std::abs(exact.force({}, sign * 0.1)), "%.2f") << " N";
  }
  md << ".\n\n";
  {
    CsvWriter out((dir / "ehs-identification.csv").string(),
                  {"v_m_s", "friction_n", "used", "damped"});
    for (std::size_t i = 0; i < id.steady_v.size(); ++i)
      out.row({id.steady_v[i], id.steady_f[i], double(id.steady_used[i]),
               double(id.steady_damped[i])});
    out.close();
  }
}

}  // namespace ehctl::cli
