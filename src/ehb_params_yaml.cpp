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
      "plant.friction is the plant's TRUE friction (torque vs piston speed), of the family",
      "plant.friction.model: lugre-load-ripple (default: LuGre with pressure-dependent",
      "levels and a ball-screw position ripple, plant.friction.loaded_lugre.*) or tustin",
      "(plant.friction.positive/negative: paper A's curve, the ablation a four-line fit can",
      "match); plant.friction.scale multiplies it. The controller never sees it: its four",
      "lines come from --compensator FILE or from the rig identification (identification.*,",
      "`ehctl identify rig ehb`), run first and cached.",
  };
}

void register_ehb_parameters(ParamSchema& schema, EhbParameters& params) {
  auto& o = params.options;
  schema.add_section_comment("plant", "EHB plant, paper A section 3.1");
  register_fields(schema, "plant", o.plant);

  schema.add_number("plant.friction.scale", o.friction_scale,
                    "multiplies the true friction only [-] (mismatch studies)");
  schema.add_choice(
      "plant.friction.model", {"lugre-load-ripple", "tustin"},
      [&o] { return std::string(sim::kEhbFrictionModelNames[static_cast<int>(o.friction_model)]); },
      [&o](const std::string& text) {
        o.friction_model =
            text == "tustin" ? sim::EhbFrictionModel::kTustin : sim::EhbFrictionModel::kLugreLoadRipple;
      },
      "true friction family [-]: lugre-load-ripple (loaded_lugre.*) or tustin (positive/negative, "
      "the ablation)");
  register_fields(schema, "plant.friction", o.plant_friction);
  schema.add_section_comment("plant.friction",
                             "true actuator friction torque [N*m] vs piston speed [m/s]; the "
                             "Tustin keys (paper A eq. 22) are the tustin family's");
  register_fields(schema, "plant.friction.loaded_lugre", o.actuator_friction);
  schema.add_section_comment(
      "plant.friction.loaded_lugre",
      "lugre-load-ripple family: LuGre levels at zero load [N*m, m/s, m]; load.* per Pa of "
      "master pressure [N*m/Pa]; ripple over the piston stroke [N*m, m] "
      "(sources: plant/ehb_actuator_friction.hpp)");
  schema.add_validator("plant.friction",
                       [&o] { return check::non_negative(o.friction_scale, "scale"); });

  schema.add_section_comment("sensors", "DAQ emulation at 1 kHz (ehb_sensors.hpp)");
  register_fields(schema, "sensors", o.sensors);

  schema.add_section_comment("controller",
                             "ECU chain, paper A Fig. 6; SMC gains from design_smc (smc_design.hpp)");
  register_fields(schema, "controller", o.controller);
  schema.add_bool("controller.identify_map", o.identify_map,
                  "measure controller.map on the plant (ehctl identify ps-curve); false: "
                  "its idle_stroke, a, b as given [-]");
  schema.add_section_comment("identification",
                             "paper A 5.2 friction sweep on the simulated rig (vented master "
                             "cylinder, PI velocity loop, rig sensors only)");
  register_fields(schema, "identification", o.identification);
  schema.add_section_comment("scenario",
                             "the mode scenarios ehb-boost, ehb-regen, ehb-failsafe "
                             "(src/sim/ehb_mode_scenarios.cpp)");
  register_fields(schema, "scenario", o.modes);
}

}  // namespace ehctl::cli
