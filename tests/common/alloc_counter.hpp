#pragma once
// Counts the process's heap allocations while a CountAllocations guard is alive: every malloc,
// calloc, realloc, aligned allocation and (through libstdc++, which implements it with malloc)
// every operator new, whoever calls it: Eigen, the standard library, gmi. For tests of
// allocation-free paths. alloc_counter.cpp replaces glibc's allocation entry points with
// counting ones that forward to glibc's own (__libc_malloc, ...); link it into the test
// executable, and only into builds without a sanitizer (AddressSanitizer replaces them too).

namespace gmi::test {

class CountAllocations {
 public:
  CountAllocations();
  ~CountAllocations();
  CountAllocations(const CountAllocations&) = delete;
  CountAllocations& operator=(const CountAllocations&) = delete;
  // Allocations since this guard was made.
  long count() const;

 private:
  long start_;
};

// Allocations counted so far in the process (only while some guard is alive).
long allocations_counted();

}  // namespace gmi::test
