#include "ehb_params_yaml.hpp"

#include <cmath>
#include <string>

#include "param_schema.hpp"

namespace ehctl::cli {
namespace {

void register_tustin(ParamSchema& schema, const std::string& prefix,
                     friction::Tustin<double>::Params& p, const std::string& source) {
  schema.add_choice(
      prefix + ".shape", {"exponential", "gaussian"},
      [&p] {
        return std::string(p.shape == friction::StribeckShape::kGaussian ? "gaussian"
                                                                         : "exponential");
      },
      [&p](const std::string& v) {
        p.shape = v == "gaussian" ? friction::StribeckShape::kGaussian
                                  : friction::StribeckShape::kExponential;
      },
      "Stribeck shape [-]: exponential exp(-|v|/v_s) (paper A) | gaussian");
  for (bool positive : {true, false}) {
    auto& b = positive ? p.positive : p.negative;
    const std::string branch = prefix + (positive ? ".positive" : ".negative");
    schema.add_section_comment(branch, positive ? "piston advancing (pressure rising), v > 0"
                                                : "piston retracting, v < 0 (magnitudes)");
    schema.add_number(branch + ".f_c", b.f_c, "Coulomb friction torque [N*m], " + source);
    schema.add_number(branch + ".f_s", b.f_s, "breakaway torque [N*m], >= f_c, " + source);
    schema.add_number(branch + ".v_s", b.v_s, "Stribeck speed of the piston [m/s], " + source);
    schema.add_number(branch + ".f_v", b.f_v, "viscous coefficient [N*m*s/m], " + source);
  }
}

}  // namespace

sim::EhbScenarioOptions EhbParameters::scenario_options() const {
  sim::EhbScenarioOptions o = options;
  o.plant.substeps = static_cast<int>(substeps);
  o.sensors.pedal_bits = static_cast<int>(pedal_bits);
  o.sensors.encoder_counts_per_rev = static_cast<int>(encoder_counts_per_rev);
  o.sensors.pressure_bits = static_cast<int>(pressure_bits);
  o.controller.prefill = prefill != 0;
  return o;
}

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
  auto& p = o.plant;
  const std::string car = "chosen for a passenger car (ehb_params.hpp)";
  schema.add_section_comment("plant", "EHB plant, paper A section 3.1");
  schema.add_number("plant.inertia", p.inertia,
                    "J_e [kg*m^2]: 400 W BLDC rotor 1.2e-4 + screw and nut 0.6e-4");
  schema.add_number("plant.motor_damping", p.motor_damping,
                    "B_m [N*m*s/rad]: bearings and windings, 0.05 N*m at 500 rad/s");
  schema.add_number("plant.screw_lead", p.screw_lead, "P_h [m/rev]: 2 mm miniature ball screw");
  schema.add_number("plant.screw_efficiency", p.screw_efficiency,
                    "eta_h [-]: ball-screw catalogue value");
  schema.add_number("plant.torque_limit", p.torque_limit,
                    "peak motor torque [N*m]: 400 W BLDC, 12 V / 80 A inverter");
  schema.add_number("plant.no_load_speed", p.no_load_speed,
                    "no-load speed [rad/s] (7200 rpm at 12 V): torque envelope");
  schema.add_number("plant.piston_area", p.piston_area,
                    "A_m [m^2]: 22.22 mm (7/8 in) tandem master-cylinder bore");
  schema.add_number("plant.max_stroke", p.max_stroke, "L_m [m]: master-cylinder stroke, " + car);
  schema.add_number("plant.idle_stroke", p.idle_stroke,
                    "idle stroke, no pressure while the port is open [m]: paper A 4.2 (2.8 mm)");
  schema.add_number("plant.dead_volume", p.dead_volume,
                    "V_dead [m^3]: ports, fittings, sensor bore, " + car);
  schema.add_number("plant.bulk_modulus", p.bulk_modulus,
                    "beta [Pa]: DOT 4 with hose compliance (pure fluid 1.5-1.7 GPa)");
  schema.add_number("plant.fluid_viscosity", p.fluid_viscosity,
                    "mu_p [Pa*s]: DOT 4 at 20 C, 10 mm^2/s x 1050 kg/m^3");
  schema.add_number("plant.pedal_ratio", p.pedal_ratio,
                    "pedal stroke / push-rod stroke [-]: paper A 4 (3.4, clevis linkage)");
  schema.add_number("plant.backup_ratio", p.backup_ratio,
                    "piston per push-rod travel in backup mode [-]: area ratio, " + car);
  schema.add_number("plant.substeps", params.substeps,
                    "RK4 sub-steps per 1 ms tick [-]: master chamber time constant ~34 us");
  auto& c = p.circuits[0];
  schema.add_section_comment("plant.circuit", "lumped lines and calipers (paper A eqs. 6-12)");
  schema.add_number("plant.circuit.pipe_diameter", c.pipe_diameter,
                    "d_p [m]: 3/16 in brake line, 3.2 mm bore");
  schema.add_number("plant.circuit.pipe_length", c.pipe_length,
                    "L_p [m]: between a front (1.2 m) and a rear (4 m) line");
  schema.add_number("plant.circuit.parallel_pipes", c.parallel_pipes,
                    "lines in parallel [-]: 4 wheels");
  schema.add_number("plant.circuit.wheel_area", c.wheel_area,
                    "A_w [m^2]: 2 x (54 mm front + 38 mm rear) caliper pistons");
  schema.add_number("plant.circuit.wheel_stiffness", c.wheel_stiffness,
                    "k_w [N/m]: 3.6 cm^3 of caliper volume at 10 MPa (catalogue)");
  schema.add_validator("plant", [&params] { return params.scenario_options().plant.validate(); });
  schema.add_validator("plant", [&params] { return check_whole_number(params.substeps, 1, 100000, "substeps"); });

  schema.add_section_comment("plant.friction", "true actuator friction, Tustin (paper A eq. 22)");
  schema.add_number("plant.friction.scale", o.friction_scale,
                    "multiplies the true friction only [-] (mismatch studies)");
  register_tustin(schema, "plant.friction", o.plant_friction,
                  "screw preload + cup seals, ehb_plant.hpp");
  schema.add_validator("plant.friction", [&o] { return o.plant_friction.validate(); });
  schema.add_validator("plant.friction", [&o] {
    return check::non_negative(o.friction_scale, "scale");
  });

  auto& s = o.sensors;
  schema.add_section_comment("sensors", "DAQ emulation at 1 kHz (ehb_sensors.hpp)");
  schema.add_number("sensors.pedal_arm_radius", s.pedal_arm_radius,
                    "pedal pad to pivot [m]: cars 0.25-0.30 (push rod at /3.4 = 74 mm); "
                    "angle = pad stroke (arc) / radius; the ECU takes stroke = angle * radius");
  schema.add_number("sensors.pedal_angle_span", s.pedal_angle_span,
                    "pedal-link angle sensor range [rad]: 34.4 deg = 150 mm of pad at 0.25 m, "
                    "12 bit -> 36.6 um of stroke per LSB");
  schema.add_number("sensors.pedal_bits", params.pedal_bits, "pedal angle sensor resolution [bit]");
  schema.add_number("sensors.pedal_noise_lsb", s.pedal_noise_lsb,
                    "pedal angle sensor electrical noise [LSB rms]: low-cost Hall sensor");
  schema.add_number("sensors.encoder_counts_per_rev", params.encoder_counts_per_rev,
                    "motor encoder [counts/rev]: 12-bit magnetic encoder");
  schema.add_number("sensors.pressure_range", s.pressure_range,
                    "pressure transducer full scale [Pa]: 0-25 MPa brake sensor");
  schema.add_number("sensors.pressure_bits", params.pressure_bits, "pressure ADC resolution [bit]");
  schema.add_number("sensors.pressure_noise", s.pressure_noise,
                    "pressure noise before quantisation [Pa rms]: 0.04 % of full scale");
  schema.add_validator("sensors", [&params] { return params.scenario_options().sensors.validate(); });
  schema.add_validator("sensors", [&params] {
    EHCTL_RETURN_IF_ERROR(check_whole_number(params.pedal_bits, 1, 24, "pedal_bits"));
    EHCTL_RETURN_IF_ERROR(check_whole_number(params.pressure_bits, 1, 24, "pressure_bits"));
    return check_whole_number(params.encoder_counts_per_rev, 1, 1 << 24, "encoder_counts_per_rev");
  });

  auto& k = o.controller;
  schema.add_section_comment("controller", "ECU chain, paper A Fig. 6 (tuned, see README)");
  schema.add_number("controller.lambda", k.lambda,
                    "sliding surface slope lambda [1/s], active braking requests");
  schema.add_number("controller.reaching_rate", k.reaching_rate,
                    "proportional reaching rate eta [1/s]");
  schema.add_number("controller.switching_gain", k.switching_gain,
                    "switching gain K [N*m], above the friction model error");
  schema.add_number("controller.boundary_layer", k.boundary_layer, "boundary layer Phi [Pa/s]");
  schema.add_number("controller.speed_filter_time_constant", k.speed_filter_time_constant,
                    "encoder speed filter [s]: 1 count/ms = 1.5 rad/s of quantisation");
  schema.add_number("controller.rest_speed_band", k.rest_speed_band,
                    "at-rest compensation fade-in [m/s]");
  schema.add_number("controller.prefill", params.prefill,
                    "virtual pressure in the idle stroke, 1 on / 0 off [-]");
  schema.add_section_comment("controller.pedal",
                             "SMC gains under the driver's pedal (brake-by-wire): soft");
  schema.add_number("controller.pedal.lambda", k.pedal_lambda, "sliding surface slope [1/s]");
  schema.add_number("controller.pedal.reaching_rate", k.pedal_reaching_rate,
                    "proportional reaching rate [1/s]");
  schema.add_number("controller.pedal.switching_gain", k.pedal_switching_gain,
                    "switching gain [N*m], above breakaway minus compensation");
  schema.add_number("controller.pedal.boundary_layer", k.pedal_boundary_layer,
                    "boundary layer [Pa/s]");
  schema.add_section_comment("controller.pid", "PID baseline, pressure error -> torque");
  schema.add_number("controller.pid.kp", k.pid_kp, "proportional gain [N*m/Pa]");
  schema.add_number("controller.pid.ki", k.pid_ki, "integral gain [N*m/(Pa*s)]");
  schema.add_number("controller.pid.kd", k.pid_kd, "derivative gain [N*m*s/Pa]");
  schema.add_number("controller.pid.derivative_filter", k.pid_derivative_filter,
                    "derivative filter time constant [s]");
  schema.add_section_comment("controller.fuzzy",
                             "paper B's two-module fuzzy on the EHB, pressure error -> torque "
                             "(rule tables: ehb_fuzzy_pressure.hpp)");
  schema.add_number("controller.fuzzy.error_scale", k.fuzzy_error_scale,
                    "E [Pa]: error universe edge; U/E = 6e-6 N*m/Pa, the active SMC's slope at "
                    "rest (5.2e-6), grid-checked (ehb_fuzzy_pressure.hpp)");
  schema.add_number("controller.fuzzy.error_rate_scale", k.fuzzy_error_rate_scale,
                    "E_d [Pa/s]: error-rate universe edge; E/E_d = 12.5 ms decay; also the "
                    "slew rate of large steps, faster overshoots (grid, ehb_fuzzy_pressure.hpp)");
  schema.add_number("controller.fuzzy.friction_scale", k.fuzzy_friction_scale,
                    "E_f [N*m]: = output_scale, so the compensator's torque passes 1:1");
  schema.add_number("controller.fuzzy.output_scale", k.fuzzy_output_scale,
                    "U [N*m]: = plant.torque_limit, the fuzzy part may use the whole motor");
  schema.add_section_comment("controller.compensator",
                             "nominal friction the four lines are fitted to (paper A 5.2)");
  schema.add_number("controller.compensator.v_max", k.compensator_v_max,
                    "identification range +-v_max [m/s]: paper A 5.2, 100 mm/s");
  register_tustin(schema, "controller.compensator", k.compensator_tustin,
                  "nominal = plant default");
  schema.add_validator("controller.compensator", [&k] { return k.compensator_tustin.validate(); });
  schema.add_validator("controller", [&params] {
    const auto& ctl = params.options.controller;
    EHCTL_RETURN_IF_ERROR(check::positive(ctl.lambda, "lambda"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(ctl.reaching_rate, "reaching_rate"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(ctl.switching_gain, "switching_gain"));
    EHCTL_RETURN_IF_ERROR(check::positive(ctl.boundary_layer, "boundary_layer"));
    EHCTL_RETURN_IF_ERROR(check::positive(ctl.pedal_lambda, "pedal.lambda"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(ctl.pedal_reaching_rate, "pedal.reaching_rate"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(ctl.pedal_switching_gain, "pedal.switching_gain"));
    EHCTL_RETURN_IF_ERROR(check::positive(ctl.pedal_boundary_layer, "pedal.boundary_layer"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(ctl.speed_filter_time_constant, "speed_filter_time_constant"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(ctl.rest_speed_band, "rest_speed_band"));
    EHCTL_RETURN_IF_ERROR(check::finite(ctl.pid_kp, "pid.kp"));
    EHCTL_RETURN_IF_ERROR(check::finite(ctl.pid_ki, "pid.ki"));
    EHCTL_RETURN_IF_ERROR(check::finite(ctl.pid_kd, "pid.kd"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(ctl.pid_derivative_filter, "pid.derivative_filter"));
    EHCTL_RETURN_IF_ERROR(check::positive(ctl.fuzzy_error_scale, "fuzzy.error_scale"));
    EHCTL_RETURN_IF_ERROR(check::positive(ctl.fuzzy_error_rate_scale, "fuzzy.error_rate_scale"));
    EHCTL_RETURN_IF_ERROR(check::positive(ctl.fuzzy_friction_scale, "fuzzy.friction_scale"));
    EHCTL_RETURN_IF_ERROR(check::positive(ctl.fuzzy_output_scale, "fuzzy.output_scale"));
    EHCTL_RETURN_IF_ERROR(check::positive(ctl.compensator_v_max, "compensator.v_max"));
    return check_whole_number(params.prefill, 0, 1, "prefill");
  });
}

}  // namespace ehctl::cli
