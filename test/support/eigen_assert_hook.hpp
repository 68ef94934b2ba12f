#pragma once
// Force-included into the library tests before any Eigen header (test/CMakeLists.txt).
// Eigen's own assertions, and with EIGEN_RUNTIME_NO_MALLOC its heap check, then report
// to the running test instead of being compiled out by NDEBUG in a Release build.
namespace ehctl::test {
void eigen_assert_failed(const char* condition, const char* file, int line);
}  // namespace ehctl::test

#define eigen_assert(x) \
  ((x) ? static_cast<void>(0) : ::ehctl::test::eigen_assert_failed(#x, __FILE__, __LINE__))
