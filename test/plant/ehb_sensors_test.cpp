// The EHB DAQ's pedal-link angle sensor against hand-computed codes: pedal stroke over
// the arm radius, quantised to the angle LSB and clamped to the span; the ECU chain
// turning the angle back into the stroke its Kalman filter and map work on.
#include "ehctl/plant/ehb_sensors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "ehctl/control/ehb_pressure_controller.hpp"
#include "ehctl/estimation/pedal_stroke_filter.hpp"
#include "ehctl/plant/ehb_plant.hpp"

namespace {

using ehctl::control::EhbPressureController;
using ehctl::control::EhbRequestSource;
using ehctl::plant::EhbSensorParams;
using ehctl::plant::EhbSensors;

template <typename T>
class EhbSensorsTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(EhbSensorsTest, Scalars);

// Relative tolerance of a few ulps of T.
template <typename T>
double tolerance(double value) {
  return 4.0 * double(std::numeric_limits<T>::epsilon()) * std::abs(value);
}

template <typename T>
EhbSensorParams<T> noiseless() {
  EhbSensorParams<T> p;
  p.pedal_noise_lsb = T(0);
  p.pressure_noise = T(0);
  return p;
}

// Pedal angle of one noiseless sample at pedal stroke `stroke` [m].
template <typename T>
T angle_at(EhbSensors<T>& sensors, T stroke) {
  const ehctl::plant::EhbPlant<T> plant;
  return sensors.sample(plant.initial_state(), stroke, 1).pedal_angle;
}

TYPED_TEST(EhbSensorsTest, NoiselessPedalStrokeGivesTheRoundedAngleCode) {
  using T = TypeParam;
  EhbSensors<T> sensors(noiseless<T>(), 3);
  ASSERT_TRUE(sensors.status());
  // 12 bit over 0.6 rad: LSB 0.6/4096 = 146.484375 µrad.
  const double lsb = 0.6 / 4096;
  EXPECT_NEAR(double(sensors.params().pedal_angle_quantum()), lsb, tolerance<T>(lsb));
  // 10 mm on the 0.25 m arm: 0.04 rad = 273.07 LSB -> code 273 (nearest, as sample_adc).
  EXPECT_NEAR(double(angle_at(sensors, T(0.010))), 273 * lsb, tolerance<T>(273 * lsb));
  // 100 mm: 0.4 rad = 2730.67 LSB -> code 2731.
  EXPECT_NEAR(double(angle_at(sensors, T(0.100))), 2731 * lsb, tolerance<T>(2731 * lsb));
  // Range clamp: 200 mm is 0.8 rad, beyond the 0.6 rad span; a negative stroke reads 0.
  EXPECT_EQ(angle_at(sensors, T(0.200)), T(0.6));
  EXPECT_EQ(angle_at(sensors, T(-0.001)), T(0));
}

TYPED_TEST(EhbSensorsTest, TheChainRecoversTheStrokeFromTheAngleCode) {
  using T = TypeParam;
  using Chain = EhbPressureController<T>;
  EhbSensors<T> sensors(noiseless<T>(), 3);
  const Chain chain(Chain::Params::from_plant(ehctl::plant::EhbParams<T>{}, sensors.params()));
  ASSERT_TRUE(chain.status());
  EXPECT_EQ(chain.params().pedal_arm_radius, T(0.25));
  // Code 273 back through the arm: 273 · 0.6/4096 · 0.25 = 273 · 36.62 µm = 9.9976 mm,
  // 10 mm to within half a stroke LSB.
  const double stroke = 273 * 0.6 / 4096 * 0.25;
  const T angle = angle_at(sensors, T(0.010));
  EXPECT_NEAR(double(chain.pedal_stroke(angle)), stroke, tolerance<T>(stroke));
  // Held, the pedal filter converges to that stroke and the map works on it.
  typename Chain::Input in;
  in.source = EhbRequestSource::kPedal;
  in.pedal_angle = angle;
  auto s = chain.initial_state();
  typename Chain::Output out;
  for (int k = 0; k < 3000; ++k) out = chain.step(s, in);
  using Filter = ehctl::estimation::SteadyStatePedalStrokeFilter<T>;
  EXPECT_NEAR(double(Filter::stroke(s.pedal)), stroke, 1e-3 * stroke);
  const ehctl::control::PressureMap<T> map(chain.params().map);
  EXPECT_NEAR(double(out.reference), double(map.pressure(T(stroke))), 1e2);
}

TYPED_TEST(EhbSensorsTest, ControllerArmRadiusIsTheSensorsOne) {
  using T = TypeParam;
  using Chain = EhbPressureController<T>;
  EhbSensorParams<T> sensors;
  sensors.pedal_arm_radius = T(0.3);
  const Chain chain(Chain::Params::from_plant(ehctl::plant::EhbParams<T>{}, sensors));
  ASSERT_TRUE(chain.status());
  EXPECT_NEAR(double(chain.pedal_stroke(T(0.1))), 0.03, tolerance<T>(0.03));
  auto p = chain.params();
  p.pedal_arm_radius = T(0);
  EXPECT_EQ(std::string(Chain(p).status().field()), "pedal_arm_radius");
}

TEST(EhbSensors, PedalNoiseIsOneGaussianDrawInLsbBeforeTheOtherChannels) {
  EhbSensors<double> sensors({}, 42);  // 1 LSB rms, 10 kPa rms pressure noise
  ehctl::Random reference(42);
  const ehctl::plant::EhbPlant<double> plant;
  const double lsb = 0.6 / 4096, stroke = 0.050, angle = stroke / 0.25;
  for (int i = 0; i < 50; ++i) {
    const double g = reference.gaussian();
    reference.gaussian();  // master pressure
    reference.gaussian();  // wheel circuit 1
    const double expected = std::round((angle + lsb * g) / lsb) * lsb;
    EXPECT_DOUBLE_EQ(sensors.sample(plant.initial_state(), stroke, 1).pedal_angle, expected) << i;
  }
}

TEST(EhbSensors, DefaultAngleLsbOnTheArmIsTheStrokeLsbTheFilterIsTunedFor) {
  const EhbSensorParams<double> p;
  // 0.6 rad / 4096 · 0.25 m = 150 mm / 4096 = 36.62 µm of pad stroke, exactly (powers of 2).
  EXPECT_EQ(p.pedal_angle_quantum() * p.pedal_arm_radius, 0.150 / 4096);
  EXPECT_EQ(ehctl::estimation::PedalStrokeFilterParams<double>{}.measurement_noise_std,
            ehctl::estimation::pedal_sensor_noise_std(p.pedal_angle_span, p.pedal_bits,
                                                      p.pedal_noise_lsb, p.pedal_arm_radius));
}

TYPED_TEST(EhbSensorsTest, ValidateNamesTheOffendingPedalField) {
  using T = TypeParam;
  const auto field = [](const EhbSensorParams<T>& p) { return std::string(p.validate().field()); };
  EXPECT_TRUE(EhbSensorParams<T>{}.validate());
  EhbSensorParams<T> p;
  p.pedal_arm_radius = T(0);
  EXPECT_EQ(field(p), "pedal_arm_radius");
  p = {};
  p.pedal_angle_span = T(-0.6);
  EXPECT_EQ(field(p), "pedal_angle_span");
  p = {};
  p.pedal_angle_span = std::numeric_limits<T>::quiet_NaN();
  EXPECT_EQ(field(p), "pedal_angle_span");
  for (int bits : {0, 25}) {
    p = {};
    p.pedal_bits = bits;
    EXPECT_EQ(field(p), "pedal_bits") << bits;
  }
  p = {};
  p.pedal_noise_lsb = T(-1);
  EXPECT_EQ(field(p), "pedal_noise_lsb");
  EXPECT_EQ(std::string(EhbSensors<T>(p).status().field()), "pedal_noise_lsb");
}

// The offset shifts the reading before quantisation and the range clamp: 5 MPa with
// +0.05 MPa reads the code nearest 5.05 MPa (6103.5 Pa per LSB: 827 LSB =
// 5.0476 MPa), 0 Pa with -0.05 MPa clamps at 0, and 0 leaves the reading unchanged.
TYPED_TEST(EhbSensorsTest, PressureOffsetShiftsTheReadingBeforeTheAdc) {
  using T = TypeParam;
  auto p = noiseless<T>();
  const double lsb = 25e6 / 4096.0;
  EhbSensors<T> ideal(p);
  EXPECT_NEAR(double(ideal.adc(T(5e6))), 819 * lsb, tolerance<T>(819 * lsb));
  p.pressure_offset = T(0.05e6);
  EhbSensors<T> high(p);
  EXPECT_NEAR(double(high.adc(T(5e6))), 827 * lsb, tolerance<T>(827 * lsb));
  p.pressure_offset = T(-0.05e6);
  EhbSensors<T> low(p);
  EXPECT_EQ(low.adc(T(0)), T(0));
  EXPECT_NEAR(double(low.adc(T(5e6))), 811 * lsb, tolerance<T>(811 * lsb));
  p.pressure_offset = T(30e6);
  EXPECT_EQ(std::string(p.validate().field()), "pressure_offset");
  p.pressure_offset = std::numeric_limits<T>::infinity();
  EXPECT_EQ(std::string(p.validate().field()), "pressure_offset");
}

}  // namespace
