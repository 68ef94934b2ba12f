// The runtime guard against Eigen heap allocations in a step (EIGEN_RUNTIME_NO_MALLOC,
// reported through eigen_assert even in a Release build): it fires on a dynamic
// matrix, and stays silent over a fixed-size Kalman filter's steps.
#include <gtest/gtest.h>

#include <Eigen/Core>

#include "eigen_heap_guard.hpp"
#include "ehctl/estimation/kalman_filter.hpp"

namespace {

TEST(EigenHeapGuardTest, ADynamicMatrixInsideTheGuardIsReported) {
  const std::size_t before = ehctl::test::eigen_assert_failures();
  {
    ehctl::test::ExpectEigenAssertions expected;
    ehctl::test::ForbidEigenHeap guard;
    Eigen::MatrixXd m(8, 8);  // heap: must be seen
    m.setZero();
    EXPECT_EQ(m.sum(), 0.0);
  }
  EXPECT_EQ(ehctl::test::eigen_assert_failures(), before + 1);
}

TEST(EigenHeapGuardTest, OutsideTheGuardEigenMayAllocate) {
  const std::size_t before = ehctl::test::eigen_assert_failures();
  Eigen::MatrixXd m(8, 8);
  m.setOnes();
  EXPECT_EQ(m.sum(), 64.0);
  EXPECT_EQ(ehctl::test::eigen_assert_failures(), before);
}

TEST(EigenHeapGuardTest, FixedSizeKalmanStepsUnderTheGuardAreSilent) {
  using KF = ehctl::estimation::KalmanFilter<double, 2, 1, 1>;
  KF::Params p;
  const double ts = 1e-3;
  p.F << 1, ts, 0, 1;
  p.B << ts * ts / 2, ts;
  p.H << 1, 0;
  p.Q = KF::StateMatrix::Identity() * 1e-6;
  p.R(0, 0) = 1e-4;
  p.P0 = KF::StateMatrix::Identity();
  p.x0.setZero();
  const KF kf(p);
  ASSERT_TRUE(kf.status());
  auto s = kf.initial_state();
  const std::size_t before = ehctl::test::eigen_assert_failures();
  {
    ehctl::test::ForbidEigenHeap guard;
    for (int k = 0; k < 1000; ++k) {
      kf.step(s, KF::InputVector(0.0), KF::OutputVector(1e-3 * k));
    }
  }
  EXPECT_EQ(ehctl::test::eigen_assert_failures(), before);
  EXPECT_NEAR(s.x(0), 0.999, 0.05);  // the filter followed the ramp
}

}  // namespace
