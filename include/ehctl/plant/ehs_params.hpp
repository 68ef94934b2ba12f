#pragma once
/// @file
/// Parameters of the electro-hydraulic force-control rig of paper B (§2, Table 1):
/// gear pump with relief valve, 4/3 proportional closed-centre valve, double-rod
/// cylinder pushing a compression spring with a load cell in series.
///
/// Paper B gives the pump displacement (11 cc/rev), the valve type (Tokimec
/// COM-3-2C-AN-11, 4/3 proportional, closed centre), the cylinder (bore 0.04 m, rod
/// 0.028 m, stroke 0.5 m), the spring (180–220 kN/m with compression), the
/// transducers (0–400 bar pressure, encoder 1000 pulses/rev) and the oil temperature
/// (40–50 °C). Everything else is chosen here and says why; the numbers are
/// consistent with each other (test/plant/ehs_plant_test.cpp): the 3000 N command plus
/// ≈ 460 N of stiction needs 5.4 MPa of load pressure, which a 10 MPa supply drives
/// through the valve with flow to spare, and the sine command's peak rate
/// (1414 N/s ⇒ 7 mm/s of piston speed) sits inside the Stribeck region (v_s = 7.6 mm/s).
/// Do not tune these to make a controller look good; tune the controller.
///
/// Units SI: m, m², m³, Pa, kg, N, N/m, s.

#include <cmath>

#include "ehctl/core/fields.hpp"
#include "ehctl/core/integrators.hpp"
#include "ehctl/core/status.hpp"
#include "ehctl/plant/ehs_seal_friction.hpp"

namespace ehctl::plant {

template <typename T>
struct EhsParams {
  static constexpr T kPi = T(3.14159265358979323846);

  // --- supply: gear pump + relief valve (paper B §2, Table 1) -------------------
  /// Pump displacement [m³/rev]: Honor 2GG1U11R, 11 cc/rev (paper B Table 1).
  T pump_displacement = T(11e-6);
  /// Pump shaft speed [rev/s]: 4-pole induction motor on 50 Hz mains, 1450 rpm (chosen;
  /// paper B does not say).
  T pump_speed = T(1450.0 / 60.0);
  /// Volumetric efficiency [-]: 0.95, catalogue value of small gear pumps at 100 bar.
  T pump_volumetric_efficiency = T(0.95);
  /// Relief valve cracking pressure [Pa]: 10 MPa (chosen: 3000 N + stiction needs
  /// 5.4 MPa of load pressure; a valve-controlled cylinder wants p_L ≤ 2/3·p_s).
  T relief_pressure = T(10e6);
  /// Relief override [Pa]: pressure rise above cracking at full pump flow, 0.5 MPa
  /// (direct-acting relief valves: 3–8 % of the setting).
  T relief_override = T(0.5e6);
  /// Supply line volume pump → valve [m³]: 1 m of 1/2" hose (1.3e-4 m³), rounded.
  T supply_volume = T(1.0e-4);

  // --- proportional valve (Tokimec COM-3, 4/3, closed centre) -------------------
  /// Spool time constant τ_v [s]: first-order lag, 10 ms (−3 dB at 16 Hz, the order of
  /// a direct-operated proportional valve with its amplifier).
  T spool_time_constant = T(0.01);
  /// Discharge coefficient C_d [-]: 0.61, sharp-edged orifice (Merritt).
  T discharge_coefficient = T(0.61);
  /// Area gradient w [m]: a full-periphery 10 mm spool, π·0.01 m.
  T area_gradient = T(0.0314159);
  /// Spool opening at full command x_max [m]: 0.3 mm, so that one land passes
  /// 16 L/min at 1 MPa — the pump's flow at a drop typical of valve ratings.
  T max_opening = T(3e-4);
  /// Oil density ρ [kg/m³]: ISO VG 46 mineral oil at 45 °C (paper B: 40–50 °C).
  T oil_density = T(870);
  /// Pressure below which the orifice law is regularised [Pa]: 10 kPa; inside it
  /// `signed_sqrt` is a C1 cubic, so the flow gain at Δp = 0 stays finite.
  T orifice_linear_region = T(1e4);
  /// Tank (return) pressure [Pa], gauge: 0.
  T tank_pressure = T(0);
  /// Spool radial clearance r_c [m]: 5 µm. With it every metering land leaks in
  /// laminar flow, G = π·r_c²·w/(32·μ) per land (Merritt, Hydraulic Control Systems,
  /// 1967, §5.3, the practical critical-centre valve), which is the valve's
  /// flow-pressure coefficient K_c at null: 2.2e-12 m³/(s·Pa), a null leakage P → T of
  /// G·p_s = 1.3 L/min at 10 MPa.
  T valve_radial_clearance = T(5e-6);
  /// Oil dynamic viscosity μ [Pa·s]: ISO VG 46 at 45 °C, 40 mm²/s × 870 kg/m³.
  T oil_viscosity = T(0.0348);

  // --- double-rod cylinder (paper B Table 1) -------------------------------------
  /// Bore [m]: 0.04 m (paper B Table 1).
  T bore = T(0.04);
  /// Rod [m]: 0.028 m (paper B Table 1); annulus A = π/4·(D² − d²) = 6.41e-4 m².
  T rod = T(0.028);
  /// Stroke [m]: 0.5 m (paper B Table 1); y ∈ [−stroke/2, +stroke/2], 0 = mid-stroke.
  T stroke = T(0.5);
  /// Dead volume per chamber [m³]: 0.5 m of 3/8" hose (3.5e-5) + ports and valve
  /// galleries (1e-5).
  T dead_volume = T(4.5e-5);
  /// Effective bulk modulus β [Pa]: 1.0 GPa, mineral oil (1.5 GPa pure) with hose
  /// compliance and entrained air (Merritt: 0.7–1.4 GPa in practice).
  T bulk_modulus = T(1.0e9);
  /// Cross-port leakage C_l [m³/(s·Pa)]: 2e-13, i.e. 0.06 L/min at 5 MPa across the
  /// piston seal (chosen, order of a new PTFE seal).
  T leakage = T(2e-13);
  /// The seal effects of the true friction (ehs_seal_friction.hpp); keys
  /// `plant.friction.*` beside the LuGre parameters, so not in this field list.
  EhsSealFrictionParams<T> seal_friction{};
  /// Moving mass m [kg]: rod Ø28 × 1.1 m of steel (5.3 kg) + piston (0.6 kg) + spring
  /// plate and load-cell fixture (≈ 2 kg), rounded to 8 kg.
  T mass = T(8.0);

  // --- spring load (paper B §2) ---------------------------------------------------
  /// Laminar leakage conductance of one metering land [m³/(s·Pa)] (see
  /// valve_radial_clearance).
  T land_leakage() const {
    return kPi * valve_radial_clearance * valve_radial_clearance * area_gradient /
           (T(32) * oil_viscosity);
  }

  /// Spring attached [-]: false runs the identification experiments with the spring
  /// disconnected (the piston then slides free, friction alone opposes it).
  bool spring_connected = true;
  /// Piston position where the spring starts to be compressed [m] (y0).
  T spring_contact = T(0);
  /// Tangent stiffness at first contact [N/m]: 180 kN/m (paper B §2).
  T spring_stiffness_min = T(180e3);
  /// Tangent stiffness once compressed by `spring_full_compression` [N/m]: 220 kN/m
  /// (paper B §2). Between, k(δ) rises linearly with the compression δ.
  T spring_stiffness_max = T(220e3);
  /// Compression at which the stiffness reaches its maximum [m]: 20 mm (chosen: the
  /// spring then carries 4000 N, just above the 3000 N command plus friction).
  T spring_full_compression = T(0.02);

  // --- integration ----------------------------------------------------------------
  /// RK4 sub-steps per tick [-]: see EhsPlant (fastest mode ≈ 5000 1/s in the supply
  /// line; h = 50 µs keeps h·|λ| ≤ 0.25, far inside RK4's 2.78).
  int substeps = 20;
  /// The integrator (RK4 with `substeps`, the reference, or Rosenbrock with its own
  /// sub-step count; see EhsPlant). Rosenbrock is not validated on the EHS: its RK4
  /// reference itself is not converged at 20 sub-steps (docs/integration.md).
  IntegrationParams integration{IntegrationMethod::kRk4, 4};

  /// Piston annulus area A [m²].
  T area() const { return kPi / T(4) * (bore * bore - rod * rod); }
  /// Initial chamber volume at y = 0 [m³]: half the swept volume plus the dead volume.
  T chamber_volume_mid() const { return area() * stroke / T(2) + dead_volume; }
  /// Ideal pump flow [m³/s].
  T pump_flow() const { return pump_displacement * pump_speed * pump_volumetric_efficiency; }
  /// Relief valve gain [m³/(s·Pa)]: full pump flow at the override.
  T relief_gain() const { return pump_flow() / relief_override; }
  /// Orifice coefficient of one land at full opening [m³/(s·√Pa)]: C_d·w·x_max·√(2/ρ).
  T orifice_coefficient() const {
    return discharge_coefficient * area_gradient * max_opening * std::sqrt(T(2) / oil_density);
  }
  /// Spring compression δ = max(y − y0, 0) [m] and its tangent stiffness [N/m].
  T spring_stiffness(T y) const {
    const T delta = y - spring_contact;
    if (!spring_connected || delta <= T(0)) return T(0);
    if (delta >= spring_full_compression) return spring_stiffness_max;
    return spring_stiffness_min +
           (spring_stiffness_max - spring_stiffness_min) * delta / spring_full_compression;
  }
  /// Spring force [N] (≥ 0, pushes the piston back): ∫k(δ)dδ.
  T spring_force(T y) const {
    const T delta = y - spring_contact;
    if (!spring_connected || delta <= T(0)) return T(0);
    const T slope = (spring_stiffness_max - spring_stiffness_min) / spring_full_compression;
    if (delta <= spring_full_compression)
      return spring_stiffness_min * delta + slope * delta * delta / T(2);
    const T at_full = spring_stiffness_min * spring_full_compression +
                      slope * spring_full_compression * spring_full_compression / T(2);
    return at_full + spring_stiffness_max * (delta - spring_full_compression);
  }
  /// Piston position at which the spring carries `force` [N] (inverse of spring_force).
  T spring_position(T force) const {
    if (!spring_connected || force <= T(0)) return spring_contact;
    const T slope = (spring_stiffness_max - spring_stiffness_min) / spring_full_compression;
    const T at_full = spring_force(spring_contact + spring_full_compression);
    if (force >= at_full)
      return spring_contact + spring_full_compression + (force - at_full) / spring_stiffness_max;
    // slope/2·δ² + k_min·δ − F = 0
    const T k0 = spring_stiffness_min;
    const T delta = T(2) * force / (k0 + std::sqrt(k0 * k0 + T(2) * slope * force));
    return spring_contact + delta;
  }

  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    EHCTL_FIELD(v, self, pump_displacement, "gear pump displacement", "m^3/rev",
                "11 cc/rev, paper B Table 1");
    EHCTL_FIELD(v, self, pump_speed, "pump speed", "rev/s",
                "1450 rpm 4-pole motor on 50 Hz, chosen (ehs_params.hpp)");
    EHCTL_FIELD(v, self, pump_volumetric_efficiency, "volumetric efficiency", "-",
                "gear-pump catalogue value");
    EHCTL_FIELD(v, self, relief_pressure, "relief cracking pressure", "Pa",
                "5.4 MPa load needs p_s >= 8.1 MPa, chosen (ehs_params.hpp)");
    EHCTL_FIELD(v, self, relief_override, "relief override at full pump flow", "Pa",
                "3-8 % of setting, chosen (ehs_params.hpp)");
    EHCTL_FIELD(v, self, supply_volume, "supply line volume", "m^3",
                "1 m of 1/2 in hose, chosen (ehs_params.hpp)");
    EHCTL_FIELD(v, self, spool_time_constant, "valve spool lag", "s",
                "-3 dB at 16 Hz, proportional valve, chosen (ehs_params.hpp)");
    EHCTL_FIELD(v, self, discharge_coefficient, "orifice C_d", "-", "sharp-edged orifice (Merritt)");
    EHCTL_FIELD(v, self, area_gradient, "orifice area gradient w", "m",
                "full periphery of a 10 mm spool");
    EHCTL_FIELD(v, self, max_opening, "spool opening at full command", "m",
                "16 L/min per land at 1 MPa, chosen (ehs_params.hpp)");
    EHCTL_FIELD(v, self, oil_density, "oil density", "kg/m^3",
                "ISO VG 46 at 45 C (paper B: 40-50 C)");
    EHCTL_FIELD(v, self, orifice_linear_region, "orifice regularisation below this drop", "Pa",
                "C1 signed sqrt");
    EHCTL_FIELD(v, self, tank_pressure, "tank pressure, gauge", "Pa", "");
    EHCTL_FIELD(v, self, valve_radial_clearance, "spool radial clearance (land leakage)", "m",
                "Merritt 5.3, chosen (ehs_params.hpp)");
    EHCTL_FIELD(v, self, oil_viscosity, "oil dynamic viscosity", "Pa*s", "ISO VG 46 at 45 C");
    EHCTL_FIELD(v, self, bore, "cylinder bore", "m", "paper B Table 1");
    EHCTL_FIELD(v, self, rod, "rod diameter", "m", "paper B Table 1 (A = 6.41e-4 m^2)");
    EHCTL_FIELD(v, self, stroke, "stroke", "m", "paper B Table 1");
    EHCTL_FIELD(v, self, dead_volume, "dead volume per chamber", "m^3",
                "hose + ports, chosen (ehs_params.hpp)");
    EHCTL_FIELD(v, self, bulk_modulus, "effective bulk modulus", "Pa",
                "oil with hoses and air (Merritt)");
    EHCTL_FIELD(v, self, leakage, "cross-port leakage C_l", "m^3/(s*Pa)",
                "0.06 L/min at 5 MPa, chosen (ehs_params.hpp)");
    EHCTL_FIELD(v, self, mass, "moving mass", "kg",
                "rod + piston + fixture, chosen (ehs_params.hpp)");
    EHCTL_FIELD(v, self, substeps, "RK4 sub-steps per 1 ms tick", "-",
                "fastest mode 5.1e3 1/s (supply line)");
    v.section("integration", "how the plant advances between ticks (integrators.hpp)",
              self.integration);
    EHCTL_FIELD_AS(v, self, spring_connected, "spring.connected",
                   "spring attached (identification runs unhook it)", "-", "");
    EHCTL_FIELD_AS(v, self, spring_contact, "spring.contact",
                   "piston position of first contact, 0 = mid-stroke", "m", "");
    EHCTL_FIELD_AS(v, self, spring_stiffness_min, "spring.stiffness_min",
                   "tangent stiffness at contact", "N/m", "paper B, 180 kN/m");
    EHCTL_FIELD_AS(v, self, spring_stiffness_max, "spring.stiffness_max",
                   "tangent stiffness when compressed", "N/m", "paper B, 220 kN/m");
    EHCTL_FIELD_AS(v, self, spring_full_compression, "spring.full_compression",
                   "compression at which stiffness reaches max", "m",
                   "4000 N there, chosen (ehs_params.hpp)");
  }

  Status validate() const {
    EHCTL_RETURN_IF_ERROR(check::positive(pump_displacement, "pump_displacement"));
    EHCTL_RETURN_IF_ERROR(check::positive(pump_speed, "pump_speed"));
    EHCTL_RETURN_IF_ERROR(check::positive(pump_volumetric_efficiency, "pump_volumetric_efficiency"));
    if (pump_volumetric_efficiency > T(1))
      return Status::error(StatusCode::kOutOfRange, "pump_volumetric_efficiency", "must be <= 1");
    EHCTL_RETURN_IF_ERROR(check::positive(relief_pressure, "relief_pressure"));
    EHCTL_RETURN_IF_ERROR(check::positive(relief_override, "relief_override"));
    EHCTL_RETURN_IF_ERROR(check::positive(supply_volume, "supply_volume"));
    EHCTL_RETURN_IF_ERROR(check::positive(spool_time_constant, "spool_time_constant"));
    EHCTL_RETURN_IF_ERROR(check::positive(discharge_coefficient, "discharge_coefficient"));
    if (discharge_coefficient > T(1))
      return Status::error(StatusCode::kOutOfRange, "discharge_coefficient", "must be <= 1");
    EHCTL_RETURN_IF_ERROR(check::positive(area_gradient, "area_gradient"));
    EHCTL_RETURN_IF_ERROR(check::positive(max_opening, "max_opening"));
    EHCTL_RETURN_IF_ERROR(check::positive(oil_density, "oil_density"));
    EHCTL_RETURN_IF_ERROR(check::positive(orifice_linear_region, "orifice_linear_region"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(tank_pressure, "tank_pressure"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(valve_radial_clearance, "valve_radial_clearance"));
    EHCTL_RETURN_IF_ERROR(check::positive(oil_viscosity, "oil_viscosity"));
    EHCTL_RETURN_IF_ERROR(seal_friction.validate());
    if (!(tank_pressure < relief_pressure))
      return Status::error(StatusCode::kOrdering, "tank_pressure", "must be < relief_pressure");
    EHCTL_RETURN_IF_ERROR(check::positive(bore, "bore"));
    EHCTL_RETURN_IF_ERROR(check::positive(rod, "rod"));
    if (!(rod < bore)) return Status::error(StatusCode::kOrdering, "rod", "must be < bore");
    EHCTL_RETURN_IF_ERROR(check::positive(stroke, "stroke"));
    EHCTL_RETURN_IF_ERROR(check::positive(dead_volume, "dead_volume"));
    EHCTL_RETURN_IF_ERROR(check::positive(bulk_modulus, "bulk_modulus"));
    EHCTL_RETURN_IF_ERROR(check::non_negative(leakage, "leakage"));
    EHCTL_RETURN_IF_ERROR(check::positive(mass, "mass"));
    EHCTL_RETURN_IF_ERROR(check::finite(spring_contact, "spring_contact"));
    if (std::abs(spring_contact) >= stroke / T(2))
      return Status::error(StatusCode::kOutOfRange, "spring_contact", "must lie inside the stroke");
    EHCTL_RETURN_IF_ERROR(check::positive(spring_stiffness_min, "spring_stiffness_min"));
    EHCTL_RETURN_IF_ERROR(check::positive(spring_stiffness_max, "spring_stiffness_max"));
    if (spring_stiffness_max < spring_stiffness_min)
      return Status::error(StatusCode::kOrdering, "spring_stiffness_max",
                           "must be >= spring_stiffness_min");
    EHCTL_RETURN_IF_ERROR(check::positive(spring_full_compression, "spring_full_compression"));
    if (substeps < 1 || substeps > 100000)  // a tick's work stays finite
      return Status::error(StatusCode::kOutOfRange, "substeps", "must be in [1, 100000]");
    return integration.validate();
  }
};

}  // namespace ehctl::plant
