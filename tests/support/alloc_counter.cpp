// Counting replacements of the global allocation functions, so a test can assert that a frame path
// (solver calls, the simulation step, mesh update, rendering) never allocates.
// Built with FOLIO_ALLOC_COUNTER_WRAPS_MALLOC and linked with -Wl,--wrap=malloc,--wrap=calloc,
// --wrap=realloc (folio-bench), it also counts the program's own direct malloc calls (Eigen's
// dynamic matrices): then malloc is the one place that counts, and operator new, which calls it,
// does not count again.
#include "support/alloc_counter.h"

#include <atomic>
#include <cstdlib>
#include <new>

namespace folio::test {
namespace {
std::atomic<long> g_allocations{0};

void count() { g_allocations.fetch_add(1, std::memory_order_relaxed); }

void* allocate(std::size_t size) {
#ifndef FOLIO_ALLOC_COUNTER_WRAPS_MALLOC
  count();
#endif
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

void* allocateAligned(std::size_t size, std::size_t align) {
  count();  // aligned_alloc is not wrapped
  if (align < sizeof(void*)) align = sizeof(void*);
  const std::size_t rounded = (size + align - 1) / align * align;
  if (void* p = std::aligned_alloc(align, rounded == 0 ? align : rounded)) return p;
  throw std::bad_alloc();
}
}  // namespace

long allocationCount() { return g_allocations.load(std::memory_order_relaxed); }
void countAllocation() { g_allocations.fetch_add(1, std::memory_order_relaxed); }

}  // namespace folio::test

#ifdef FOLIO_ALLOC_COUNTER_WRAPS_MALLOC
extern "C" {
void* __real_malloc(std::size_t);
void* __real_calloc(std::size_t, std::size_t);
void* __real_realloc(void*, std::size_t);
void* __wrap_malloc(std::size_t n) {
  folio::test::count();
  return __real_malloc(n);
}
void* __wrap_calloc(std::size_t n, std::size_t s) {
  folio::test::count();
  return __real_calloc(n, s);
}
void* __wrap_realloc(void* p, std::size_t n) {
  folio::test::count();
  return __real_realloc(p, n);
}
}
#endif

using folio::test::allocate;
using folio::test::allocateAligned;

void* operator new(std::size_t size) { return allocate(size); }
void* operator new[](std::size_t size) { return allocate(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return allocate(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return allocate(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t size, std::align_val_t align) {
  return allocateAligned(size, static_cast<std::size_t>(align));
}
void* operator new[](std::size_t size, std::align_val_t align) {
  return allocateAligned(size, static_cast<std::size_t>(align));
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
