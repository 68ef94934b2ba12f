// EHS force controller chain: the PID's friction compensation adds the steady LuGre
// estimate at the encoder velocity to the setpoint (hand values), fuzzy and SMC paths,
// fault handling, and zero allocations over 10,000 steps of PID and fuzzy.
#include "ehctl/control/ehs_force_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "malloc_counter.hpp"

namespace {

using ehctl::control::EhsControllerType;
using ehctl::control::EhsForceController;
using ehctl::control::EhsFrictionCompensation;

template <typename T>
typename EhsForceController<T>::Params params(EhsControllerType type, EhsFrictionCompensation c) {
  auto p = EhsForceController<T>::Params::from_plant(ehctl::plant::EhsParams<T>{});
  p.type = type;
  p.compensation = c;
  return p;
}

TEST(EhsForceControllerTest, PidAddsSteadyFrictionToTheSetpoint) {
  auto p = params<double>(EhsControllerType::kPid, EhsFrictionCompensation::kSteady);
  p.pid.kp = 1e-4;
  p.pid.ki = 0;
  p.velocity_filter = 0;  // v̂ = Δy/dt
  const EhsForceController<double> chain(p);
  ASSERT_TRUE(chain.status());
  auto s = chain.initial_state();
  EhsForceController<double>::Input in;
  in.force_command = 1000;
  in.p1 = 6e6;
  in.p2 = 4.5e6;
  in.supply_pressure = 10e6;
  in.position = 0.01;
  chain.step(s, in, 1e-3);
  in.position = 0.01 + 2e-5;  // 20 µm in 1 ms: 20 mm/s
  const double u = chain.step(s, in, 1e-3);
  EXPECT_NEAR(s.velocity, 0.02, 1e-12);
  // F_ss(0.02) = F_c + (F_s − F_c)·exp(−(0.02/v_s)²) + σ2·0.02, Table 2 positive.
  const double f_ss = 163.152 + (456.037 - 163.152) * std::exp(-std::pow(0.02 / 0.00756, 2)) +
                      175.202 * 0.02;
  EXPECT_NEAR(s.friction_estimate, f_ss, 1e-9);
  const double f_p = 1.5e6 * p.area;
  EXPECT_NEAR(s.pressure_force, f_p, 1e-9);
  EXPECT_NEAR(u, 1e-4 * (1000 + f_ss - f_p), 1e-12);
}

TEST(EhsForceControllerTest, NoCompensationMeansZeroEstimate) {
  const EhsForceController<double> chain(
      params<double>(EhsControllerType::kPid, EhsFrictionCompensation::kNone));
  auto s = chain.initial_state();
  EhsForceController<double>::Input in{1000, 0, 6e6, 4e6, 10e6, 0.0};
  chain.step(s, in, 1e-3);
  in.position = 1e-4;
  chain.step(s, in, 1e-3);
  EXPECT_EQ(s.friction_estimate, 0.0);
}

TEST(EhsForceControllerTest, DynamicEstimateStartsAtZeroAndIntegrates) {
  const EhsForceController<double> chain(
      params<double>(EhsControllerType::kPid, EhsFrictionCompensation::kDynamic));
  auto s = chain.initial_state();
  EhsForceController<double>::Input in{1000, 0, 6e6, 4e6, 10e6, 0.0};
  chain.step(s, in, 1e-3);
  EXPECT_EQ(s.friction_estimate, 0.0);  // z = 0 at rest: paper B's start-up delay
  double last = 0;
  for (int k = 1; k <= 200; ++k) {
    in.position = 1e-5 * k;  // 10 mm/s
    chain.step(s, in, 1e-3);
    last = s.friction_estimate;
  }
  // After 2 mm of travel the bristles are settled at F_ss(v̂) (v̂ → 10 mm/s).
  const double f_ss = 163.152 + (456.037 - 163.152) * std::exp(-std::pow(0.01 / 0.00756, 2)) +
                      175.202 * 0.01;
  EXPECT_NEAR(last, f_ss, 0.02 * f_ss);
}

TEST(EhsForceControllerTest, NonFiniteInputHoldsTheCommand) {
  for (auto type : {EhsControllerType::kPid, EhsControllerType::kFuzzy,
                    EhsControllerType::kSlidingMode}) {
    const EhsForceController<double> chain(params<double>(type, EhsFrictionCompensation::kSteady));
    auto s = chain.initial_state();
    EhsForceController<double>::Input in{2000, 0, 6e6, 4e6, 10e6, 0.0};
    const double u = chain.step(s, in, 1e-3);
    in.p1 = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(chain.step(s, in, 1e-3), u);
    EXPECT_TRUE(s.fault);
    in.p1 = 6e6;
    EXPECT_EQ(chain.step(s, in, -1e-3), u);
    EXPECT_TRUE(s.fault);
  }
}

TEST(EhsForceControllerTest, SmcStepMatchesHandComputation) {
  auto p = params<double>(EhsControllerType::kSlidingMode, EhsFrictionCompensation::kNone);
  const EhsForceController<double> chain(p);
  auto s = chain.initial_state();
  EhsForceController<double>::Input in{2000, 500, 6e6, 4e6, 10e6, 0.0};
  const double u = chain.step(s, in, 1e-3);
  const auto& m = p.smc;
  const double e = 2000 - 2e6 * p.area;
  const double surf = e + m.lambda * e * 1e-3;
  const double rate = 500 + m.lambda * e + m.reaching_rate * surf +
                      m.switching_gain * std::clamp(surf / m.boundary_layer, -1.0, 1.0);
  const double flow = rate * m.chamber_volume / (2 * m.bulk_modulus * m.area) + m.leakage * 2e6;
  const double drop = (10e6 - (flow > 0 ? 2e6 : -2e6)) / 2;
  EXPECT_NEAR(u, std::clamp(flow / (m.orifice_coefficient * std::sqrt(drop)), -1.0, 1.0), 1e-12);
}

TEST(EhsForceControllerTest, FuzzyTakesErrorAndEstimatedFriction) {
  // Same error, friction estimate of the same sign: module 1 raises the modified error.
  const auto p = params<double>(EhsControllerType::kFuzzy, EhsFrictionCompensation::kNone);
  const ehctl::control::FuzzyFrictionController<double> fuzzy(p.fuzzy);
  auto a = fuzzy.initial_state();
  auto b = fuzzy.initial_state();
  const double without = fuzzy.step(a, 300, 0, 1e-3);
  const double with = fuzzy.step(b, 300, 300, 1e-3);
  EXPECT_GT(with, without);
  EXPECT_GT(without, 0.0);
}

template <typename T>
class EhsControllerTyped : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(EhsControllerTyped, Scalars);

TYPED_TEST(EhsControllerTyped, TenThousandPidAndFuzzyStepsAllocateNothing) {
  using T = TypeParam;
  for (auto type : {EhsControllerType::kPid, EhsControllerType::kFuzzy}) {
    for (auto comp : {EhsFrictionCompensation::kSteady, EhsFrictionCompensation::kDynamic}) {
      const EhsForceController<T> chain(params<T>(type, comp));
      ASSERT_TRUE(chain.status());
      auto s = chain.initial_state();
      T sum = 0;
      ehctl::test::AllocationCounter counter;
      for (int k = 0; k < 10000; ++k) {
        typename EhsForceController<T>::Input in;
        in.force_command = T(1650) - T(1350) * std::cos(T(k) * T(1e-3));
        in.p1 = T(6e6) + T(1e3) * T(k % 7);
        in.p2 = T(4e6);
        in.supply_pressure = T(10e6);
        in.position = T(1e-5) * T(k % 50);
        sum += chain.step(s, in, T(1e-3));
      }
      EXPECT_EQ(counter.count(), 0u);
      EXPECT_TRUE(std::isfinite(sum));
    }
  }
}

}  // namespace
