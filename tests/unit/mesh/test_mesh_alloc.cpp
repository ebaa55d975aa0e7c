// No heap allocation in BookMesh::update: a page turned with the test hand, the mesh updated
// every frame, counted by replacing the global operator new (as tests/unit/input does).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "mesh/book_mesh.h"
#include "sim/simulation.h"
#include "support/scenes.h"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace folio {
namespace {

TEST(MeshFrame, UpdateAllocatesNothing) {
  for (const char* cover : {"soft", "hard"}) {
    SCOPED_TRACE(cover);
    const sim::SimParams p = test::sceneFromText(std::string("[book]\nleaves = 200\n[cover]\ntype = ") + cover +
                                                 "\n[sim]\ngrid = 11x8\n");
    auto s = sim::createSimulation(p);
    mesh::BookMesh m(*s);
    ASSERT_TRUE(s->beginActivePage(sim::Side::Right));
    const int node = p.grid_x * (p.grid_y + 1) + p.grid_y / 2;
    int changed = 0, frames_with_page = 0;
    g_allocations = 0;
    g_counting = true;
    for (int f = 0; f < 400; ++f) {
      if (f <= 45) s->setGrab(0, node, test::turnArc(p, f / 45.0, 0.5 * p.height));
      if (f == 46) s->releaseGrab(0);
      s->step();
      changed += m.update(*s);
      frames_with_page += m.range(mesh::Part::PageFront).index_count > 0;
    }
    g_counting = false;
    EXPECT_EQ(g_allocations.load(), 0);
    // The loop did real work: the page was meshed while it moved.
    EXPECT_GT(frames_with_page, 45);
    EXPECT_GT(changed, 45);
  }
}

}  // namespace
}  // namespace folio
