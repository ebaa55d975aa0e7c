// malloc, calloc and realloc counted as folio-bench counts them: the test binary links with
// -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc (tests/unit/render/CMakeLists.txt), so every
// C allocation of the code linked into it (folio's static libraries, the test itself, Eigen's
// aligned_malloc) lands here; alloc_counter.cpp's operator new (which calls malloc) counts too.
// Allocations inside shared libraries (libpng, libjpeg, Mesa, libc) are outside the wrap.
#include <cstddef>

#include "support/alloc_counter.h"

extern "C" {
void* __real_malloc(std::size_t);
void* __real_calloc(std::size_t, std::size_t);
void* __real_realloc(void*, std::size_t);
void* __wrap_malloc(std::size_t n) {
  folio::test::countAllocation();
  return __real_malloc(n);
}
void* __wrap_calloc(std::size_t n, std::size_t s) {
  folio::test::countAllocation();
  return __real_calloc(n, s);
}
void* __wrap_realloc(void* p, std::size_t n) {
  folio::test::countAllocation();
  return __real_realloc(p, n);
}
}
