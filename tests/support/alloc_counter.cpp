// Counting replacements of the global allocation functions, so a test can assert that a frame path
// (solver calls, the simulation step, mesh update, rendering) never allocates.
// With alloc_counter_wrap.cpp (malloc/calloc/realloc wrapped at link time) operator new, which
// calls malloc, counts twice; a binary that reports how many allocations a step makes
// (folio-bench) defines FOLIO_ALLOC_COUNTER_WRAPS_MALLOC so that malloc alone counts them.
#include "support/alloc_counter.h"

#include <atomic>
#include <cstdlib>
#include <new>

namespace folio::test {
namespace {
std::atomic<long> g_allocations{0};

void* allocate(std::size_t size) {
#ifndef FOLIO_ALLOC_COUNTER_WRAPS_MALLOC
  countAllocation();
#endif
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

void* allocateAligned(std::size_t size, std::size_t align) {
  countAllocation();  // aligned_alloc is not wrapped
  if (align < sizeof(void*)) align = sizeof(void*);
  const std::size_t rounded = (size + align - 1) / align * align;
  if (void* p = std::aligned_alloc(align, rounded == 0 ? align : rounded)) return p;
  throw std::bad_alloc();
}
}  // namespace

long allocationCount() { return g_allocations.load(std::memory_order_relaxed); }
void countAllocation() { g_allocations.fetch_add(1, std::memory_order_relaxed); }

}  // namespace folio::test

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
