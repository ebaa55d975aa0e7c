// The active page's bookkeeping that the reader drives: how many leaves it stands for (the grip,
// finger bookmarking and stack grab), where it came from, merging it, and a cancelled grab.
#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <utility>
#include <vector>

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

// A grab on a point of a cell (the reader's finger between nodes): a, b = 0 is the node grab
// itself, bit for bit; the held point (not a node) goes where the hand is; a point grab on a
// border cell or with a, b outside [0, 1] or NaN is no grab; the state saves it.
TEST(ActivePage, PointGrabHoldsThePointOfItsCell) {
  const SimParams p = test::sceneFromText("[book]\nleaves = 10\nopen_at_leaf = 6\n[sim]\ngrid = 8x6\n");
  using Sim = BookSim<double, 8, 6>;
  const int node = Sim::pageIndex(5, 2);
  {
    Sim a(p), b(p);
    for (Sim* s : {&a, &b}) ASSERT_TRUE(s->beginActivePage(Side::Right));
    for (int f = 0; f <= 20; ++f) {
      const Eigen::Vector3d t = test::turnArc(p, f / 60.0, 0.3 * p.height);
      a.setGrab(0, node, t);
      b.setGrabPoint(0, node, 0.0, 0.0, t);
      a.step();
      b.step();
    }
    for (int i = 0; i <= 8; ++i)
      for (int j = 0; j <= 6; ++j) ASSERT_EQ(a.pageNode(i, j), b.pageNode(i, j)) << i << "," << j;
  }
  Sim sim(p);
  ASSERT_TRUE(sim.beginActivePage(Side::Right));
  const double a = 0.3, b = 0.7;
  auto held = [&](const Sim& s) {
    return ((1 - a) * (1 - b) * s.pageNode(5, 2) + a * (1 - b) * s.pageNode(6, 2) +
            (1 - a) * b * s.pageNode(5, 3) + a * b * s.pageNode(6, 3)).eval();
  };
  const Eigen::Vector3d target = held(sim) + Eigen::Vector3d(-0.01, 0.04, 0.0);  // lift it 4 cm
  for (int f = 0; f < 120; ++f) {
    sim.setGrabPoint(0, node, a, b, target);
    ASSERT_TRUE(sim.step().finite);
  }
  // The hand's spring holds the point against the page's weight: within a few mm of the target,
  // and nearer it than any of the cell's corners.
  const double off = (held(sim) - target).norm();
  std::printf("held point %.2f mm from the hand; corners %.2f %.2f %.2f %.2f mm\n", off * 1e3,
              (sim.pageNode(5, 2) - target).norm() * 1e3, (sim.pageNode(6, 2) - target).norm() * 1e3,
              (sim.pageNode(5, 3) - target).norm() * 1e3, (sim.pageNode(6, 3) - target).norm() * 1e3);
  EXPECT_LT(off, 0.01);
  for (const auto& [i, j] : {std::pair{5, 2}, {6, 2}, {5, 3}, {6, 3}})
    EXPECT_LT(off, (sim.pageNode(i, j) - target).norm()) << i << "," << j;
  // The state holds the point: a copy loaded from it steps the same.
  std::vector<double> state;
  sim.saveState(state);
  Sim copy(p);
  ASSERT_TRUE(copy.beginActivePage(Side::Right));
  copy.loadState(state);
  sim.step();
  copy.step();
  EXPECT_EQ(held(sim), held(copy));
  // Unusable point grabs end the grab (the page stays safe).
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const int unusable[][1] = {{Sim::pageIndex(0, 2)}, {Sim::pageIndex(7, 2)}, {Sim::pageIndex(5, 5)},
                             {Sim::pageIndex(5, 0)}};
  for (const auto& u : unusable) {  // a cell with a border corner
    sim.setGrabPoint(0, u[0], 0.5, 0.5, target);
    EXPECT_FALSE(sim.grabbed()) << u[0];
  }
  for (const auto& [ua, ub] : {std::pair{nan, 0.5}, {0.5, nan}, {1.5, 0.5}, {0.5, -0.1}}) {
    sim.setGrabPoint(0, node, 0.3, 0.7, target);
    ASSERT_TRUE(sim.grabbed());
    sim.setGrabPoint(0, node, ua, ub, target);
    EXPECT_FALSE(sim.grabbed()) << ua << "," << ub;
  }
}

}  // namespace
}  // namespace folio::sim
