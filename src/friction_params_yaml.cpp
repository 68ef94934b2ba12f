#include "friction_params_yaml.hpp"

#include <string>
#include <vector>

#include "param_schema.hpp"

namespace ehctl::cli {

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
  schema.add_section_comment("friction.coulomb_viscous",
                             "--model coulomb-viscous: F = sgn(v)*f_c + f_v*v");
  register_fields(schema, "friction.coulomb_viscous", params.coulomb_viscous);
  schema.add_section_comment("friction.tustin",
                             "--model tustin: F = sgn(v)*[f_c + (f_s - f_c)*s(v)] + f_v*v, paper B Table 2");
  register_fields(schema, "friction.tustin", params.tustin);
  schema.add_section_comment(
      "friction.four_line",
      "--model four-line (paper A Fig. 5): lines (0+,f_zero)-(v_min,f_min)-(v_max,f_max)");
  register_fields(schema, "friction.four_line", params.four_line);
  schema.add_section_comment(
      "friction.lugre",
      "--model lugre (paper B eqs. 1-4) and lugre-steady (sigma0, sigma1 unused)");
  register_fields(schema, "friction.lugre", params.lugre);
}

}  // namespace ehctl::cli
