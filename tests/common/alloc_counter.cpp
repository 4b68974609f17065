// Counting replacements of glibc's allocation functions (the glibc manual, "Replacing malloc":
// a program may define malloc, free, calloc and realloc, and then should define the aligned
// variants too). Each forwards to glibc's own implementation, so memory from any of them may be
// freed by any free; counting is on only while a CountAllocations guard is alive. This file
// includes no header that declares malloc itself.

#include "alloc_counter.hpp"

#include <atomic>
#include <cstddef>

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

namespace {

std::atomic<int> g_guards{0};
std::atomic<long> g_count{0};

inline void note() {
  if (g_guards.load(std::memory_order_relaxed) > 0) g_count.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace

extern "C" {

void* malloc(std::size_t n) noexcept {
  note();
  return __libc_malloc(n);
}
void* calloc(std::size_t count, std::size_t n) noexcept {
  note();
  return __libc_calloc(count, n);
}
void* realloc(void* p, std::size_t n) noexcept {
  note();
  return __libc_realloc(p, n);
}
void free(void* p) noexcept { __libc_free(p); }
void* memalign(std::size_t alignment, std::size_t n) noexcept {
  note();
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) noexcept {
  note();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) noexcept {
  note();
  // alignment is a power of two multiple of sizeof(void*) (the caller's contract); 12 = ENOMEM.
  void* p = __libc_memalign(alignment, n);
  if (!p) return 12;
  *out = p;
  return 0;
}

}  // extern "C"

namespace gmi::test {

CountAllocations::CountAllocations() : start_(g_count.load()) { g_guards.fetch_add(1); }
CountAllocations::~CountAllocations() { g_guards.fetch_sub(1); }
long CountAllocations::count() const { return g_count.load() - start_; }
long allocations_counted() { return g_count.load(); }

}  // namespace gmi::test
