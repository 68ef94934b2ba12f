// Every friction model steps 10,000 times without touching the heap.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ehctl/friction/friction.hpp"
#include "ehctl/plant/ehb_actuator_friction.hpp"
#include "malloc_counter.hpp"

namespace {

template <typename Model>
std::size_t allocations_over_steps(const Model& model, int steps) {
  using T = typename Model::Scalar;
  auto state = model.initial_state();
  volatile T sink = T(0);
  ehctl::test::AllocationCounter counter;
  for (int k = 0; k < steps; ++k) {
    const T v = T(0.05) * std::sin(T(k) * T(0.01));
    sink = sink + model.force(state, v);
    model.step(state, v, T(1e-3));
  }
  return counter.count();
}

TEST(AllocationTest, CounterSeesHeapAllocations) {
  ehctl::test::AllocationCounter counter;
  std::vector<double> v(100);
  v[3] = 1.0;
  EXPECT_GE(counter.count(), 1u);  // the guard can fail, so a zero below means something
}

template <typename T>
class FrictionAllocationTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(FrictionAllocationTest, Scalars);

TYPED_TEST(FrictionAllocationTest, TenThousandStepsOfEveryModelAllocateNothing) {
  using T = TypeParam;
  using namespace ehctl::friction;
  EXPECT_EQ(allocations_over_steps(CoulombViscous<T>{}, 10000), 0u);
  EXPECT_EQ(allocations_over_steps(Tustin<T>{}, 10000), 0u);
  EXPECT_EQ(allocations_over_steps(FourLine<T>{}, 10000), 0u);
  EXPECT_EQ(allocations_over_steps(Lugre<T>{}, 10000), 0u);
  EXPECT_EQ(allocations_over_steps(LugreSteady<T>{}, 10000), 0u);
  EXPECT_EQ(allocations_over_steps(LoadedLugre<T>{}, 10000), 0u);
  EXPECT_EQ(allocations_over_steps(EitherFriction<LoadedLugre<T>, Tustin<T>>{}, 10000), 0u);
}

// The EHB plant's default true friction, with the context the plant passes.
TYPED_TEST(FrictionAllocationTest, LoadedLugreWithContextAllocatesNothing) {
  using T = TypeParam;
  using namespace ehctl::friction;
  const EitherFriction<LoadedLugre<T>, Tustin<T>> model(
      {false, ehctl::plant::default_ehb_actuator_friction<T>(), {}});
  auto state = model.initial_state();
  volatile T sink = T(0);
  ehctl::test::AllocationCounter counter;
  for (int k = 0; k < 10000; ++k) {
    const T v = T(0.05) * std::sin(T(k) * T(0.01));
    const FrictionContext<T> at{T(0.01) + v * T(0.1), T(5e6) * (T(1) + std::sin(T(k)))};
    sink = sink + model.force(state, v, at);
    model.step(state, v, T(1e-3), at);
  }
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
