#include "eigen_assert_hook.hpp"

#include <gtest/gtest.h>

#include "eigen_heap_guard.hpp"

namespace ehctl::test {
namespace {
std::size_t g_failures = 0;
int g_expected_scopes = 0;
}  // namespace

void eigen_assert_failed(const char* condition, const char* file, int line) {
  ++g_failures;
  if (g_expected_scopes == 0) {
    ADD_FAILURE_AT(file, line) << "Eigen assertion failed: " << condition;
  }
}

std::size_t eigen_assert_failures() { return g_failures; }

ExpectEigenAssertions::ExpectEigenAssertions() { ++g_expected_scopes; }
ExpectEigenAssertions::~ExpectEigenAssertions() { --g_expected_scopes; }

}  // namespace ehctl::test
