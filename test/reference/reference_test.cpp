// Reference profiles: hand values at and around every edge, validation.
#include "ehctl/reference/reference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "malloc_counter.hpp"

namespace {

using namespace ehctl::reference;

template <typename T>
class ReferenceTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(ReferenceTest, Scalars);

TYPED_TEST(ReferenceTest, Step) {
  using T = TypeParam;
  const Step<T> r{T(0.1), T(2), T(5)};
  EXPECT_TRUE(r.validate());
  EXPECT_EQ(r.value(T(0)), T(2));
  EXPECT_EQ(r.value(T(0.0999)), T(2));
  EXPECT_EQ(r(T(0.1)), T(5));
  EXPECT_EQ(r.value(T(10)), T(5));
  EXPECT_EQ(std::string(Step<T>{std::numeric_limits<T>::quiet_NaN()}.validate().field()), "t_step");
}

TYPED_TEST(ReferenceTest, StaircaseGoesUpThenDown) {
  using T = TypeParam;
  const Staircase<T> r{T(0.5), T(1e6), T(1e6), 3, T(1)};  // from 1 MPa, 1 MPa steps
  ASSERT_TRUE(r.validate());
  const T expected[] = {T(1e6), T(2e6), T(3e6), T(4e6), T(3e6), T(2e6), T(1e6), T(1e6)};
  EXPECT_EQ(r.value(T(0.49)), expected[0]);
  for (int k = 0; k < 7; ++k) {  // mid-hold of each step and after the end
    EXPECT_EQ(r.value(T(0.5) + T(k) + T(0.5)), expected[k + 1]) << k;
  }
  EXPECT_EQ(r.value(T(0.5)), T(2e6));  // the step belongs to the new level
  EXPECT_EQ(r.value(T(3.5)), T(3e6));  // first step down
  EXPECT_EQ(r.value(T(1e9)), T(1e6));
  EXPECT_EQ(r.step_count(), 6);
  EXPECT_EQ(r.step_time(4), T(4.5));
  EXPECT_EQ(r.value_before(0), T(1e6));
  EXPECT_EQ(r.value_after(2), T(4e6));
  EXPECT_EQ(r.value_before(3), T(4e6));
  EXPECT_EQ(r.value_after(5), T(1e6));
  Staircase<T> bad = r;
  bad.steps = 0;
  EXPECT_EQ(std::string(bad.validate().field()), "steps");
  bad = r;
  bad.hold_time = T(0);
  EXPECT_EQ(std::string(bad.validate().field()), "hold_time");
  bad = r;
  bad.step_height = T(0);
  EXPECT_EQ(std::string(bad.validate().field()), "step_height");
}

TYPED_TEST(ReferenceTest, RectangularPulseIdealAndRamped) {
  using T = TypeParam;
  const RectangularPulse<T> ideal{T(0.1), T(1.0), T(10e6)};
  ASSERT_TRUE(ideal.validate());
  EXPECT_EQ(ideal.value(T(0.0999)), T(0));
  EXPECT_EQ(ideal.value(T(0.1)), T(10e6));
  EXPECT_EQ(ideal.value(T(1.0999)), T(10e6));
  EXPECT_EQ(ideal.value(T(1.1)), T(0));
  // Ramps of 100 MPa/s: 10 MPa reached 0.1 s after the start, released over 0.1 s.
  const RectangularPulse<T> ramped{T(0.1), T(1.0), T(10e6), T(0), T(100e6)};
  ASSERT_TRUE(ramped.validate());
  EXPECT_EQ(ramped.value(T(0.1)), T(0));
  EXPECT_NEAR(double(ramped.value(T(0.15))), 5e6, 5.0);
  EXPECT_NEAR(double(ramped.value(T(0.5))), 10e6, 1e-6);
  EXPECT_NEAR(double(ramped.value(T(1.15))), 5e6, 5.0);
  EXPECT_EQ(ramped.value(T(1.3)), T(0));
  // A pulse shorter than its ramp: falls from where the rise got to (2 MPa at 0.02 s).
  const RectangularPulse<T> short_pulse{T(0), T(0.02), T(10e6), T(0), T(100e6)};
  EXPECT_NEAR(double(short_pulse.value(T(0.02))), 2e6, 2.0);
  EXPECT_NEAR(double(short_pulse.value(T(0.03))), 1e6, 2.0);
  EXPECT_EQ(short_pulse.value(T(0.05)), T(0));
  // Downward pulse from a base.
  const RectangularPulse<T> dip{T(0), T(1), T(1), T(3), T(4)};
  EXPECT_NEAR(double(dip.value(T(0.25))), 2.0, 1e-6);
  EXPECT_NEAR(double(dip.value(T(0.9))), 1.0, 1e-6);
  RectangularPulse<T> bad = ideal;
  bad.ramp_rate = T(0);
  EXPECT_EQ(std::string(bad.validate().field()), "ramp_rate");
  bad = ideal;
  bad.duration = T(-1);
  EXPECT_EQ(std::string(bad.validate().field()), "duration");
}

TYPED_TEST(ReferenceTest, SineAndSquare) {
  using T = TypeParam;
  const auto sine = Sine<T>::between(T(300), T(3000), T(6));
  ASSERT_TRUE(sine.validate());
  EXPECT_NEAR(double(sine.value(T(0))), 300.0, 1e-3);
  EXPECT_NEAR(double(sine.value(T(1.5))), 1650.0, 1e-3);
  EXPECT_NEAR(double(sine.value(T(3))), 3000.0, 1e-3);
  EXPECT_NEAR(double(sine.value(T(6))), 300.0, 1e-3);
  const Sine<T> plain{T(1), T(2), T(4), T(0), T(0)};  // 1 + 2·sin(π·t/2)
  EXPECT_NEAR(double(plain.value(T(1))), 3.0, 1e-5);
  EXPECT_NEAR(double(plain.value(T(0.5))), 1.0 + 2.0 * std::sin(M_PI / 4), 1e-5);
  // Phase reduction keeps float accurate at long times: t = 6000.5 s ≡ 0.5 s.
  EXPECT_NEAR(double(plain.value(T(4000.5))), 1.0 + 2.0 * std::sin(M_PI / 4), 1e-3);
  Sine<T> bad = plain;
  bad.period = T(0);
  EXPECT_EQ(std::string(bad.validate().field()), "period");

  const Square<T> sq{T(300), T(3000), T(6)};
  ASSERT_TRUE(sq.validate());
  EXPECT_EQ(sq.value(T(-1)), T(300));
  EXPECT_EQ(sq.value(T(0)), T(3000));
  EXPECT_EQ(sq.value(T(2.99)), T(3000));
  EXPECT_EQ(sq.value(T(3.01)), T(300));
  EXPECT_EQ(sq.value(T(6.01)), T(3000));
  const Square<T> duty{T(0), T(1), T(1), T(0.25), T(0.5)};
  EXPECT_EQ(duty.value(T(0.7)), T(1));
  EXPECT_EQ(duty.value(T(0.8)), T(0));
  Square<T> bad_sq = sq;
  bad_sq.high = T(0);
  EXPECT_EQ(std::string(bad_sq.validate().field()), "high");
  bad_sq = sq;
  bad_sq.duty = T(1);
  EXPECT_EQ(std::string(bad_sq.validate().field()), "duty");
}

TYPED_TEST(ReferenceTest, PedalProfileInterpolatesBreakpoints) {
  using T = TypeParam;
  constexpr PedalProfile<T, 4> r{
      {{{T(0.2), T(0)}, {T(0.6), T(0.08)}, {T(1.0), T(0.04)}, {T(1.5), T(0)}}}};
  ASSERT_TRUE(r.validate());
  EXPECT_EQ(r.value(T(0)), T(0));  // held before the first point
  EXPECT_NEAR(double(r.value(T(0.4))), 0.04, 1e-7);
  EXPECT_NEAR(double(r.value(T(0.6))), 0.08, 1e-7);
  EXPECT_NEAR(double(r.value(T(0.7))), 0.07, 1e-7);
  EXPECT_NEAR(double(r.value(T(1.25))), 0.02, 1e-7);
  EXPECT_EQ(r.value(T(9)), T(0));
  auto bad = r;
  bad.points[2].t = T(0.6);
  EXPECT_EQ(std::string(bad.validate().field()), "points.t");

  const auto paper = paper_a_pedal_profile<T>();
  ASSERT_TRUE(paper.validate());
  EXPECT_NEAR(double(paper.value(T(1.7))), 0.60 * 0.038, 1e-7);  // a reversal: minimum
  EXPECT_NEAR(double(paper.value(T(2.0))), 0.95 * 0.038, 1e-7);  // a reversal: maximum
  EXPECT_LT(paper.value(T(1.69)), paper.value(T(1.6)));
  EXPECT_GT(paper.value(T(1.71)), paper.value(T(1.7)));
  EXPECT_EQ(paper.end_time(), T(4.5));
}

TYPED_TEST(ReferenceTest, EvaluationAllocatesNothing) {
  using T = TypeParam;
  const auto pedal = paper_a_pedal_profile<T>();
  const Staircase<T> stairs{T(0.5), T(0), T(1e6), 3, T(1)};
  const RectangularPulse<T> rect{T(0.1), T(1), T(1e7), T(0), T(1e8)};
  const auto sine = Sine<T>::between(T(300), T(3000), T(6));
  const Square<T> sq{T(300), T(3000), T(6)};
  volatile T sink = T(0);
  ehctl::test::AllocationCounter counter;
  for (int k = 0; k < 10000; ++k) {
    const T t = T(k) * T(1e-3);
    sink = sink + pedal(t) + stairs(t) + rect(t) + sine(t) + sq(t);
  }
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
