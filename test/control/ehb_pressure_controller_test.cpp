// The ECU chain (pedal filter → map → SMC/PID + compensation) as a unit.
#include "ehctl/control/ehb_pressure_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ehctl/plant/ehb_plant.hpp"
#include "ehctl/plant/ehb_sensors.hpp"
#include "malloc_counter.hpp"

namespace {

using ehctl::control::EhbControllerType;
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

TYPED_TEST(EhbChainTest, HeldPedalGivesTheMapPressureAndZeroRate) {
  using T = TypeParam;
  const auto chain = make_chain<T>();
  ASSERT_TRUE(chain.status());
  auto s = chain.initial_state();
  typename EhbPressureController<T>::Input in;
  in.source = EhbRequestSource::kPedal;
  in.pedal_stroke = T(0.080);  // 80 mm of pedal → 23.53 mm push rod → d = 20.73 mm
  for (int k = 0; k < 2000; ++k) chain.step(s, in);
  const double d = 0.080 / 3.4 - 2.8e-3;
  EXPECT_NEAR(double(s.pressure_desired), 1e8 * d + 8e9 * d * d, 2e3);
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
  EXPECT_GT(chain.step(s, in), T(0.5));
  // Released and at home: the motor rests.
  in.pressure_request = T(0);
  EXPECT_EQ(chain.step(s, in), T(0));
}

TYPED_TEST(EhbChainTest, NonFiniteSensorValuesNeverReachTheCommand) {
  using T = TypeParam;
  for (auto type : {EhbControllerType::kSlidingMode, EhbControllerType::kPid}) {
    const auto chain = make_chain<T>(type);
    auto s = chain.initial_state();
    typename EhbPressureController<T>::Input in;
    in.pressure_request = T(5e6);
    in.master_pressure = T(0);
    chain.step(s, in);            // encoder zeroed at home
    in.encoder_counts = 20000;    // piston past the idle stroke
    in.master_pressure = T(4e6);
    chain.step(s, in);
    const T held = chain.step(s, in);
    for (T bad : {std::numeric_limits<T>::quiet_NaN(), std::numeric_limits<T>::infinity()}) {
      in.master_pressure = bad;
      const T u = chain.step(s, in);
      EXPECT_TRUE(std::isfinite(u));
      EXPECT_EQ(u, held);
      EXPECT_TRUE(s.fault);
    }
    in.source = EhbRequestSource::kPedal;
    in.master_pressure = T(4e6);
    in.pedal_stroke = std::numeric_limits<T>::quiet_NaN();
    EXPECT_TRUE(std::isfinite(chain.step(s, in)));
    // Inside the idle stroke, where the pressure signal is not fed back, too.
    const auto fresh = make_chain<T>(type);
    auto f = fresh.initial_state();
    in.source = EhbRequestSource::kPressure;
    in.encoder_counts = 0;
    in.master_pressure = std::numeric_limits<T>::quiet_NaN();
    EXPECT_EQ(fresh.step(f, in), T(0));
    EXPECT_TRUE(f.fault);
  }
}

TEST(EhbChainAllocation, TenThousandControllerStepsAndPlantTicksAllocateNothing) {
  const ehctl::plant::EhbPlant<double> plant;
  ehctl::plant::EhbSensors<double> sensors({}, 7);
  const auto chain = make_chain<float>();
  auto ps = plant.initial_state();
  auto cs = chain.initial_state();
  ehctl::test::AllocationCounter counter;
  for (int k = 0; k < 10000; ++k) {
    const double pedal = 0.05 * (1.0 - std::cos(k * 2e-3));  // filter + map + SMC + comp
    const auto m = sensors.sample(ps, pedal, 1);
    EhbPressureController<float>::Input in;
    in.source = EhbRequestSource::kPedal;
    in.pedal_stroke = float(m.pedal_stroke);
    in.encoder_counts = m.encoder_counts;
    in.master_pressure = float(m.master_pressure);
    const float u = chain.step(cs, in);
    ehctl::plant::EhbInput<double> pi;
    pi.motor_torque = u;
    pi.push_rod_stroke = pedal / 3.4;
    plant.step(ps, pi, 1e-3);
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_GT(ps.master_pressure, 1e5);  // the loop really braked
}

}  // namespace
