// rosenbrock_step, the held-Jacobian ROS2 and integration_step against closed-form
// solutions.
#include "ehctl/core/integrators.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using V2 = Eigen::Matrix<double, 2, 1>;
using V3 = Eigen::Matrix<double, 3, 1>;

// Harmonic oscillator x'' = -x from (1, 0): x(t) = cos t. With the second state as
// the "stiff" block (J a single column) or none, ROS2 stays second order: it is a
// W-method, its order does not depend on J.
double oscillator_error(int steps, ehctl::StiffBlock stiff) {
  auto f = [](double, const V2& x) { return V2(x(1), -x(0)); };
  V2 x(1.0, 0.0);
  const double h = 1.0 / steps;
  for (int k = 0; k < steps; ++k) x = ehctl::rosenbrock_step(f, k * h, x, h, stiff);
  return std::abs(x(0) - std::cos(1.0));
}

TEST(RosenbrockTest, IsSecondOrderWhateverTheImplicitBlock) {
  for (ehctl::StiffBlock stiff : {ehctl::StiffBlock{0, 2}, ehctl::StiffBlock{1, 1},
                                  ehctl::StiffBlock{0, 0}}) {
    const double e50 = oscillator_error(50, stiff);
    const double e100 = oscillator_error(100, stiff);
    EXPECT_LT(e50, 1e-3) << stiff.first << "," << stiff.count;
    EXPECT_NEAR(e50 / e100, 4.0, 0.5) << stiff.first << "," << stiff.count;
  }
}

// x1' = −λ·(x1 − x2), x2' = −x2 with λ = 1e6 1/s and h = 1 ms (h·λ = 1000: RK4,
// bound 2.78, explodes). Exact: x2 = e^−t, x1 = c·e^−t + (x1(0) − c)·e^−λt with
// c = λ/(λ − 1). With both states in the implicit block (exact Jacobian) ROS2 is
// L-stable: the fast layer is damped in one step and the slow mode is second order.
TEST(RosenbrockTest, StableAndAccurateFarBeyondExplicitStability) {
  const double lambda = 1e6, h = 1e-3, c = lambda / (lambda - 1);
  auto f = [&](double, const V2& x) { return V2(-lambda * (x(0) - x(1)), -x(1)); };
  V2 x(0.0, 1.0);
  double worst = 0;
  for (int k = 0; k < 2000; ++k) {
    x = ehctl::rosenbrock_step(f, k * h, x, h, {0, 2});
    const double t = (k + 1) * h;
    if (k >= 2) worst = std::max(worst, std::abs(x(0) - c * std::exp(-t)));
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_NEAR(x(1), std::exp(-2.0), 1e-6);
  V2 y(0.0, 1.0);
  for (int k = 0; k < 20; ++k) y = ehctl::rk4_step(f, k * h, y, h);
  EXPECT_FALSE(std::abs(y(0)) < 10.0);  // the reference method cannot take this step
}

// The price of a partial Jacobian: a stiff state that tracks an equilibrium moved by
// something outside the block (here time, x' = −λ·(x − cos t)) lags it. In the stiff
// limit, from x = c0 = cos t, hand-solving the two stages gives
// x(t + h) = c0 + (c1 − c0)/(2γ), c1 = cos(t + h): 1/(2γ) = 0.293 of the move instead
// of all of it. That is why the EHB's master pressure, whose equilibrium moves with
// the piston speed (explicit), needs several sub-steps per tick (docs/integration.md).
TEST(RosenbrockTest, StiffStateLagsAnEquilibriumMovedFromOutsideTheBlock) {
  using V1 = Eigen::Matrix<double, 1, 1>;
  const double lambda = 1e12, h = 1e-3, t = 0.7;
  const double gamma = 1 + 1 / std::sqrt(2.0);
  auto f = [&](double s, const V1& x) { return V1(-lambda * (x(0) - std::cos(s))); };
  const double c0 = std::cos(t), c1 = std::cos(t + h);
  const V1 x = ehctl::rosenbrock_step(f, t, V1(c0), h, {0, 1});
  EXPECT_NEAR((x(0) - c0) / (c1 - c0), 1 / (2 * gamma), 1e-4);
}

// A stiff RC pair driven by a slow mechanical state, the shape of a master cylinder
// feeding a caliper through a pipe: p' = a·(q − p), q' = b·(p − q) − c·q, with the
// position y' = −y. Exact: y = e^−t; the pressures solve a linear system, compared
// here with a 200-step-per-ms RK4 run. The implicit block is the pressures only.
TEST(RosenbrockTest, PressureBlockImplicitMechanicsExplicitMatchesFineReference) {
  const double a = 3e4, b = 1e3, c = 50.0;
  auto f = [&](double, const V3& x) {
    V3 d;
    d(0) = -x(0);
    d(1) = a * (x(0) * 1e6 - x(1));
    d(2) = b * (x(1) - x(2)) - c * x(2);
    return d;
  };
  V3 fast(1.0, 0.0, 0.0), ref = fast;
  const double h = 2.5e-4;
  for (int k = 0; k < 4000; ++k) {
    fast = ehctl::rosenbrock_step(f, k * h, fast, h, {1, 2});
    for (int i = 0; i < 50; ++i) ref = ehctl::rk4_step(f, 0.0, ref, h / 50);
  }
  EXPECT_NEAR(fast(0), std::exp(-1.0), 1e-6);
  EXPECT_NEAR(fast(1), ref(1), 1e-3 * std::abs(ref(1)));
  EXPECT_NEAR(fast(2), ref(2), 1e-3 * std::abs(ref(2)));
}

// A stiff state driven by another state, y' = −λ·(y − θ), θ' = ω, ω' = 0: the shape
// of the EHB piston pulled by the nut. In steady motion the exact lag is
// y − θ = −ω/λ. With the driver's column in the held Jacobian, ROS2 gets it exactly;
// with only y's column (the driver explicit) the lag comes out 1.332× too large at
// h·λ = 0.7 (the stiff-limit mechanism of the test above).
TEST(HeldJacobianTest, DrivenStiffStateLagsByTheExactAmountWithItsDriversColumn) {
  const double lambda = 1.0, h = 0.7, omega = 1.0;
  auto f = [&](double, const V3& x) { return V3(-lambda * (x(0) - x(1)), x(2), 0.0); };
  const V3 start(0.0, 0.0, omega);
  V3 held_x = start, block_x = start;
  ehctl::HeldJacobian<double, 3> held;
  ehctl::hold_jacobian(f, 0.0, start, f(0.0, start), h, 3, held);  // once, for every step
  for (int k = 0; k < 200; ++k) {
    held_x = ehctl::rosenbrock_held_step(f, k * h, held_x, f(k * h, held_x), h, held);
    block_x = ehctl::rosenbrock_step(f, k * h, block_x, h, {0, 1});
  }
  EXPECT_NEAR(held_x(0) - held_x(1), -omega / lambda, 1e-9);
  EXPECT_NEAR((block_x(0) - block_x(1)) / (-omega / lambda), 1.332, 1e-3);
}

// Held over every step, a Jacobian taken once at the start still gives second order
// on a problem whose Jacobian changes (x' = −x², x(0) = 1: x = 1/(1 + t)).
TEST(HeldJacobianTest, SecondOrderWithAJacobianHeldFromTheStart) {
  using V1 = Eigen::Matrix<double, 1, 1>;
  auto f = [](double, const V1& x) { return V1(-x(0) * x(0)); };
  auto error = [&](int steps) {
    const double h = 1.0 / steps;
    V1 x(1.0);
    ehctl::HeldJacobian<double, 1> held;
    ehctl::hold_jacobian(f, 0.0, x, f(0.0, x), h, 1, held);
    for (int k = 0; k < steps; ++k) x = ehctl::rosenbrock_held_step(f, k * h, x, f(k * h, x), h, held);
    return std::abs(x(0) - 0.5);
  };
  EXPECT_LT(error(50), 1e-3);
  EXPECT_NEAR(error(50) / error(100), 4.0, 0.5);
}

TEST(IntegrationStepTest, DispatchesOnTheMethod) {
  auto f = [](double, const V2& x) { return V2(x(1), -x(0)); };
  const V2 x(1.0, 0.0);
  ehctl::IntegrationParams p;
  EXPECT_EQ(p.substeps(50), 50);
  const V2 rk4 = ehctl::integration_step(p, f, 0.0, x, 0.1, {0, 2});
  EXPECT_EQ(rk4, ehctl::rk4_step(f, 0.0, x, 0.1));
  p.method = ehctl::IntegrationMethod::kRosenbrock;
  p.rosenbrock_substeps = 3;
  EXPECT_EQ(p.substeps(50), 3);
  const V2 ros = ehctl::integration_step(p, f, 0.0, x, 0.1, {0, 2});
  EXPECT_EQ(ros, ehctl::rosenbrock_step(f, 0.0, x, 0.1, {0, 2}));
  EXPECT_NE(ros, rk4);
}

// A block fixed at compile time takes the very step of the same runtime block, on
// the pressure-block problem above (every block size and place of a 3-state vector).
TEST(RosenbrockTest, FixedBlockStepEqualsTheRuntimeBlockBitForBit) {
  auto f = [](double, const V3& x) {
    return V3(-x(0), 3e4 * (x(0) * 1e6 - x(1)), 1e3 * (x(1) - x(2)) - 50.0 * x(2));
  };
  const V3 x(1.0, 2e5, -3e4);
  const double h = 2.5e-4;
  EXPECT_EQ(ehctl::rosenbrock_step(f, 0.0, x, h, ehctl::FixedStiffBlock<1, 2>{}),
            ehctl::rosenbrock_step(f, 0.0, x, h, {1, 2}));
  EXPECT_EQ(ehctl::rosenbrock_step(f, 0.0, x, h, ehctl::FixedStiffBlock<0, 3>{}),
            ehctl::rosenbrock_step(f, 0.0, x, h, {0, 3}));
  EXPECT_EQ(ehctl::rosenbrock_step(f, 0.0, x, h, ehctl::FixedStiffBlock<2, 1>{}),
            ehctl::rosenbrock_step(f, 0.0, x, h, {2, 1}));
  EXPECT_EQ(ehctl::rosenbrock_step(f, 0.0, x, h, ehctl::FixedStiffBlock<0, 0>{}),
            ehctl::rosenbrock_step(f, 0.0, x, h, {0, 0}));
  // and the blocks differ from each other (the comparison can fail)
  EXPECT_NE(ehctl::rosenbrock_step(f, 0.0, x, h, ehctl::FixedStiffBlock<1, 2>{}),
            ehctl::rosenbrock_step(f, 0.0, x, h, {0, 0}));
  ehctl::IntegrationParams p;
  p.method = ehctl::IntegrationMethod::kRosenbrock;
  EXPECT_EQ(ehctl::integration_step(p, f, 0.0, x, h, ehctl::FixedStiffBlock<1, 2>{}),
            ehctl::rosenbrock_step(f, 0.0, x, h, {1, 2}));
  p.method = ehctl::IntegrationMethod::kRk4;
  EXPECT_EQ(ehctl::integration_step(p, f, 0.0, x, h, ehctl::FixedStiffBlock<1, 2>{}),
            ehctl::rk4_step(f, 0.0, x, h));
}

TEST(IntegrationStepTest, ValidateBoundsTheSubSteps) {
  ehctl::IntegrationParams p;
  EXPECT_TRUE(p.validate());
  p.rosenbrock_substeps = 0;
  EXPECT_STREQ(p.validate().field(), "rosenbrock_substeps");
  p.rosenbrock_substeps = 100001;
  EXPECT_STREQ(p.validate().field(), "rosenbrock_substeps");
  p = {};
  p.method = static_cast<ehctl::IntegrationMethod>(7);
  EXPECT_STREQ(p.validate().field(), "method");
}

}  // namespace
