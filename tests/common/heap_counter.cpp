#include "heap_counter.hpp"

#include <atomic>
#include <cstddef>

extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);

namespace {
std::atomic<long> g_allocs{0};
std::atomic<int> g_counting{0};
}  // namespace

extern "C" void* malloc(std::size_t n) {
  if (g_counting) ++g_allocs;
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t a, std::size_t b) {
  if (g_counting) ++g_allocs;
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, std::size_t n) {
  if (g_counting) ++g_allocs;
  return __libc_realloc(p, n);
}

namespace rtigen::test {
HeapCount::HeapCount() {
  g_allocs = 0;
  g_counting = 1;
}
HeapCount::~HeapCount() { g_counting = 0; }
long HeapCount::allocations() const { return g_allocs.load(); }
}  // namespace rtigen::test
