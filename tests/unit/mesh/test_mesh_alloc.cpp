// No heap allocation in BookMesh::update: a page turned with the test hand, the mesh updated
// every frame, counted by the replaced operator new of tests/support/alloc_counter.
#include <gtest/gtest.h>

#include "mesh/book_mesh.h"
#include "sim/simulation.h"
#include "support/alloc_counter.h"
#include "support/scenes.h"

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
    const long before = test::allocationCount();
    for (int f = 0; f < 400; ++f) {
      if (f <= 45) s->setGrab(0, node, test::turnArc(p, f / 45.0, 0.5 * p.height));
      if (f == 46) s->releaseGrab(0);
      s->step();
      changed += m.update(*s);
      frames_with_page += m.range(mesh::Part::PageFront).index_count > 0;
    }
    EXPECT_EQ(test::allocationCount() - before, 0);
    // The loop did real work: the page was meshed while it moved.
    EXPECT_GT(frames_with_page, 45);
    EXPECT_GT(changed, 45);
  }
}

}  // namespace
}  // namespace folio
