#pragma once
// Counts heap allocations made by this process (malloc, calloc, realloc,
// aligned allocations and therefore operator new) while a guard is alive.
#include <cstddef>

namespace ehctl::test {

/// Number of allocations since the counter was created.
class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  std::size_t count() const;

 private:
  std::size_t start_;
};

}  // namespace ehctl::test
