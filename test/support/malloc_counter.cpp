// Counts every heap allocation of the test binary. operator new uses malloc in
// libstdc++, and Eigen's aligned_malloc uses malloc, so both are counted too.
//
// Two ways, one per kind of build:
//  - plain builds interpose glibc's allocation entry points and forward to the
//    __libc_* implementations;
//  - AddressSanitizer builds must not interpose malloc (ASan owns it, and calls it
//    during its own start-up, before this file's statics exist): there the sanitizer's
//    allocation hook counts instead. It sees every allocation ASan serves, including
//    operator new.
#include "malloc_counter.hpp"

#include <atomic>

#if defined(__SANITIZE_ADDRESS__)
#define EHCTL_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define EHCTL_TEST_ASAN 1
#endif
#endif

namespace {
// constinit-style zero initialisation: usable before any constructor has run.
std::atomic<std::size_t> g_allocations{0};
void count_one() { g_allocations.fetch_add(1, std::memory_order_relaxed); }
}  // namespace

#if defined(EHCTL_TEST_ASAN)

#include <sanitizer/allocator_interface.h>

namespace {
void on_malloc(const volatile void*, std::size_t) { count_one(); }
void on_free(const volatile void*) {}
// Installed before main (the hooks are plain function pointers inside the runtime).
[[maybe_unused]] const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
}  // namespace

#else  // plain build: interpose glibc's malloc family

#include <cerrno>
#include <cstdlib>

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

extern "C" {
void* malloc(std::size_t size) {
  count_one();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  count_one();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  count_one();
  return __libc_realloc(p, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  count_one();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  count_one();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  count_one();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
void free(void* p) { __libc_free(p); }
}

#endif

namespace ehctl::test {
AllocationCounter::AllocationCounter() : start_(g_allocations.load()) {}
AllocationCounter::~AllocationCounter() = default;
std::size_t AllocationCounter::count() const { return g_allocations.load() - start_; }
}  // namespace ehctl::test
