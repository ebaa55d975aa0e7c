// The active page's bookkeeping that the reader drives: how many leaves it stands for (the grip,
// finger bookmarking and stack grab), where it came from, merging it, and a cancelled grab.
#include <gtest/gtest.h>

#include "sim/book_sim.h"
#include "support/scenes.h"

namespace folio::sim {
namespace {

TEST(ActivePage, GripMovesLeavesBetweenPageAndSourceBlock) {
  const SimParams p = test::sceneFromText("[book]\nleaves = 10\nopen_at_leaf = 6\n[sim]\ngrid = 8x6\n");
  BookSim<float, 8, 6> sim(p);
  ASSERT_EQ(sim.leftLeaves(), 6);
  ASSERT_EQ(sim.rightLeaves(), 4);
  EXPECT_FALSE(sim.setActiveLeaves(2));  // no active page yet
  ASSERT_TRUE(sim.beginActivePage(Side::Right));
  EXPECT_EQ(sim.activeSource(), Side::Right);
  EXPECT_TRUE(sim.setActiveLeaves(4));  // the whole right block
  EXPECT_EQ(sim.activeLeaves(), 4);
  EXPECT_EQ(sim.rightLeaves(), 0);
  EXPECT_FALSE(sim.setActiveLeaves(5));  // more than the block had
  EXPECT_FALSE(sim.setActiveLeaves(0));
  EXPECT_EQ(sim.activeLeaves(), 4);
  EXPECT_TRUE(sim.setActiveLeaves(2));  // two go back to the block
  EXPECT_EQ(sim.rightLeaves(), 2);
  EXPECT_EQ(sim.leftLeaves() + sim.rightLeaves() + sim.activeLeaves(), 10);
  for (int f = 0; f < 5; ++f) ASSERT_TRUE(sim.step().finite);
  // The page lies on the right block: it merges there, with all its leaves.
  EXPECT_EQ(sim.mergeActivePage(), Side::Right);
  EXPECT_FALSE(sim.hasActivePage());
  EXPECT_EQ(sim.rightLeaves(), 4);
  EXPECT_EQ(sim.leftLeaves(), 6);
}

TEST(ActivePage, MergeGoesWhereTheForeEdgeLies) {
  const SimParams p = test::sceneFromText("[book]\nleaves = 10\nopen_at_leaf = 6\n[sim]\ngrid = 8x6\n");
  BookSim<float, 8, 6> sim(p);
  ASSERT_TRUE(sim.beginActivePage(Side::Right, 3));
  const int node = p.grid_x * (p.grid_y + 1) + p.grid_y / 2;
  for (int f = 0; f <= 60; ++f) {
    sim.setGrab(0, node, test::turnArc(p, f / 60.0, 0.5 * p.height));
    ASSERT_TRUE(sim.step().finite);
  }
  EXPECT_EQ(sim.mergeActivePage(), Side::Left);
  EXPECT_EQ(sim.leftLeaves(), 9);
  EXPECT_EQ(sim.rightLeaves(), 1);
  EXPECT_FALSE(sim.grabbed());  // merging ends the grabs
}

TEST(ActivePage, CancelledGrabLosesTheSwingReleasedOneKeepsIt) {
  // Two identical books swing a page up; one lets go, the other is cancelled. The released
  // page's fore-edge keeps some of its swing; the cancelled one starts from rest.
  const SimParams p = test::sceneFromText("[book]\nleaves = 10\nopen_at_leaf = 6\n[sim]\ngrid = 8x6\n");
  BookSim<double, 8, 6> a(p), b(p);
  const int node = p.grid_x * (p.grid_y + 1) + p.grid_y / 2;
  Eigen::Vector3d last, now;
  for (auto* s : {&a, &b}) {
    ASSERT_TRUE(s->beginActivePage(Side::Right));
    for (int f = 0; f <= 20; ++f) {
      s->setGrab(0, node, test::turnArc(p, f / 60.0, 0.5 * p.height));
      last = s->pageNode(p.grid_x, p.grid_y / 2);
      s->step();
    }
  }
  now = a.pageNode(p.grid_x, p.grid_y / 2);
  ASSERT_EQ(now, b.pageNode(p.grid_x, p.grid_y / 2));
  const Eigen::Vector3d swing = (now - last).normalized();
  a.releaseGrab(0);
  b.cancelGrab(0);
  EXPECT_FALSE(b.grabbed());
  a.step();
  b.step();
  const double on_released = (a.pageNode(p.grid_x, p.grid_y / 2) - now).dot(swing);
  const double on_cancelled = (b.pageNode(p.grid_x, p.grid_y / 2) - now).dot(swing);
  std::printf("along the swing after one step: released %+.2f mm, cancelled %+.2f mm\n", on_released * 1e3,
              on_cancelled * 1e3);
  // Both spring back from the hand's pull (the page lags the hand); the released one less, by
  // the swing it keeps (1.5 mm here, a deterministic double-precision run).
  EXPECT_LT(on_cancelled, 0.0);
  EXPECT_GT(on_released - on_cancelled, 1e-3);
}

}  // namespace
}  // namespace folio::sim
