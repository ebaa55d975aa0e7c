#pragma once
// Number of calls to the global operator new (any form) so far in this test binary
// (alloc_counter.cpp replaces them with counting versions; a test binary that asserts "no heap
// allocation" compiles it in: see tests/CMakeLists.txt and tests/unit/<folder>/CMakeLists.txt).
namespace folio::test {
long allocationCount();
// One more allocation (alloc_counter_wrap.cpp: a malloc/calloc/realloc of folio's own code).
void countAllocation();
}
