#pragma once
/// @file
/// Parameters of the electro-hydraulic brake (paper A, §2–3): BLDC motor and ball
/// screw pushing the master-cylinder piston, laminar pipelines, wheel cylinders with
/// pad clearance and pad/caliper stiffness, and the pedal side of Fig. 1 (pedal
/// cylinder, valves, pedal stroke simulator, the driver's foot).
///
/// Paper A's Table 1 was lost with the text: every number below is chosen for a
/// mid-size passenger car and says where it comes from (docs/models.md lists them).
/// The brake's idle stroke is not a parameter: it is the master cylinder's port
/// stroke plus the pad clearance's volume over A_m (push_rod_idle_stroke()).

#include <array>
#include <cmath>

#include "ehctl/core/fields.hpp"
#include "ehctl/core/integrators.hpp"
#include "ehctl/core/status.hpp"
#include "ehctl/plant/driver_foot.hpp"
#include "ehctl/plant/ehb_valves.hpp"
#include "ehctl/plant/pedal_cylinder.hpp"
#include "ehctl/plant/pedal_simulator.hpp"

namespace ehctl::plant {

/// One pipeline + wheel-cylinder circuit fed by the master cylinder.
template <typename T>
struct EhbCircuit {
  /// Pipeline inner diameter d_p [m]: 3/16" brake line, 3.2 mm bore (SAE J1047 tube).
  T pipe_diameter = T(3.2e-3);
  /// Pipeline length L_p [m]: 2.5 m, between a front (≈1.2 m) and a rear (≈4 m) run.
  T pipe_length = T(2.5);
  /// Identical pipes in parallel that this circuit lumps [-]: 4 = the whole car.
  T parallel_pipes = T(4);
  /// Wheel-cylinder piston area A_w [m²]: lumped 2 × (Ø54 mm front + Ø38 mm rear)
  /// caliper pistons = 6.849e-3 m².
  T wheel_area = T(6.8487e-3);
  /// Pad/caliper stiffness k_w [N/m] of the lumped piston: chosen so the four calipers
  /// take 3.6 cm³ at 10 MPa (1.2 cm³ per front, 0.6 cm³ per rear caliper, typical
  /// catalogue figures): k_w = A_w²/C, C = 3.6e-13 m³/Pa.
  T wheel_stiffness = T(1.3029e8);
  /// Pad clearance [m] the caliper pistons travel before the pads touch the disc
  /// (square-seal roll-back, ≈0.1 mm): 0.1019 mm makes the brake's idle stroke
  /// paper A's 2.8 mm (0.2 pedal-cylinder port + 0.8 master port + 1.8 of clearance).
  T pad_clearance = T(1.0191e-4);
  /// Pressure that moves the pistons through the clearance [Pa] (seal drag, 0.3 bar).
  T clearance_pressure = T(3e4);

  /// Fluid the clearance takes [m³].
  T clearance_volume() const { return wheel_area * pad_clearance; }
  /// Caliper compliance dV/dp [m³/Pa] at pressure p: the clearance below
  /// clearance_pressure, the pads' A_w²/k_w above.
  T compliance(T p) const {
    return p < clearance_pressure ? clearance_volume() / clearance_pressure
                                  : wheel_area * wheel_area / wheel_stiffness;
  }
  /// Caliper fluid volume [m³] at pressure p >= 0 (the inverse of the P-V curve's).
  T volume(T p) const {
    if (p < clearance_pressure) return clearance_volume() * p / clearance_pressure;
    return clearance_volume() + wheel_area * wheel_area / wheel_stiffness * (p - clearance_pressure);
  }

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    EHCTL_FIELD(v, self, pipe_diameter, "d_p", "m", "3/16 in brake line, 3.2 mm bore");
    EHCTL_FIELD(v, self, pipe_length, "L_p", "m", "between a front (1.2 m) and a rear (4 m) line");
    EHCTL_FIELD(v, self, parallel_pipes, "lines in parallel", "-", "4 wheels");
    EHCTL_FIELD(v, self, wheel_area, "A_w", "m^2", "2 x (54 mm front + 38 mm rear) caliper pistons");
    EHCTL_FIELD(v, self, wheel_stiffness, "k_w", "N/m",
                "3.6 cm^3 of caliper volume at 10 MPa (catalogue)");
    EHCTL_FIELD(v, self, pad_clearance, "pad clearance travelled before the pads bite", "m",
                "square-seal roll-back ~0.1 mm; sets the 2.8 mm idle stroke (paper A 4.2)");
    EHCTL_FIELD(v, self, clearance_pressure, "pressure moving the pistons through it", "Pa",
                "seal drag, 0.3 bar (chosen)");
  }

  Status validate() const {
    EHCTL_RETURN_IF_ERROR(check::positive(pipe_diameter, "circuit.pipe_diameter"));
    EHCTL_RETURN_IF_ERROR(check::positive(pipe_length, "circuit.pipe_length"));
    EHCTL_RETURN_IF_ERROR(check::positive(parallel_pipes, "circuit.parallel_pipes"));
    EHCTL_RETURN_IF_ERROR(check::positive(wheel_area, "circuit.wheel_area"));
    EHCTL_RETURN_IF_ERROR(check::positive(wheel_stiffness, "circuit.wheel_stiffness"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(pad_clearance, "circuit.pad_clearance"));
    return check::positive(clearance_pressure, "circuit.clearance_pressure");
  }
};

template <typename T>
struct EhbParams {
  static constexpr int kMaxCircuits = 4;
  static constexpr T kPi = T(3.14159265358979323846);

  // --- actuator: BLDC motor + ball screw (paper A §3.1.1) ---------------------
  /// J_e [kg·m²]: rotor of a 400 W automotive BLDC (≈1.2e-4) + screw and nut (≈0.6e-4);
  /// the piston's 0.2 kg reflects through (P_h/2π)² as 2e-8, negligible.
  T inertia = T(1.8e-4);
  /// B_m [N·m·s/rad]: bearing and winding losses, 0.05 N·m at 500 rad/s.
  T motor_damping = T(1e-4);
  /// P_h [m/rev]: 2 mm lead, miniature ball screw (8×2 class); keeps 10 MPa under 1.4 N·m.
  T screw_lead = T(2e-3);
  /// η_f [-]: ball-screw efficiency driving the nut (torque → thrust), catalogue 0.9.
  T screw_efficiency = T(0.9);
  /// η_b [-]: efficiency when the thrust back-drives the screw (thrust → torque);
  /// ball-screw catalogues give η_b ≈ 2 − 1/η_f = 0.889.
  T back_drive_efficiency = T(0.8889);
  /// m_p [kg]: master piston (free when the nut leaves it), 0.2 kg.
  T piston_mass = T(0.2);
  /// Cup-seal viscous drag on the piston [N·s/m] (its Coulomb part is in the rotor's
  /// friction model): 50 N·s/m, 5 N at 0.1 m/s.
  T piston_damping = T(50);
  /// Nut-to-piston contact stiffness [N/m]: axial rigidity of a small ball nut,
  /// catalogue 100–300 N/µm.
  T contact_stiffness = T(2e8);
  /// Contact damping [N·s/m]: ζ ≈ 0.3 with the piston's mass.
  T contact_damping = T(3800);
  /// Master piston return spring preload [N] and rate [N/m]: tandem master cylinder.
  T return_preload = T(30);
  T return_stiffness = T(3000);
  /// Peak motor torque [N·m]: 400 W BLDC with a 12 V, ≈80 A inverter.
  T torque_limit = T(3.0);
  /// No-load speed [rad/s] (≈7200 rpm at 12 V): the torque available in the direction of
  /// motion falls linearly to 0 there (back-EMF), an envelope a real drive has.
  T no_load_speed = T(750);

  // --- master cylinder (paper A §3.1.2) ---------------------------------------
  /// A_m [m²]: Ø22.22 mm (7/8") tandem master-cylinder bore = 3.878e-4 m².
  T piston_area = T(3.8777e-4);
  /// L_m [m]: maximum piston stroke, 36 mm (typical tandem master cylinder).
  T max_stroke = T(0.036);
  /// Master-cylinder idle stroke [m]: the compensating port closes after 0.8 mm;
  /// before, the chamber vents to the reservoir.
  T idle_stroke = T(0.8e-3);
  /// V_dead [m³]: ports, fittings and the sensor bore, 2 cm³.
  T dead_volume = T(2e-6);
  /// β [Pa]: effective bulk modulus of DOT 4 fluid with the hose compliance, 1.2 GPa
  /// (pure fluid ≈1.5–1.7 GPa at 20 °C).
  T bulk_modulus = T(1.2e9);
  /// μ_p [Pa·s]: DOT 4 at 20 °C, ν ≈ 10 mm²/s, ρ = 1050 kg/m³.
  T fluid_viscosity = T(0.0105);
  /// ρ [kg/m³]: DOT 4 at 20 °C.
  T fluid_density = T(1050);
  /// A_l [m²]: area of the low-pressure chamber on the piston's back, the 7/8" bore.
  T low_chamber_area = T(3.8777e-4);
  /// V_l0 [m³]: low-pressure chamber with the piston home (ports, annulus), 4 cm³.
  T low_chamber_volume = T(4e-6);

  // --- circuits (HCU + lines + wheels) -----------------------------------------
  /// Circuits in use (1..4). The paper lumps both high-pressure chambers and four
  /// wheels into one; per-wheel studies set 4 and give each its line and caliper.
  int circuit_count = 1;
  std::array<EhbCircuit<T>, kMaxCircuits> circuits{};

  // --- pedal linkage ------------------------------------------------------------
  /// Pedal stroke per push-rod stroke [-]: paper A §4, "the ratio of the brake pedal
  /// stroke to the push rod stroke for the EHB prototype ... is 3.4" (clevis linkage).
  T pedal_ratio = T(3.4);

  /// The push-rod stroke a pedal stroke [m] gives [m].
  T push_rod_stroke(T pedal_stroke) const { return pedal_stroke / pedal_ratio; }

  // --- pedal side of the circuit (paper A Fig. 1) ------------------------------
  PedalCylinderParams<T> pedal_cylinder{};
  PedalSimulatorParams<T> simulator{};
  SolenoidValveParams<T> no_valve{};    ///< pedal cylinder ↔ low-pressure chamber
  SolenoidValveParams<T> nc_valve{};    ///< pedal cylinder → simulator
  SolenoidValveParams<T> vent_valve{};  ///< low-pressure chamber → reservoir
  DriverFootParams<T> driver{};

  // --- integration --------------------------------------------------------------
  /// RK4 sub-steps per tick [-]: the master chamber's time constant
  /// C_m/ΣK_mw ≈ 34 µs needs h ≲ 40 µs; 50 sub-steps of a 1 ms tick give 20 µs.
  int substeps = 50;
  /// The integrator (RK4 with `substeps`, the reference, or Rosenbrock, linearly
  /// implicit in every state, with its own sub-step count; 8 is where its accuracy
  /// against RK4 stops improving fast, docs/integration.md).
  IntegrationParams integration{IntegrationMethod::kRk4, 8};

  /// Laminar coefficient of one circuit [m³/(s·Pa)]: K_mw = n·π·d⁴/(128·μ·L).
  T laminar_coefficient(int i) const {
    const auto& c = circuits[static_cast<std::size_t>(i)];
    const T d2 = c.pipe_diameter * c.pipe_diameter;
    return c.parallel_pipes * kPi * d2 * d2 / (T(128) * fluid_viscosity * c.pipe_length);
  }
  /// Wheel compliance of one circuit [m³/Pa]: A_w²/k_w.
  T wheel_compliance(int i) const {
    const auto& c = circuits[static_cast<std::size_t>(i)];
    return c.wheel_area * c.wheel_area / c.wheel_stiffness;
  }
  /// Piston stroke per motor angle [m/rad]: P_h/(2π).
  T stroke_per_rad() const { return screw_lead / (T(2) * kPi); }
  /// Load torque of master pressure p [N·m] while the motor drives:
  /// T_p = P_h·p·A_m/(2π·η_f).
  T load_torque(T pressure) const {
    return stroke_per_rad() * pressure * piston_area / screw_efficiency;
  }
  /// Piston stroke at which the pads bite [m]: port stroke + Σ clearance volume / A_m.
  T pressure_onset_stroke() const {
    T v = T(0);
    for (int i = 0; i < circuit_count; ++i) v += circuits[static_cast<std::size_t>(i)].clearance_volume();
    return idle_stroke + v / piston_area;
  }
  /// The brake's idle stroke at the push rod [m] in backup (paper A §4.2's 2.8 mm):
  /// pedal-cylinder port + onset stroke · A_l/A_c.
  T push_rod_idle_stroke() const {
    return pedal_cylinder.port_stroke + pressure_onset_stroke() * low_chamber_area / pedal_cylinder.area;
  }
  /// Lumped hydraulic gain K_h = dp/dθ [Pa/rad] of the control-oriented model:
  /// (A_m·P_h/2π) / (V_m/β + Σ A_w²/k_w), evaluated with the pads touching.
  T hydraulic_gain() const {
    T compliance = ((max_stroke - pressure_onset_stroke()) * piston_area + dead_volume) / bulk_modulus;
    for (int i = 0; i < circuit_count; ++i) compliance += wheel_compliance(i);
    return piston_area * stroke_per_rad() / compliance;
  }

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    constexpr const char* kCar = "chosen for a passenger car (ehb_params.hpp)";
    EHCTL_FIELD(v, self, inertia, "J_e", "kg*m^2", "400 W BLDC rotor 1.2e-4 + screw and nut 0.6e-4");
    EHCTL_FIELD(v, self, motor_damping, "B_m", "N*m*s/rad",
                "bearings and windings, 0.05 N*m at 500 rad/s");
    EHCTL_FIELD(v, self, screw_lead, "P_h", "m/rev", "2 mm miniature ball screw");
    EHCTL_FIELD(v, self, screw_efficiency, "eta_f, ball screw driving the nut", "-",
                "ball-screw catalogue value");
    EHCTL_FIELD(v, self, back_drive_efficiency, "eta_b, thrust back-driving the screw", "-",
                "catalogues: 2 - 1/eta_f");
    EHCTL_FIELD(v, self, piston_mass, "m_p, master piston", "kg", kCar);
    EHCTL_FIELD(v, self, piston_damping, "cup-seal viscous drag on the piston", "N*s/m",
                "5 N at 0.1 m/s (chosen)");
    EHCTL_FIELD(v, self, contact_stiffness, "nut-piston contact stiffness", "N/m",
                "ball-nut axial rigidity 100-300 N/um (catalogue)");
    EHCTL_FIELD(v, self, contact_damping, "nut-piston contact damping", "N*s/m",
                "zeta ~0.3 with the piston mass");
    EHCTL_FIELD(v, self, return_preload, "master piston return spring preload", "N", kCar);
    EHCTL_FIELD(v, self, return_stiffness, "master piston return spring rate", "N/m", kCar);
    EHCTL_FIELD(v, self, torque_limit, "peak motor torque", "N*m",
                "400 W BLDC, 12 V / 80 A inverter");
    EHCTL_FIELD(v, self, no_load_speed, "no-load speed (torque envelope)", "rad/s",
                "7200 rpm at 12 V");
    EHCTL_FIELD(v, self, piston_area, "A_m", "m^2", "22.22 mm (7/8 in) tandem master-cylinder bore");
    EHCTL_FIELD(v, self, max_stroke, "L_m, master-cylinder stroke", "m", kCar);
    EHCTL_FIELD(v, self, idle_stroke, "master idle stroke: the port vents the chamber", "m",
                "compensating port, 0.8 mm (chosen)");
    EHCTL_FIELD(v, self, dead_volume, "V_dead, ports, fittings, sensor bore", "m^3", kCar);
    EHCTL_FIELD(v, self, bulk_modulus, "beta", "Pa",
                "DOT 4 with hose compliance (pure fluid 1.5-1.7 GPa)");
    EHCTL_FIELD(v, self, fluid_viscosity, "mu_p", "Pa*s", "DOT 4 at 20 C, 10 mm^2/s x 1050 kg/m^3");
    EHCTL_FIELD(v, self, fluid_density, "rho", "kg/m^3", "DOT 4 at 20 C");
    EHCTL_FIELD(v, self, low_chamber_area, "A_l, low-pressure chamber on the piston's back",
                "m^2", "7/8 in bore");
    EHCTL_FIELD(v, self, low_chamber_volume, "V_l0, low-pressure chamber at home", "m^3", kCar);
    EHCTL_FIELD(v, self, pedal_ratio, "pedal stroke / push-rod stroke", "-",
                "paper A 4 (3.4, clevis linkage)");
    EHCTL_FIELD(v, self, substeps, "RK4 sub-steps per 1 ms tick", "-",
                "master chamber time constant ~34 us");
    v.section("integration", "how the plant advances between ticks (integrators.hpp)",
              self.integration);
    EHCTL_DERIVED_FIELD(v, self, circuit_count, "circuits in use (the paper lumps one)", "-");
    v.section("pedal_cylinder", "pedal cylinder and linkage (pedal_cylinder.hpp)",
              self.pedal_cylinder);
    v.section("simulator", "pedal stroke simulator behind the NC valve (pedal_simulator.hpp)",
              self.simulator);
    v.section("no_valve", "NO valve, pedal cylinder - low-pressure chamber", self.no_valve);
    v.section("nc_valve", "NC valve, pedal cylinder - simulator", self.nc_valve);
    v.section("vent_valve", "vent, low-pressure chamber - reservoir", self.vent_valve);
    v.section("driver", "the driver's foot on the push rod (driver_foot.hpp)", self.driver);
    v.section("circuit", "lumped lines and calipers (paper A eqs. 6-12)", self.circuits[0]);
    v.section("circuit_2", "", self.circuits[1], kAllHidden);
    v.section("circuit_3", "", self.circuits[2], kAllHidden);
    v.section("circuit_4", "", self.circuits[3], kAllHidden);
  }

  Status validate() const {
    EHCTL_RETURN_IF_ERROR(check::positive(inertia, "inertia"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(motor_damping, "motor_damping"));
    EHCTL_RETURN_IF_ERROR(check::positive(screw_lead, "screw_lead"));
    EHCTL_RETURN_IF_ERROR(check::positive(screw_efficiency, "screw_efficiency"));
    if (screw_efficiency > T(1))
      return Status::error(StatusCode::kOutOfRange, "screw_efficiency", "must be <= 1");
    EHCTL_RETURN_IF_ERROR(check::positive(back_drive_efficiency, "back_drive_efficiency"));
    if (back_drive_efficiency > T(1))
      return Status::error(StatusCode::kOutOfRange, "back_drive_efficiency", "must be <= 1");
    EHCTL_RETURN_IF_ERROR(check::positive(piston_mass, "piston_mass"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(piston_damping, "piston_damping"));
    EHCTL_RETURN_IF_ERROR(check::positive(contact_stiffness, "contact_stiffness"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(contact_damping, "contact_damping"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(return_preload, "return_preload"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(return_stiffness, "return_stiffness"));
    EHCTL_RETURN_IF_ERROR(check::positive(torque_limit, "torque_limit"));
    EHCTL_RETURN_IF_ERROR(check::positive(no_load_speed, "no_load_speed"));
    EHCTL_RETURN_IF_ERROR(check::positive(piston_area, "piston_area"));
    EHCTL_RETURN_IF_ERROR(check::positive(max_stroke, "max_stroke"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(idle_stroke, "idle_stroke"));
    if (!(idle_stroke < max_stroke))
      return Status::error(StatusCode::kOrdering, "idle_stroke", "must be < max_stroke");
    EHCTL_RETURN_IF_ERROR(check::non_negative(dead_volume, "dead_volume"));
    EHCTL_RETURN_IF_ERROR(check::positive(bulk_modulus, "bulk_modulus"));
    EHCTL_RETURN_IF_ERROR(check::positive(fluid_viscosity, "fluid_viscosity"));
    EHCTL_RETURN_IF_ERROR(check::positive(fluid_density, "fluid_density"));
    EHCTL_RETURN_IF_ERROR(check::positive(low_chamber_area, "low_chamber_area"));
    EHCTL_RETURN_IF_ERROR(check::positive(low_chamber_volume, "low_chamber_volume"));
    if (circuit_count < 1 || circuit_count > kMaxCircuits)
      return Status::error(StatusCode::kOutOfRange, "circuit_count", "must be in 1..4");
    for (int i = 0; i < circuit_count; ++i)
      EHCTL_RETURN_IF_ERROR(circuits[static_cast<std::size_t>(i)].validate());
    EHCTL_RETURN_IF_ERROR(check::positive(pedal_ratio, "pedal_ratio"));
    EHCTL_RETURN_IF_ERROR(pedal_cylinder.validate());
    EHCTL_RETURN_IF_ERROR(simulator.validate());
    EHCTL_RETURN_IF_ERROR(check::positive(no_valve.conductance, "no_valve.conductance"));
    EHCTL_RETURN_IF_ERROR(check::positive(no_valve.switching_time, "no_valve.switching_time"));
    EHCTL_RETURN_IF_ERROR(check::positive(nc_valve.conductance, "nc_valve.conductance"));
    EHCTL_RETURN_IF_ERROR(check::positive(nc_valve.switching_time, "nc_valve.switching_time"));
    EHCTL_RETURN_IF_ERROR(check::positive(vent_valve.conductance, "vent_valve.conductance"));
    EHCTL_RETURN_IF_ERROR(check::positive(vent_valve.switching_time, "vent_valve.switching_time"));
    EHCTL_RETURN_IF_ERROR(driver.validate());
    // The upper bound keeps a tick's work finite: 1e5 RK4 steps of 10 ns.
    if (substeps < 1 || substeps > 100000)
      return Status::error(StatusCode::kOutOfRange, "substeps", "must be in [1, 100000]");
    return integration.validate();
  }
};

}  // namespace ehctl::plant
