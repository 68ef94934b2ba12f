// EHS plant against physics that does not come from the plant code: the annulus area,
// the orifice law by hand, the relief valve's limit, volume conservation of sealed
// chambers (closed-form isothermal-linear solution), static equilibrium p·A = F_spring,
// the spring's stiffness curve, and zero allocations per step.
#include "ehctl/plant/ehs_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "ehctl/friction/coulomb_viscous.hpp"
#include "ehctl/plant/ehs_sensors.hpp"
#include "malloc_counter.hpp"
#include "pure_viscous.hpp"

namespace {

using ehctl::plant::EhsParams;
using ehctl::plant::EhsPlant;
using ehctl::plant::EhsFrictionModel;
using Viscous = ehctl::friction::CoulombViscous<double>;

TEST(EhsParamsTest, PaperBGeometry) {
  const EhsParams<double> p;
  ASSERT_TRUE(p.validate());
  EXPECT_NEAR(p.area(), 6.41e-4, 0.01e-4);  // paper B: annulus 6.41e-4 m²
  EXPECT_NEAR(p.area(), M_PI / 4 * (0.04 * 0.04 - 0.028 * 0.028), 1e-12);
  // 11 cc/rev × 1450 rpm × 0.95 = 15.2 L/min.
  EXPECT_NEAR(p.pump_flow() * 60e3, 15.15, 0.01);
  // The 3000 N command plus Table 2's 456 N stiction needs < 2/3 of the supply.
  EXPECT_LT((3000 + 456.037) / p.area(), 2.0 / 3.0 * p.relief_pressure);
}

TEST(EhsParamsTest, ValidationNamesTheField) {
  EhsParams<double> p;
  p.rod = 0.05;
  EXPECT_STREQ(p.validate().field(), "rod");
  p = {};
  p.spring_stiffness_max = 1e5;
  EXPECT_STREQ(p.validate().field(), "spring_stiffness_max");
  p = {};
  p.bulk_modulus = -1;
  EXPECT_STREQ(p.validate().field(), "bulk_modulus");
  p = {};
  p.substeps = 0;
  EXPECT_STREQ(p.validate().field(), "substeps");
}

TEST(EhsSpringTest, StiffnessRisesFrom180To220kNPerM) {
  const EhsParams<double> p;
  EXPECT_DOUBLE_EQ(p.spring_force(-0.01), 0.0);  // not in contact
  EXPECT_NEAR(p.spring_stiffness(1e-9), 180e3, 1e-2);  // + 2e6 N/m² × 1 nm
  EXPECT_NEAR(p.spring_stiffness(0.010), 200e3, 1e-6);
  EXPECT_NEAR(p.spring_stiffness(0.030), 220e3, 1e-6);
  // Force is the integral of the stiffness: k_min·δ + (Δk/δ_full)·δ²/2 by hand.
  EXPECT_NEAR(p.spring_force(0.010), 180e3 * 0.01 + 2e6 * 0.01 * 0.01 / 2, 1e-9);
  EXPECT_NEAR(p.spring_force(0.025), 4000 + 220e3 * 0.005, 1e-9);
  for (double y : {0.001, 0.007, 0.0199, 0.024}) {
    const double h = 1e-7;
    EXPECT_NEAR((p.spring_force(y + h) - p.spring_force(y - h)) / (2 * h), p.spring_stiffness(y),
                0.5);
    EXPECT_NEAR(p.spring_position(p.spring_force(y)), y, 1e-12);
  }
}

TEST(EhsPlantTest, OrificeFlowMatchesHandValue) {
  EhsParams<double> no_land_leakage;
  no_land_leakage.valve_radial_clearance = 0;
  const EhsPlant<double> plant(no_land_leakage);
  // x_v = 0.5, p_s = 10 MPa, p1 = 3 MPa, p2 = 2 MPa:
  // Q1 = C_d·w·(0.5·x_max)·sqrt(2/ρ·7e6), Q2 = −C_d·w·(0.5·x_max)·sqrt(2/ρ·2e6).
  const auto q = plant.valve_flows(0.5, 3e6, 2e6, 10e6);
  const double k = 0.61 * 0.0314159 * 0.5 * 3e-4;
  EXPECT_NEAR(q.q1, k * std::sqrt(2.0 / 870 * 7e6), 1e-12);
  EXPECT_NEAR(q.q2, -k * std::sqrt(2.0 / 870 * 2e6), 1e-12);
  EXPECT_NEAR(q.supply, q.q1, 1e-15);
  // Closed centre: no flow at x_v = 0 whatever the pressures.
  const auto closed = plant.valve_flows(0.0, 9e6, 1e6, 10e6);
  EXPECT_EQ(closed.q1, 0.0);
  EXPECT_EQ(closed.q2, 0.0);
  // Negative opening mirrors: P→B, A→T.
  const auto neg = plant.valve_flows(-0.5, 2e6, 3e6, 10e6);
  EXPECT_NEAR(neg.q2, k * std::sqrt(2.0 / 870 * 7e6), 1e-12);
  EXPECT_NEAR(neg.q1, -k * std::sqrt(2.0 / 870 * 2e6), 1e-12);
}

TEST(EhsPlantTest, ReliefValveLimitsSupplyPressure) {
  EhsParams<double> p;
  p.spring_connected = false;
  p.valve_radial_clearance = 0;  // a valve that seals the pump completely
  const EhsPlant<double> plant(p);
  auto s = plant.equilibrium_state(0.0);
  s.supply_pressure = 0;  // pump starting against a closed valve
  double peak = 0;
  for (int k = 0; k < 300; ++k) {
    plant.step(s, 0.0, 1e-3);
    peak = std::max(peak, s.supply_pressure);
  }
  // Steady: all pump flow over the relief at p_cr + Q_pump/K_r = 10.5 MPa.
  EXPECT_NEAR(s.supply_pressure, 10e6 + 0.5e6, 1e3);
  EXPECT_LT(peak, 10.6e6);
  EXPECT_NEAR(s.relief_flow, p.pump_flow(), 1e-9);
  // Valve wide open, piston running free: the pump flow is shared, pressure stays below.
  s = plant.equilibrium_state(0.0);
  s.position = -0.2;
  for (int k = 0; k < 500; ++k) {
    plant.step(s, 1.0, 1e-3);
    EXPECT_LE(s.supply_pressure, 10.55e6);
  }
  // The piston cannot run faster than the pump delivers: v ≤ Q_pump/A.
  EXPECT_LE(s.velocity, p.pump_flow() / p.area() * 1.001);
  EXPECT_GT(s.velocity, 0.5 * p.pump_flow() / p.area());
}

// Sealed chambers (valve closed, no leakage, spring off): with dp_i/dt = ∓β·A·ẏ/V_i the
// pressures are p1 = p1₀ − β·ln((V0 + A·y)/V0), p2 = p2₀ − β·ln((V0 − A·y)/V0); the
// piston settles (viscous friction only) where p1 = p2. Solve that by bisection.
TEST(EhsPlantTest, SealedChambersConserveOilVolume) {
  EhsParams<double> p;
  p.spring_connected = false;
  p.leakage = 0;
  p.valve_radial_clearance = 0;
  const EhsPlant<double, Viscous> plant(p, ehctl_test::pure_viscous(3000));
  auto s = plant.equilibrium_state(0.0);
  s.p1 = 8e6;
  s.p2 = 2e6;
  for (int k = 0; k < 2000; ++k) plant.step(s, 0.0, 1e-3);
  const double beta = p.bulk_modulus, a = p.area(), v0 = p.chamber_volume_mid();
  auto gap = [&](double y) {
    return (8e6 - beta * std::log((v0 + a * y) / v0)) - (2e6 - beta * std::log((v0 - a * y) / v0));
  };
  double lo = 0, hi = 0.01;
  for (int i = 0; i < 100; ++i) ((gap(0.5 * (lo + hi)) > 0) ? lo : hi) = 0.5 * (lo + hi);
  const double y = 0.5 * (lo + hi);
  EXPECT_NEAR(s.position, y, 1e-3 * y);
  EXPECT_NEAR(s.p1, 8e6 - beta * std::log((v0 + a * y) / v0), 2e3);
  EXPECT_NEAR(s.p2, s.p1, 2e3);
  EXPECT_NEAR(s.velocity, 0.0, 1e-6);
}

TEST(EhsPlantTest, StaticEquilibriumPressureForceEqualsSpringForce) {
  const EhsParams<double> p;
  const EhsPlant<double, Viscous> plant(p, ehctl_test::pure_viscous(3000));
  auto s = plant.equilibrium_state(0.0);
  // Chambers pressurised for 2000 N of push with the spring not yet compressed.
  s.p1 = 5e6 + 1000 / p.area();
  s.p2 = 5e6 - 1000 / p.area();
  for (int k = 0; k < 3000; ++k) plant.step(s, 0.0, 1e-3);
  const double pressure_force = (s.p1 - s.p2) * p.area();
  EXPECT_NEAR(pressure_force, p.spring_force(s.position), 0.5);
  // The compression is where k_min·δ + Δk/(2δ_full)·δ² equals that force (hand formula).
  const double delta = s.position;
  EXPECT_NEAR(180e3 * delta + 2e6 / 2 * delta * delta, pressure_force, 0.5);
  EXPECT_GT(delta, 0.0);
  EXPECT_LT(pressure_force, 2000.0);  // oil compression took part of the push
}

TEST(EhsPlantTest, EquilibriumStateIsAtRest) {
  EhsParams<double> p;
  p.leakage = 0;  // with leakage the spring slowly pushes oil across the piston
  p.valve_radial_clearance = 0;  // and through the valve's lands
  const EhsPlant<double> plant(p);
  auto s = plant.equilibrium_state(1650.0);
  EXPECT_NEAR(plant.spring_force(s), 1650.0, 1e-9);
  EXPECT_NEAR(plant.pressure_force(s), 1650.0, 1e-6);
  for (int k = 0; k < 100; ++k) plant.step(s, 0.0, 1e-3);
  EXPECT_NEAR(plant.spring_force(s), 1650.0, 1.0);
  EXPECT_NEAR(s.velocity, 0.0, 1e-4);
}

template <typename T>
class EhsPlantTyped : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(EhsPlantTyped, Scalars);

TYPED_TEST(EhsPlantTyped, TenThousandStepsAllocateNothingAndStayFinite) {
  using T = TypeParam;
  const EhsPlant<T> plant;
  ehctl::plant::EhsSensors<T> sensors;
  auto s = plant.equilibrium_state(T(300));
  T sum = 0;
  ehctl::test::AllocationCounter counter;
  for (int k = 0; k < 10000; ++k) {
    const T u = T(0.02) * std::sin(T(k) * T(0.003));
    plant.step(s, u, T(1e-3));
    sum += sensors.sample(s, plant.spring_force(s)).load_cell;
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_TRUE(std::isfinite(s.p1) && std::isfinite(s.p2) && std::isfinite(s.position));
}

}  // namespace

// The valve's land leakage (Merritt's practical critical-centre valve): with the spool
// at null each chamber gains G·(p_s − p) from the supply and loses G·(p − p_t) to tank,
// G = π·r_c²·w/(32μ) = π·25e-12·0.0314159/(32·0.0348) = 2.2147e-12 m³/(s·Pa).
TEST(EhsPlantTest, LandLeakageAtNullMatchesHandValue) {
  const EhsPlant<double> plant;
  const double g = 3.14159265358979 * 25e-12 * 0.0314159 / (32 * 0.0348);
  EXPECT_NEAR(plant.params().land_leakage(), g, 1e-18);
  const auto q = plant.valve_flows(0.0, 7e6, 3e6, 10e6);
  EXPECT_NEAR(q.q1, g * (10e6 - 7e6) - g * 7e6, 1e-15);  // −4 MPa·G
  EXPECT_NEAR(q.q2, g * (10e6 - 3e6) - g * 3e6, 1e-15);  // +4 MPa·G
  EXPECT_NEAR(q.supply, g * (20e6 - 10e6), 1e-15);
}

// The seal family: every force term × (1 + κ·|p1 − p2| + a·sin(2πy/λ)), and σ1 fading as
// exp(−(v/v_s)²). At rest (v = 0, z = 0) the force is 0 whatever the scale; in steady
// sliding (ż = 0) only the scale acts; the plain LuGre family is the model unchanged.
TEST(EhsPlantTest, SealFrictionScalesAndFadesTheMicroDampingByHand) {
  EhsParams<double> p;
  const EhsPlant<double> seal(p);
  p.seal_friction.model = EhsFrictionModel::kLugre;
  const EhsPlant<double> lugre(p);
  const auto& lp = seal.friction();
  auto fs = lp.initial_state();
  const double v = 0.005, y = 0.00625;  // sin(2π·y/0.025) = 1
  fs.z = lp.params().positive.g(v) / lp.params().positive.sigma0;  // steady: ż = 0
  const double plain = lp.force(fs, v);
  EXPECT_DOUBLE_EQ(lugre.true_friction(fs, v, 7e6, 2e6, y), plain);
  const double scale = 1 + 3.5e-8 * 5e6 + 0.02 * 1.0;
  EXPECT_NEAR(seal.true_friction(fs, v, 7e6, 2e6, y), scale * plain, 1e-9 * plain);
  // Off steady state: σ1·ż is multiplied by exp(−(v/v_s)²).
  fs.z = 0;
  const double zdot = lp.bristle_rate(fs, v);
  const double fade = std::exp(-(v / 0.00756) * (v / 0.00756));
  const double expect = 1000 * fade * zdot + 175.202 * v;
  EXPECT_NEAR(seal.true_friction(fs, v, 5e6, 5e6, 0.0), expect, 1e-9);
}
