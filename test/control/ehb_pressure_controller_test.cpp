// The ECU chain (pedal filter → map → SMC/PID/fuzzy + compensation) as a unit, and the
// EHB fuzzy controller against hand-computed points of its rule tables.
#include "ehctl/control/ehb_pressure_controller.hpp"
#include "ehctl/control/ehb_fuzzy_pressure.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

#include "ehctl/plant/ehb_plant.hpp"
#include "ehctl/plant/ehb_sensors.hpp"
#include "malloc_counter.hpp"

namespace {

using ehctl::control::EhbControllerType;
using ehctl::control::EhbFuzzyPressure;
using ehctl::control::EhbPressureController;
using ehctl::control::EhbRequestSource;

template <typename T>
class EhbChainTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(EhbChainTest, Scalars);

template <typename T>
EhbPressureController<T> make_chain(EhbControllerType type = EhbControllerType::kSlidingMode) {
  auto p = EhbPressureController<T>::Params::from_plant(ehctl::plant::EhbParams<T>{});
  p.controller = type;
  return EhbPressureController<T>(p);
}

// One pedal linkage: the plant's push rod and the controller's map use the plant's ratio.
TYPED_TEST(EhbChainTest, PedalRatioIsThePlantsOneOnBothSides) {
  using T = TypeParam;
  ehctl::plant::EhbParams<T> plant;
  EXPECT_EQ(plant.pedal_ratio, T(3.4));  // paper A §4
  plant.pedal_ratio = T(4);
  EXPECT_EQ(plant.push_rod_stroke(T(0.1)), T(0.025));
  const auto p = EhbPressureController<T>::Params::from_plant(plant);
  EXPECT_EQ(p.map.pedal_ratio, T(4));
  EXPECT_EQ(ehctl::control::PressureMap<T>(p.map).push_rod_stroke(T(0.1)), T(0.025));
  plant.pedal_ratio = T(0);
  EXPECT_EQ(std::string(plant.validate().field()), "pedal_ratio");
}

TYPED_TEST(EhbChainTest, HeldPedalGivesTheMapPressureAndZeroRate) {
  using T = TypeParam;
  const auto chain = make_chain<T>();
  ASSERT_TRUE(chain.status());
  auto s = chain.initial_state();
  typename EhbPressureController<T>::Input in;
  in.source = EhbRequestSource::kPedal;
  // 0.32 rad on the 0.25 m arm = 80 mm of pedal → 23.53 mm push rod → d = 20.73 mm
  in.pedal_angle = T(0.32);
  typename EhbPressureController<T>::Output out;
  for (int k = 0; k < 2000; ++k) out = chain.step(s, in);
  const double d = 0.080 / 3.4 - 2.8e-3;
  EXPECT_NEAR(double(out.reference), 1e8 * d + 8e9 * d * d, 2e3);
  EXPECT_NEAR(double(s.pressure_desired_rate), 0.0, 1e3);
}

TYPED_TEST(EhbChainTest, InsideTheIdleStrokeTheVirtualPressureDrivesThePistonForward) {
  using T = TypeParam;
  const auto chain = make_chain<T>();
  auto s = chain.initial_state();
  typename EhbPressureController<T>::Input in;
  in.source = EhbRequestSource::kPressure;
  in.pressure_request = T(1e6);
  // Piston at home, sensor reads 0: the chain must push (positive torque) at once.
  EXPECT_GT(chain.step(s, in).command, T(0.5));
  // Released and at home: the motor rests.
  in.pressure_request = T(0);
  EXPECT_EQ(chain.step(s, in).command, T(0));
}

TYPED_TEST(EhbChainTest, NonFiniteSensorValuesNeverReachTheCommand) {
  using T = TypeParam;
  for (auto type :
       {EhbControllerType::kSlidingMode, EhbControllerType::kPid, EhbControllerType::kFuzzy}) {
    const auto chain = make_chain<T>(type);
    auto s = chain.initial_state();
    typename EhbPressureController<T>::Input in;
    in.pressure_request = T(5e6);
    in.master_pressure = T(0);
    chain.step(s, in);          // encoder zeroed at home
    in.encoder_counts = 20000;  // piston past the idle stroke
    in.master_pressure = T(4e6);
    chain.step(s, in);
    const T held = chain.step(s, in).command;
    for (T bad : {std::numeric_limits<T>::quiet_NaN(), std::numeric_limits<T>::infinity()}) {
      in.master_pressure = bad;
      const auto out = chain.step(s, in);
      EXPECT_TRUE(std::isfinite(out.command));
      EXPECT_EQ(out.command, held);
      EXPECT_TRUE(out.fault);
    }
    EXPECT_EQ(s.fault_count, 2u);
    in.source = EhbRequestSource::kPedal;
    in.master_pressure = T(4e6);
    in.pedal_angle = std::numeric_limits<T>::quiet_NaN();
    const auto rejected = chain.step(s, in);
    EXPECT_TRUE(std::isfinite(rejected.command));
    EXPECT_TRUE(rejected.fault);  // the filter predicted over the rejected sample
    // Inside the idle stroke, where the pressure signal is not fed back, too.
    const auto fresh = make_chain<T>(type);
    auto f = fresh.initial_state();
    in.source = EhbRequestSource::kPressure;
    in.encoder_counts = 0;
    in.master_pressure = std::numeric_limits<T>::quiet_NaN();
    const auto idle = fresh.step(f, in);
    EXPECT_EQ(idle.command, T(0));
    EXPECT_TRUE(idle.fault);
  }
}

TYPED_TEST(EhbChainTest, InvalidParametersGiveZeroTorqueWithTheFault) {
  using T = TypeParam;
  auto p = EhbPressureController<T>::Params::from_plant(ehctl::plant::EhbParams<T>{});
  p.pedal_smc.lambda = T(0);
  const EhbPressureController<T> chain(p);
  ASSERT_FALSE(chain.status());
  auto s = chain.initial_state();
  typename EhbPressureController<T>::Input in;
  in.pressure_request = T(5e6);
  const auto out = chain.step(s, in);
  EXPECT_TRUE(out.fault);
  EXPECT_EQ(out.command, T(0));
  EXPECT_EQ(s.fault_count, 1u);
}

// What the ECU reads from one DAQ sample under the pedal.
EhbPressureController<float>::Input pedal_input(const ehctl::plant::EhbMeasurement<double>& m) {
  EhbPressureController<float>::Input in;
  in.source = EhbRequestSource::kPedal;
  in.pedal_angle = float(m.pedal_angle);
  in.encoder_counts = m.encoder_counts;
  in.master_pressure = float(m.master_pressure);
  return in;
}

TEST(EhbChainAllocation, TenThousandControllerStepsAndPlantTicksAllocateNothing) {
  for (auto type :
       {EhbControllerType::kSlidingMode, EhbControllerType::kPid, EhbControllerType::kFuzzy}) {
    const ehctl::plant::EhbPlant<double> plant;
    ehctl::plant::EhbSensors<double> sensors({}, 7);
    const auto chain = make_chain<float>(type);
    auto ps = plant.initial_state();
    auto cs = chain.initial_state();
    ehctl::test::AllocationCounter counter;
    for (int k = 0; k < 10000; ++k) {
      const double pedal = 0.05 * (1.0 - std::cos(k * 2e-3));  // filter + map + ctl + comp
      ehctl::plant::EhbInput<double> pi;
      pi.motor_torque = chain.step(cs, pedal_input(sensors.sample(ps, pedal, 1))).command;
      pi.push_rod_stroke = pedal / 3.4;
      plant.step(ps, pi, 1e-3);
    }
    EXPECT_EQ(counter.count(), 0u) << int(type);
    EXPECT_GT(ps.master_pressure, 1e5) << int(type);  // the loop really braked
    EXPECT_EQ(cs.fault_count, 0u) << int(type);
  }
}

// --- The fuzzy controller on the EHB -------------------------------------------------

template <typename T>
class EhbFuzzyTest : public ::testing::Test {};
TYPED_TEST_SUITE(EhbFuzzyTest, Scalars);

TYPED_TEST(EhbFuzzyTest, HandComputedPointsOfTheRuleTables) {
  using T = TypeParam;
  const EhbFuzzyPressure<T> fuzzy;  // E = 0.5 MPa, E_d = 4e7 Pa/s, E_f = U = 3 N·m
  ASSERT_TRUE(fuzzy.status());
  const T tol = std::is_same<T, float>::value ? T(2e-6) : T(1e-12);
  // e = E/6: ZE and PS at ½ each; T̂_f = 0 (ZE): module 1 fires (ZE,ZE)→ZE and
  // (PS,ZE)→PS at ½; the aggregate is a trapezoid symmetric about 1/6, m = 1/6. Module 2
  // with ė = 0 does the same: u_n = 1/6, T_fz = 3/6 N·m.
  auto out = fuzzy.evaluate(T(5e5) / T(6), T(0), T(0));
  ASSERT_TRUE(out.ok);
  EXPECT_NEAR(double(out.modified_error), 1.0 / 6, tol);
  EXPECT_NEAR(double(out.torque), 0.5, 3 * tol);
  // Add T̂_f = E_f/6: four rules at ½, (ZE,ZE)→ZE, (ZE,PS)→PS, (PS,ZE)→PS and the
  // breakaway cell (PS,PS)→PB. Aggregate: the trapezoid above (area 5/12, centroid 1/6)
  // and one on [2/3, 4/3] (area 1/4, centroid 1): m = (5/72 + 1/4)/(2/3) = 23/48.
  // Module 2: m = 23/48 is PS 9/16, PM 7/16; ė = 0 → ZE, so PS clipped at 9/16 and PM at
  // 7/16; integrating that piecewise-linear aggregate by hand: u_n = 925/1914.
  out = fuzzy.evaluate(T(5e5) / T(6), T(0), T(0.5));
  ASSERT_TRUE(out.ok);
  EXPECT_NEAR(double(out.modified_error), 23.0 / 48, tol);
  EXPECT_NEAR(double(out.torque), 3.0 * 925 / 1914, 3 * tol);
  // e = E/3 (PS), ė = E_d/3 (PS): (PS,PS)→PM alone, T_fz = 2/3·U.
  out = fuzzy.evaluate(T(5e5) / T(3), T(4e7) / T(3), T(0));
  EXPECT_NEAR(double(out.torque), 2.0, 3 * tol);
}

TYPED_TEST(EhbFuzzyTest, OddSaturatedAndAgreesAcrossScalars) {
  using T = TypeParam;
  const EhbFuzzyPressure<T> fuzzy;
  const EhbFuzzyPressure<double> reference;
  for (double e : {-2e6, -4e5, -1e5, -1e4, 0.0, 3e3, 7e4, 2.2e5, 6e5})
    for (double de : {-1e8, -1e7, 0.0, 5e6, 3e7})
      for (double f : {-0.2, 0.0, 0.15}) {
        const auto a = fuzzy.evaluate(T(e), T(de), T(f));
        const auto b = fuzzy.evaluate(T(-e), T(-de), T(-f));
        ASSERT_TRUE(a.ok && b.ok);
        EXPECT_NEAR(double(a.torque), -double(b.torque), 1e-5) << e << " " << de << " " << f;
        EXPECT_LE(std::abs(double(a.torque)), 3.0 + 1e-6);
        // float against double: rounding only (< 1e-5 of U).
        EXPECT_NEAR(double(a.torque), reference.evaluate(e, de, f).torque, 3e-5);
        // Without a friction estimate more error never asks for less torque (module 2 is
        // monotone; module 1's breakaway cells make it non-monotone in e where T̂_f ≠ 0).
        if (f == 0.0) {
          EXPECT_GE(double(fuzzy.evaluate(T(e + 1e5), T(de), T(f)).torque),
                    double(a.torque) - 1e-6);
        }
      }
  // Far beyond the universes: the full torque U, either way.
  EXPECT_NEAR(double(fuzzy.evaluate(T(1e7), T(1e9), T(1)).torque), 3.0, 1e-5);
  EXPECT_NEAR(double(fuzzy.evaluate(T(-1e7), T(-1e9), T(-1)).torque), -3.0, 1e-5);
  EXPECT_FALSE(fuzzy.evaluate(std::numeric_limits<T>::quiet_NaN(), T(0), T(0)).ok);
  EXPECT_FALSE(fuzzy.evaluate(T(0), std::numeric_limits<T>::infinity(), T(0)).ok);
  typename EhbFuzzyPressure<T>::Params bad;
  bad.error_rate_scale = T(0);
  EXPECT_EQ(std::string(EhbFuzzyPressure<T>(bad).status().field()), "error_rate_scale");
}

TYPED_TEST(EhbChainTest, FuzzyChainIsLoadFeedForwardPlusTheTables) {
  using T = TypeParam;
  auto p = EhbPressureController<T>::Params::from_plant(ehctl::plant::EhbParams<T>{});
  p.controller = EhbControllerType::kFuzzy;
  p.friction_compensation = false;
  const EhbPressureController<T> chain(p);
  ASSERT_TRUE(chain.status());
  auto s = chain.initial_state();
  typename EhbPressureController<T>::Input in;
  in.pressure_request = T(5e6);
  chain.step(s, in);          // encoder zeroed at home
  in.encoder_counts = 20000;  // past the idle stroke; the rotor then rests (ω → 0)
  in.master_pressure = T(5e6) - T(5e5) / T(6);
  T u = T(0);
  typename EhbPressureController<T>::Output out;
  for (int k = 0; k < 50; ++k) out = chain.step(s, in);
  u = out.command;
  // e = E/6, ė = −K_h·ω = 0, no compensation: the load torque at the measured pressure,
  // c_p·p, plus U/6.
  const double c_p = double(p.load_torque_per_pa);
  EXPECT_NEAR(double(u), c_p * double(in.master_pressure) + 0.5, 1e-5);
  EXPECT_NEAR(double(out.fuzzy_modified_error), 1.0 / 6, 1e-6);
  // Far below the target: the load torque plus U, clamped to the motor's limit.
  in.master_pressure = T(0.5e6);
  EXPECT_EQ(chain.step(s, in).command, p.smc.torque_limit);
  // Far above it: (NB, ZE) → NB fires alone, u_n = −1, the torque c_p·p − U.
  in.pressure_request = T(0.5e6);
  in.master_pressure = T(15e6);
  const auto far_above = chain.step(s, in);
  EXPECT_NEAR(double(far_above.command), c_p * 15e6 - 3.0, 1e-5);
  EXPECT_FALSE(far_above.fault);
}

}  // namespace
