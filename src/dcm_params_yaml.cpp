#include "dcm_params_yaml.hpp"

#include <string>

#include "param_schema.hpp"

namespace ehctl::cli {

sim::DcmScenarioOptions DcmParameters::scenario_options() const {
  sim::DcmScenarioOptions o = options;
  // The controller's model of the motor (R, k, U_max) follows the plant as set; the
  // gains stay controller.* parameters.
  o.controller.set_plant_model(o.plant);
  return o;
}

std::vector<std::string> dcm_parameter_header() {
  return {
      "ehctl parameter file: DC-motor position servo (the library's toy third plant).",
      "SI units: V, Ohm, H, N*m/A, kg*m^2, rad, rad/s, A, s. The motor's figures are of a",
      "25 mm, 20 W graphite-brush motor with a 24 V winding as catalogues list them; the",
      "load, friction, sensors and gains are chosen and say why",
      "(include/ehctl/plant/dcm_params.hpp, dcm_plant.hpp, dcm_sensors.hpp,",
      "include/ehctl/control/dcm_controller.hpp).",
      "plant.friction is the shaft's TRUE friction (Tustin, torque vs speed);",
      "plant.friction.scale multiplies it without touching controller.compensator, the",
      "friction the controller compensates (the plant's nominal one).",
  };
}

void register_dcm_parameters(ParamSchema& schema, DcmParameters& params) {
  auto& o = params.options;
  schema.add_section_comment("plant", "DC motor and load inertia (dcm_params.hpp)");
  register_fields(schema, "plant", o.plant);

  schema.add_number("plant.friction.scale", o.friction_scale,
                    "multiplies the true friction only [-] (mismatch studies)");
  register_fields(schema, "plant.friction", o.plant_friction);
  schema.add_section_comment("plant.friction",
                             "TRUE shaft friction torque [N*m] vs speed [rad/s], Tustin "
                             "(dcm_plant.hpp default_dcm_friction)");
  schema.add_validator("plant.friction",
                       [&o] { return check::non_negative(o.friction_scale, "scale"); });

  schema.add_section_comment("sensors", "encoder and current ADC at 1 kHz (dcm_sensors.hpp)");
  register_fields(schema, "sensors", o.sensors);

  schema.add_section_comment("controller",
                             "cascaded position controller (dcm_controller.hpp). Its model of "
                             "the motor (R, k, U_max) follows plant.*; these are its gains");
  register_fields(schema, "controller", o.controller);
  schema.add_section_comment("controller.compensator",
                             "estimated friction torque [N*m] vs speed [rad/s], Tustin: the "
                             "plant's nominal");
}

}  // namespace ehctl::cli
