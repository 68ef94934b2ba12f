// Must not link (see CMakeLists.txt, no_heap_flags): it calls malloc.
#include <cstdlib>

int main() {
  void* volatile p = std::malloc(16);
  return p != nullptr;
}
