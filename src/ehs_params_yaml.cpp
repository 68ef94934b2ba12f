#include "ehs_params_yaml.hpp"

#include <cmath>
#include <string>

#include "param_schema.hpp"

namespace ehctl::cli {
namespace {

void register_lugre(ParamSchema& schema, const std::string& prefix,
                    friction::LugreParams<double>& p, const std::string& source) {
  for (bool positive : {true, false}) {
    auto& b = positive ? p.positive : p.negative;
    const std::string branch = prefix + (positive ? ".positive" : ".negative");
    schema.add_section_comment(branch, positive ? "piston extending (spring compressing), v > 0"
                                                : "piston retracting, v < 0 (magnitudes)");
    schema.add_number(branch + ".f_c", b.f_c, "Coulomb friction F_c [N], " + source);
    schema.add_number(branch + ".f_s", b.f_s, "stiction F_s [N], >= f_c, " + source);
    schema.add_number(branch + ".v_s", b.v_s, "Stribeck velocity v_s [m/s], " + source);
    schema.add_number(branch + ".sigma0", b.sigma0, "bristle stiffness sigma0 [N/m], " + source);
    schema.add_number(branch + ".sigma1", b.sigma1, "bristle damping sigma1 [N*s/m], " + source);
    schema.add_number(branch + ".sigma2", b.sigma2, "viscous sigma2 [N*s/m], " + source);
  }
}

}  // namespace

sim::EhsScenarioOptions EhsParameters::scenario_options() const {
  sim::EhsScenarioOptions o = options;
  o.plant.substeps = static_cast<int>(substeps);
  o.plant.spring_connected = spring_connected != 0;
  o.sensors.pressure_bits = static_cast<int>(pressure_bits);
  // The controllers' model of the rig (area, SMC model) follows the plant as set; the
  // gains stay controller.* parameters.
  o.controller.set_plant_model(o.plant);
  return o;
}

sim::EhsIdentificationOptions EhsParameters::identification_options() const {
  const sim::EhsScenarioOptions o = scenario_options();
  sim::EhsIdentificationOptions id = identification;
  id.four_line_repetitions = static_cast<int>(four_line_repetitions);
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
  auto& p = o.plant;
  const std::string chosen = "chosen (ehs_params.hpp)";
  schema.add_section_comment("plant", "EHS rig, paper B section 2 and Table 1");
  schema.add_number("plant.pump_displacement", p.pump_displacement,
                    "gear pump displacement [m^3/rev]: 11 cc/rev, paper B Table 1");
  schema.add_number("plant.pump_speed", p.pump_speed,
                    "pump speed [rev/s]: 1450 rpm 4-pole motor on 50 Hz, " + chosen);
  schema.add_number("plant.pump_volumetric_efficiency", p.pump_volumetric_efficiency,
                    "volumetric efficiency [-]: gear-pump catalogue value");
  schema.add_number("plant.relief_pressure", p.relief_pressure,
                    "relief cracking pressure [Pa]: 5.4 MPa load needs p_s >= 8.1 MPa, " + chosen);
  schema.add_number("plant.relief_override", p.relief_override,
                    "relief override at full pump flow [Pa]: 3-8 % of setting, " + chosen);
  schema.add_number("plant.supply_volume", p.supply_volume,
                    "supply line volume [m^3]: 1 m of 1/2 in hose, " + chosen);
  schema.add_number("plant.spool_time_constant", p.spool_time_constant,
                    "valve spool lag [s]: -3 dB at 16 Hz, proportional valve, " + chosen);
  schema.add_number("plant.discharge_coefficient", p.discharge_coefficient,
                    "orifice C_d [-]: sharp-edged orifice (Merritt)");
  schema.add_number("plant.area_gradient", p.area_gradient,
                    "orifice area gradient w [m]: full periphery of a 10 mm spool");
  schema.add_number("plant.max_opening", p.max_opening,
                    "spool opening at full command [m]: 16 L/min per land at 1 MPa, " + chosen);
  schema.add_number("plant.oil_density", p.oil_density,
                    "oil density [kg/m^3]: ISO VG 46 at 45 C (paper B: 40-50 C)");
  schema.add_number("plant.orifice_linear_region", p.orifice_linear_region,
                    "orifice regularisation below this drop [Pa]: C1 signed sqrt");
  schema.add_number("plant.tank_pressure", p.tank_pressure, "tank pressure, gauge [Pa]");
  schema.add_number("plant.bore", p.bore, "cylinder bore [m]: paper B Table 1");
  schema.add_number("plant.rod", p.rod, "rod diameter [m]: paper B Table 1 (A = 6.41e-4 m^2)");
  schema.add_number("plant.stroke", p.stroke, "stroke [m]: paper B Table 1");
  schema.add_number("plant.dead_volume", p.dead_volume,
                    "dead volume per chamber [m^3]: hose + ports, " + chosen);
  schema.add_number("plant.bulk_modulus", p.bulk_modulus,
                    "effective bulk modulus [Pa]: oil with hoses and air (Merritt)");
  schema.add_number("plant.leakage", p.leakage,
                    "cross-port leakage C_l [m^3/(s*Pa)]: 0.06 L/min at 5 MPa, " + chosen);
  schema.add_number("plant.mass", p.mass, "moving mass [kg]: rod + piston + fixture, " + chosen);
  schema.add_number("plant.substeps", params.substeps,
                    "RK4 sub-steps per 1 ms tick [-]: fastest mode 5.1e3 1/s (supply line)");
  schema.add_section_comment("plant.spring", "load spring, paper B section 2");
  schema.add_number("plant.spring.connected", params.spring_connected,
                    "spring attached, 1 / 0 [-] (identification runs unhook it)");
  schema.add_number("plant.spring.contact", p.spring_contact,
                    "piston position of first contact [m], 0 = mid-stroke");
  schema.add_number("plant.spring.stiffness_min", p.spring_stiffness_min,
                    "tangent stiffness at contact [N/m]: paper B, 180 kN/m");
  schema.add_number("plant.spring.stiffness_max", p.spring_stiffness_max,
                    "tangent stiffness when compressed [N/m]: paper B, 220 kN/m");
  schema.add_number("plant.spring.full_compression", p.spring_full_compression,
                    "compression at which stiffness reaches max [m]: 4000 N there, " + chosen);
  schema.add_validator("plant", [&params] { return params.scenario_options().plant.validate(); });
  schema.add_validator("plant", [&params] {
    EHCTL_RETURN_IF_ERROR(check_whole_number(params.substeps, 1, 100000, "substeps"));
    return check_whole_number(params.spring_connected, 0, 1, "spring.connected");
  });

  schema.add_section_comment("plant.friction", "TRUE piston friction, LuGre (paper B eqs. 1-4)");
  schema.add_number("plant.friction.scale", o.friction_scale,
                    "multiplies the true friction only [-] (mismatch studies)");
  register_lugre(schema, "plant.friction", o.plant_friction, "paper B Table 2");
  schema.add_validator("plant.friction", [&o] { return o.plant_friction.validate(); });
  schema.add_validator("plant.friction",
                       [&o] { return check::positive(o.friction_scale, "scale"); });

  auto& s = o.sensors;
  schema.add_section_comment("sensors", "DAQ at 1 kHz (ehs_sensors.hpp)");
  schema.add_number("sensors.pressure_range", s.pressure_range,
                    "pressure transducer full scale [Pa]: 0-400 bar, paper B Table 1");
  schema.add_number("sensors.pressure_bits", params.pressure_bits, "DAQ resolution [bit]");
  schema.add_number("sensors.pressure_noise", s.pressure_noise,
                    "pressure noise before quantisation [Pa rms]: 0.025 % FS");
  schema.add_number("sensors.encoder_resolution", s.encoder_resolution,
                    "piston position per encoder count [m]: 1000 P/R x4 on 0.04 m/rev, " + chosen);
  schema.add_number("sensors.load_cell_noise", s.load_cell_noise,
                    "load-cell noise [N rms]: strain-gauge amplifier, " + chosen);
  schema.add_validator("sensors",
                       [&params] { return params.scenario_options().sensors.validate(); });
  schema.add_validator("sensors", [&params] {
    return check_whole_number(params.pressure_bits, 1, 24, "pressure_bits");
  });

  auto& id = params.identification;
  const std::string id_chosen = ", chosen (sim/ehs_identification.hpp)";
  schema.add_section_comment("identification",
                             "rig identification runs, spring unhooked (`ehctl reproduce ehs`)");
  schema.add_section_comment("identification.damping",
                             "dynamic pressure feedback, used on runs that limit-cycle");
  const struct {
    const char* key;
    double& value;
    std::string comment;
  } id_keys[] = {
      {"velocity_kp", id.velocity_kp,
       "PI velocity loop: valve command per velocity error [1/(m/s)]" + id_chosen},
      {"velocity_ki", id.velocity_ki,
       "PI velocity loop: valve command per position error [1/m], ~30 rad/s" + id_chosen},
      {"feedforward", id.feedforward, "orifice-law flow feedforward, 1 on / 0 off [-]"},
      {"damping.gain", id.pressure_feedback_gain,
       "valve command per N of band-passed (p1 - p2)*A [1/N], 0 = off" + id_chosen},
      {"damping.centre", id.pressure_feedback_centre,
       "band-pass centre [Hz]: above the ~115 Hz mode, leads ~73 deg there" + id_chosen},
      {"damping.q", id.pressure_feedback_q, "band-pass quality factor [-]" + id_chosen},
      {"four_line_repetitions", params.four_line_repetitions,
       "runs averaged per four-line speed [-]: paper A section 5.2, five"},
  };
  for (const auto& k : id_keys)
    schema.add_number(std::string("identification.") + k.key, k.value, k.comment);
  schema.add_validator("identification", [&params] {
    const auto& i = params.identification;
    EHCTL_RETURN_IF_ERROR(check::positive(i.velocity_kp, "velocity_kp"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(i.velocity_ki, "velocity_ki"));
    EHCTL_RETURN_IF_ERROR(check_whole_number(i.feedforward, 0, 1, "feedforward"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(i.pressure_feedback_gain, "damping.gain"));
    EHCTL_RETURN_IF_ERROR(check::positive(i.pressure_feedback_q, "damping.q"));
    // Tustin pre-warping needs the centre below the 500 Hz Nyquist frequency.
    if (!(i.pressure_feedback_centre > 0 && i.pressure_feedback_centre < 500))
      return Status::error(StatusCode::kOutOfRange, "damping.centre", "must be in (0, 500) Hz");
    return check_whole_number(params.four_line_repetitions, 1, 1000, "four_line_repetitions");
  });

  auto& k = o.controller;
  const std::string tuned = "tuned against the load cell (ehs_force_controller.hpp)";
  schema.add_section_comment("controller",
                             "force-control computer, paper B Figs. 10-11 (README). Its model of "
                             "the rig (area, SMC model) follows plant.*; these are its gains");
  schema.add_number("controller.velocity_filter", k.velocity_filter,
                    "encoder velocity filter time constant [s]: 5 ms, chosen");
  schema.add_number("controller.rate_feedforward", k.rate_feedforward,
                    "weight of the command-rate feed-forward PID and fuzzy both get [-]: "
                    "1 = the model's opening for C*dF_cmd/dt, 0 = off (paper B has none)");
  schema.add_section_comment("controller.pid", "PID, force error [N] -> valve command [-]");
  schema.add_number("controller.pid.kp", k.pid.kp,
                    "proportional gain [1/N]: about half Ziegler-Nichols' 4.8e-4");
  schema.add_number("controller.pid.ki", k.pid.ki,
                    "integral gain [1/(N*s)]: well below Ziegler-Nichols' 0.048 (README)");
  schema.add_number("controller.pid.kd", k.pid.kd, "derivative gain [s/N]: 0, PI as tuned");
  schema.add_number("controller.pid.derivative_filter", k.pid.derivative_filter,
                    "derivative filter time constant [s]: 2 ms, chosen");
  schema.add_number("controller.pid.tracking_time", k.pid.tracking_time,
                    "back-calculation anti-windup time constant [s]: 50 ms, chosen");
  schema.add_section_comment("controller.fuzzy",
                             "two-module fuzzy (fuzzy_friction_controller.hpp: rule tables)");
  schema.add_number("controller.fuzzy.error_scale", k.fuzzy.error_scale,
                    "E, error at universe edge [N]: " + tuned);
  schema.add_number("controller.fuzzy.friction_scale", k.fuzzy.friction_scale,
                    "E_f, friction estimate at universe edge [N]: = E, so m ~ (e + F^)/E");
  schema.add_number("controller.fuzzy.error_rate_scale", k.fuzzy.error_rate_scale,
                    "E_d, error rate at universe edge [N/s]: E/E_d = 5 ms ~ T_d, " + tuned);
  schema.add_number("controller.fuzzy.output_scale", k.fuzzy.output_scale,
                    "U, valve command at output PB [-]: 1, the full valve for big errors");
  schema.add_number("controller.fuzzy.output_small", k.fuzzy.output_small,
                    "centre of output PS (NS mirrored) as a fraction of U [-]: 0.05, gentle "
                    "near zero error, " +
                        tuned);
  schema.add_number("controller.fuzzy.output_medium", k.fuzzy.output_medium,
                    "centre of output PM (NM mirrored) as a fraction of U [-]: 0.12, " + tuned);
  schema.add_number("controller.fuzzy.derivative_filter", k.fuzzy.derivative_filter,
                    "error-rate filter time constant [s]: 5 ms, chosen");
  schema.add_section_comment("controller.smc",
                             "sliding-mode force control (ehs_force_smc.hpp); model from plant.*");
  const struct {
    const char* key;
    double* value;
    const char* what;
  } smc_gains[] = {{"lambda", &k.smc.lambda, "integral weight lambda [1/s]"},
                   {"reaching_rate", &k.smc.reaching_rate, "reaching rate eta [1/s]"},
                   {"switching_gain", &k.smc.switching_gain, "switching gain K_s [N/s]"},
                   {"boundary_layer", &k.smc.boundary_layer, "boundary layer Phi [N]"}};
  for (const auto& gain : smc_gains)
    schema.add_number(std::string("controller.smc.") + gain.key, *gain.value,
                      std::string(gain.what) + ": " + tuned);
  schema.add_section_comment("controller.compensator", "estimated friction, LuGre");
  register_lugre(schema, "controller.compensator", k.compensator, "paper B Table 2 (identified)");
  schema.add_validator("controller.compensator", [&k] { return k.compensator.validate(); });
  schema.add_validator("controller.pid", [&k] { return k.pid.validate(); });
  schema.add_validator("controller.fuzzy", [&k] { return k.fuzzy.validate(); });
  schema.add_validator("controller.smc", [&k] { return k.smc.validate(); });
  schema.add_validator("controller",
                       [&k] { return check::non_negative(k.velocity_filter, "velocity_filter"); });
}

}  // namespace ehctl::cli
