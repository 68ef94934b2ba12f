// LoadedLugre: LuGre itself without load and ripple, and its sliding level with them,
// checked against values computed by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>

#include "ehctl/friction/either_friction.hpp"
#include "ehctl/friction/loaded_lugre.hpp"
#include "ehctl/friction/tustin.hpp"

namespace {

using namespace ehctl::friction;

template <typename T>
class LoadedLugreTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(LoadedLugreTest, Scalars);

TYPED_TEST(LoadedLugreTest, WithoutLoadAndRippleItIsLugre) {
  using T = TypeParam;
  const LoadedLugre<T> loaded{};  // paper B Table 2 levels, no load or ripple terms
  const Lugre<T> plain{};
  auto a = loaded.initial_state();
  auto b = plain.initial_state();
  for (int k = 0; k < 2000; ++k) {
    const T v = T(0.02) * std::sin(T(k) * T(0.005));
    EXPECT_EQ(loaded.force(a, v, {T(0.3), T(5e6)}), plain.force(b, v)) << k;
    loaded.step(a, v, T(1e-3), {T(0.3), T(5e6)});
    plain.step(b, v, T(1e-3));
  }
}

TYPED_TEST(LoadedLugreTest, SteadySlidingLevelByHand) {
  using T = TypeParam;
  LoadedLugreParams<T> p;
  p.lugre.positive = {T(0.03), T(0.04), T(0.005), T(3000), T(80), T(0.02)};
  p.lugre.negative = {T(0.02), T(0.03), T(0.005), T(3000), T(80), T(0.02)};
  p.load_coefficient_positive = T(2e-9);
  p.load_coefficient_negative = T(3e-8);
  p.ripple_amplitude = T(0.004);
  p.ripple_period = T(2e-3);
  const LoadedLugre<T> model(p);
  ASSERT_TRUE(model.status());
  // v = 0.05 m/s = 10 v_s: exp(−100) ≈ 0, so g = f_c + c·p + a·sin(2π x/L).
  // x = 0.5 mm = L/4: sin = 1. p = 10 MPa.
  // positive: g = 0.03 + 2e-9·1e7 + 0.004 = 0.054; F_ss = g + σ2·v = 0.054 + 0.001 = 0.055
  // negative: g = 0.02 + 3e-8·1e7 + 0.004 = 0.324; F_ss = −0.324 − 0.001 = −0.325
  const FrictionContext<T> at{T(0.5e-3), T(1e7)};
  for (auto [v, expected] : {std::pair{T(0.05), T(0.055)}, std::pair{T(-0.05), T(-0.325)}}) {
    auto s = model.initial_state();
    for (int k = 0; k < 200; ++k) model.step(s, v, T(1e-3), at);  // ≫ g/(σ0·|v|) = 2 ms
    EXPECT_NEAR(model.force(s, v, at), expected, T(1e-5)) << v;
  }
  // A negative load counts as none; x = 3L/4 turns the ripple negative.
  auto s = model.initial_state();
  const FrictionContext<T> trough{T(1.5e-3), T(-1e6)};
  for (int k = 0; k < 200; ++k) model.step(s, T(0.05), T(1e-3), trough);
  EXPECT_NEAR(model.force(s, T(0.05), trough), T(0.03 - 0.004 + 0.001), T(1e-5));
}

TYPED_TEST(LoadedLugreTest, RippleMustStayBelowTheCoulombLevel) {
  using T = TypeParam;
  LoadedLugreParams<T> p;
  p.ripple_amplitude = p.lugre.positive.f_c;
  EXPECT_EQ(std::string(LoadedLugre<T>(p).status().field()), "ripple.amplitude");
}

TYPED_TEST(LoadedLugreTest, EitherFrictionForwardsToTheChosenModel) {
  using T = TypeParam;
  using Either = EitherFriction<LoadedLugre<T>, Tustin<T>>;
  typename Either::Params p;
  EXPECT_FALSE(Either(p).memoryless());  // LuGre has a state: the plant must not stick it
  p.use_second = true;
  const Either tustin(p);
  EXPECT_TRUE(tustin.memoryless());
  const Tustin<T> direct(p.second);
  const auto s = tustin.initial_state();
  for (T v : {T(-0.05), T(-1e-4), T(0), T(2e-3), T(0.08)})
    EXPECT_EQ(tustin.force(s, v, {T(1e-3), T(5e6)}), direct.force({}, v));
  EXPECT_EQ(tustin.breakaway_force(T(1)), direct.breakaway_force(T(1)));
}

}  // namespace
