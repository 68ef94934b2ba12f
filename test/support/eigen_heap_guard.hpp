#pragma once
// Scopes for the library tests built with EIGEN_RUNTIME_NO_MALLOC and the assertion
// hook of eigen_assert_hook.hpp: inside ForbidEigenHeap every heap allocation Eigen
// makes is an assertion failure, and a failure fails the running test.
#include <cstddef>

#include <Eigen/Core>

namespace ehctl::test {

/// Eigen may not allocate while this is alive (nesting restores the outer setting).
class ForbidEigenHeap {
 public:
  ForbidEigenHeap() : was_allowed_(Eigen::internal::is_malloc_allowed()) {
    Eigen::internal::set_is_malloc_allowed(false);
  }
  ~ForbidEigenHeap() { Eigen::internal::set_is_malloc_allowed(was_allowed_); }
  ForbidEigenHeap(const ForbidEigenHeap&) = delete;
  ForbidEigenHeap& operator=(const ForbidEigenHeap&) = delete;

 private:
  bool was_allowed_;
};

/// Failed Eigen assertions since the program started.
std::size_t eigen_assert_failures();

/// While alive, a failed Eigen assertion is counted but does not fail the test: for
/// the test that shows the guard can fail.
class ExpectEigenAssertions {
 public:
  ExpectEigenAssertions();
  ~ExpectEigenAssertions();
  ExpectEigenAssertions(const ExpectEigenAssertions&) = delete;
  ExpectEigenAssertions& operator=(const ExpectEigenAssertions&) = delete;
};

}  // namespace ehctl::test
