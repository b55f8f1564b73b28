#pragma once
// Counts the process's heap allocations (malloc, calloc, realloc, interposed over glibc)
// while a HeapCount is alive: the real-time loops must make none.
namespace rtigen::test {
class HeapCount {
 public:
  HeapCount();
  ~HeapCount();
  long allocations() const;
};
}  // namespace rtigen::test
