#include "friction_params_yaml.hpp"

#include <string>
#include <vector>

#include "param_schema.hpp"

namespace ehctl::cli {
namespace {

constexpr const char* kTable2 = "paper B Table 2";

const char* direction_comment(bool positive) {
  return positive ? "used for v > 0" : "used for v < 0 (magnitudes: the force is negative)";
}

std::string table2(const char* what, bool positive) {
  return std::string(kTable2) + " " + what + (positive ? " (v > 0)" : " (v < 0)");
}

}  // namespace

std::vector<std::string> friction_parameter_header() {
  return {
      "ehctl parameter file: friction models (print it with `ehctl params friction`).",
      "SI units: N, m/s, N*s/m, N/m. Every value is a magnitude (>= 0); the branch gives the",
      "sign: 'positive' is used for v > 0, 'negative' for v < 0 (e.g. f_c: 194.73 under",
      "'negative' means F = -194.73 N at small negative speed). Defaults: paper B (Chanbua &",
      "Pinsopon, EHS force control) Table 2; the four lines are the linearisation of the",
      "exponential Tustin model with those levels up to 0.1 m/s. Any subset of keys may be",
      "given; the rest keep these defaults.",
  };
}

void register_friction_parameters(ParamSchema& schema, FrictionParameters& params) {
  schema.add_section_comment("friction", "friction models, by ehctl friction --model name");

  // coulomb-viscous: F = sgn(v)·f_c + f_v·v
  schema.add_section_comment("friction.coulomb_viscous",
                             "--model coulomb-viscous: F = sgn(v)*f_c + f_v*v");
  for (bool positive : {true, false}) {
    auto& b = positive ? params.coulomb_viscous.positive : params.coulomb_viscous.negative;
    const std::string prefix =
        std::string("friction.coulomb_viscous.") + (positive ? "positive" : "negative");
    schema.add_section_comment(prefix, direction_comment(positive));
    schema.add_number(prefix + ".f_c", b.f_c, "Coulomb friction [N], " + table2("F_c", positive));
    schema.add_number(prefix + ".f_v", b.f_v,
                      "viscous coefficient [N*s/m], " + table2("sigma2", positive));
  }
  schema.add_validator("friction.coulomb_viscous",
                       [&params] { return params.coulomb_viscous.validate(); });

  // tustin: F = sgn(v)·[f_c + (f_s − f_c)·s(v)] + f_v·v
  schema.add_section_comment("friction.tustin",
                             "--model tustin: F = sgn(v)*[f_c + (f_s - f_c)*s(v)] + f_v*v");
  schema.add_choice(
      "friction.tustin.shape", {"exponential", "gaussian"},
      [&params] {
        return params.tustin.shape == friction::StribeckShape::kGaussian
                   ? std::string("gaussian")
                   : std::string("exponential");
      },
      [&params](const std::string& value) {
        params.tustin.shape = value == "gaussian" ? friction::StribeckShape::kGaussian
                                                  : friction::StribeckShape::kExponential;
      },
      "Stribeck shape s(v) [-]: exponential exp(-|v|/v_s) (paper A) | gaussian exp(-(v/v_s)^2)");
  for (bool positive : {true, false}) {
    auto& b = positive ? params.tustin.positive : params.tustin.negative;
    const std::string prefix =
        std::string("friction.tustin.") + (positive ? "positive" : "negative");
    schema.add_section_comment(prefix, direction_comment(positive));
    schema.add_number(prefix + ".f_c", b.f_c, "Coulomb friction [N], " + table2("F_c", positive));
    schema.add_number(prefix + ".f_s", b.f_s,
                      "static (breakaway) friction [N], >= f_c, " + table2("F_s", positive));
    schema.add_number(prefix + ".v_s", b.v_s,
                      "Stribeck velocity [m/s], > 0, " + table2("v_s", positive));
    schema.add_number(prefix + ".f_v", b.f_v,
                      "viscous coefficient [N*s/m], " + table2("sigma2", positive));
  }
  schema.add_validator("friction.tustin", [&params] { return params.tustin.validate(); });

  // four-line: two lines per direction through (0+, f_zero), (v_min, f_min), (v_max, f_max)
  schema.add_section_comment(
      "friction.four_line",
      "--model four-line (paper A Fig. 5): lines (0+,f_zero)-(v_min,f_min)-(v_max,f_max)");
  for (bool positive : {true, false}) {
    auto& b = positive ? params.four_line.positive : params.four_line.negative;
    const std::string prefix =
        std::string("friction.four_line.") + (positive ? "positive" : "negative");
    const std::string source =
        std::string("Tustin-derived, ") + kTable2 + (positive ? " (v > 0)" : " (v < 0)");
    schema.add_section_comment(prefix, direction_comment(positive));
    schema.add_number(prefix + ".f_zero", b.f_zero, "friction at 0+ [N] (= F_s), " + source);
    schema.add_number(prefix + ".v_min", b.v_min,
                      "speed of minimum friction v_pm [m/s], > 0, " + source);
    schema.add_number(prefix + ".f_min", b.f_min, "friction at v_min [N], " + source);
    schema.add_number(prefix + ".v_max", b.v_max,
                      "speed of the last point v_pmax [m/s], > v_min, chosen: 0.1 m/s");
    schema.add_number(prefix + ".f_max", b.f_max, "friction at v_max [N], " + source);
  }
  schema.add_validator("friction.four_line", [&params] { return params.four_line.validate(); });

  // lugre (and lugre-steady)
  schema.add_section_comment(
      "friction.lugre",
      "--model lugre (paper B eqs. 1-4) and lugre-steady (sigma0, sigma1 unused)");
  for (bool positive : {true, false}) {
    auto& b = positive ? params.lugre.positive : params.lugre.negative;
    const std::string prefix =
        std::string("friction.lugre.") + (positive ? "positive" : "negative");
    schema.add_section_comment(prefix, direction_comment(positive));
    schema.add_number(prefix + ".f_c", b.f_c,
                      "Coulomb friction F_c [N], " + table2("F_c", positive));
    schema.add_number(prefix + ".f_s", b.f_s,
                      "static friction F_s [N], >= f_c, " + table2("F_s", positive));
    schema.add_number(prefix + ".v_s", b.v_s,
                      "Stribeck velocity [m/s], > 0, " + table2("v_s", positive));
    schema.add_number(prefix + ".sigma0", b.sigma0,
                      "bristle stiffness [N/m], > 0, " + table2("sigma0", positive));
    schema.add_number(prefix + ".sigma1", b.sigma1,
                      "bristle damping [N*s/m], " + table2("sigma1", positive));
    schema.add_number(prefix + ".sigma2", b.sigma2,
                      "viscous coefficient [N*s/m], " + table2("sigma2", positive));
  }
  schema.add_validator("friction.lugre", [&params] { return params.lugre.validate(); });
}

}  // namespace ehctl::cli
