#include "ehb_params_yaml.hpp"

#include <cmath>
#include <string>

#include "param_schema.hpp"

namespace ehctl::cli {

std::vector<std::string> ehb_parameter_header() {
  return {
      "ehctl parameter file: electro-hydraulic brake (paper A: Yong, Gao, Ding, He 2017).",
      "SI units: m, m^2, m^3, Pa, N*m, kg*m^2, rad/s, s. Paper A's Table 1 is lost; every",
      "value is chosen for a mid-size passenger car and says why (see",
      "include/ehctl/plant/ehb_params.hpp for the derivations). One lumped circuit stands",
      "for both high-pressure chambers and four wheels, as in the paper.",
      "plant.friction is the plant's TRUE friction (torque vs piston speed);",
      "plant.friction.scale multiplies it without touching the controller's compensator,",
      "which is paper A's four lines least-squares fitted (5 mm/s grid, +-v_max) to",
      "controller.compensator.",
  };
}

void register_ehb_parameters(ParamSchema& schema, EhbParameters& params) {
  auto& o = params.options;
  schema.add_section_comment("plant", "EHB plant, paper A section 3.1");
  register_fields(schema, "plant", o.plant);

  schema.add_number("plant.friction.scale", o.friction_scale,
                    "multiplies the true friction only [-] (mismatch studies)");
  register_fields(schema, "plant.friction", o.plant_friction);
  schema.add_section_comment("plant.friction",
                             "true actuator friction torque [N*m] vs piston speed [m/s], Tustin "
                             "(paper A eq. 22): screw preload + cup seals, ehb_plant.hpp");
  schema.add_validator("plant.friction",
                       [&o] { return check::non_negative(o.friction_scale, "scale"); });

  schema.add_section_comment("sensors", "DAQ emulation at 1 kHz (ehb_sensors.hpp)");
  register_fields(schema, "sensors", o.sensors);

  schema.add_section_comment("controller", "ECU chain, paper A Fig. 6 (tuned, see README)");
  register_fields(schema, "controller", o.controller);
  schema.add_bool("controller.identify_map", o.identify_map,
                  "measure controller.map on the plant (ehctl identify ps-curve); false: "
                  "its idle_stroke, a, b as given [-]");
  schema.add_section_comment("controller.compensator",
                             "nominal friction the four lines are fitted to (paper A 5.2), "
                             "nominal = plant default");
  register_fields(schema, "controller.compensator", o.compensator);
}

}  // namespace ehctl::cli
