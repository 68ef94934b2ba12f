#include "ehs_params_yaml.hpp"

#include <cmath>
#include <string>

#include "param_schema.hpp"

namespace ehctl::cli {

sim::EhsScenarioOptions EhsParameters::scenario_options() const {
  sim::EhsScenarioOptions o = options;
  // The controllers' model of the rig (area, SMC model) follows the plant as set; the
  // gains stay controller.* parameters.
  o.controller.set_plant_model(o.plant);
  return o;
}

sim::EhsIdentificationOptions EhsParameters::identification_options() const {
  const sim::EhsScenarioOptions o = scenario_options();
  sim::EhsIdentificationOptions id = identification;
  id.plant = o.plant;
  id.plant_friction = o.plant_friction;
  id.friction_scale = o.friction_scale;
  id.sensors = o.sensors;
  return id;
}

std::vector<std::string> ehs_parameter_header() {
  return {
      "ehctl parameter file: electro-hydraulic force control (paper B: Chanbua, Pinsopon).",
      "SI units: m, m^2, m^3, Pa, N, N/m, kg, s. Paper B gives the pump (11 cc/rev), valve",
      "type, cylinder (bore 0.04 m, rod 0.028 m, stroke 0.5 m), spring (180-220 kN/m),",
      "transducer ranges and Table 2 (LuGre); every other value is chosen and says why",
      "(include/ehctl/plant/ehs_params.hpp, ehs_sensors.hpp).",
      "plant.friction is the plant's TRUE friction (LuGre, paper B Table 2);",
      "plant.friction.scale multiplies it without touching controller.compensator, the",
      "friction model the controllers estimate with (also Table 2: the rig's identified",
      "model; `ehctl reproduce ehs` re-identifies it from simulated experiments).",
  };
}

void register_ehs_parameters(ParamSchema& schema, EhsParameters& params) {
  auto& o = params.options;
  schema.add_section_comment("plant", "EHS rig, paper B section 2 and Table 1");
  register_fields(schema, "plant", o.plant);
  schema.add_section_comment("plant.spring", "load spring, paper B section 2");

  schema.add_number("plant.friction.scale", o.friction_scale,
                    "multiplies the true friction only [-] (mismatch studies)");
  register_fields(schema, "plant.friction", o.plant_friction);
  register_fields(schema, "plant.friction", o.plant.seal_friction);
  schema.add_section_comment("plant.friction",
                             "TRUE piston friction [N] vs piston speed [m/s], LuGre (paper B eqs. "
                             "1-4, Table 2)");
  schema.add_validator("plant.friction",
                       [&o] { return check::positive(o.friction_scale, "scale"); });

  schema.add_section_comment("sensors", "DAQ at 1 kHz (ehs_sensors.hpp)");
  register_fields(schema, "sensors", o.sensors);

  schema.add_section_comment("identification",
                             "rig identification runs, spring unhooked (`ehctl reproduce ehs`)");
  register_fields(schema, "identification", params.identification);
  schema.add_section_comment("identification.damping",
                             "dynamic pressure feedback, used on runs that limit-cycle");

  schema.add_section_comment("controller",
                             "force-control computer, paper B Figs. 10-11 (README). Its model of "
                             "the rig (area, SMC model) follows plant.*; these are its gains");
  register_fields(schema, "controller", o.controller);
  schema.add_section_comment("controller.compensator",
                             "estimated friction [N], LuGre, paper B Table 2 (identified)");
}

}  // namespace ehctl::cli
