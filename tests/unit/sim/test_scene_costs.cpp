// A scene pays only for what it has: a book at rest does not solve, a book without an active
// page solves the 2D blocks alone, and only a hard cover has board nodes.
#include <gtest/gtest.h>

#include "reader/turn_lifecycle.h"
#include "sim/book_sim.h"
#include "support/scenes.h"

namespace folio::sim {
namespace {

TEST(SceneCosts, BookAtRestDoesNotSolve) {
  BookSim<float, 11, 8> sim(test::sampleBook());
  // Start-up settles the blocks; every frame after that returns at once.
  for (int f = 0; f < 10; ++f) {
    const StepInfo info = sim.step();
    EXPECT_FALSE(info.solved);
    EXPECT_TRUE(info.at_rest);
    EXPECT_EQ(info.newton_iterations, 0);
  }
  const Eigen::Vector3d before = sim.midlineNode(3);
  sim.step();
  EXPECT_EQ(sim.midlineNode(3), before);
}

TEST(SceneCosts, ActivePageWakesTheSolveAndRestEndsIt) {
  const SimParams p = test::sampleBook();
  BookSim<float, 11, 8> sim(p);
  const int blocks_only = sim.numPrimal();
  ASSERT_TRUE(sim.beginActivePage(Side::Right));
  EXPECT_GT(sim.numPrimal(), blocks_only + 3 * 11 * 9);  // the 3D page joins the system
  EXPECT_TRUE(sim.step().solved);
  // Left alone, the page lies back down, merges, and the book comes to rest again.
  bool merged = false, rest = false;
  reader::TurnLifecycle turns;
  for (int f = 0; f < 600 && !rest; ++f) {
    const StepInfo info = turns.step(sim);
    merged |= info.merged;
    rest = info.at_rest;
  }
  EXPECT_TRUE(merged);
  EXPECT_TRUE(rest);
  EXPECT_FALSE(sim.hasActivePage());
  EXPECT_EQ(sim.numPrimal(), blocks_only);
  EXPECT_EQ(sim.rightLeaves(), p.leaves - p.left_leaves);
}

TEST(SceneCosts, OnlyAHardCoverHasBoardNodes) {
  SimParams p = test::sampleBook();
  p.cover = book::CoverType::Soft;
  EXPECT_EQ((BookSim<float, 5, 4>(p).coverCount()), 0);
  p.cover = book::CoverType::None;
  EXPECT_EQ((BookSim<float, 5, 4>(p).coverCount()), 0);
  p.cover = book::CoverType::Hard;
  p.cover_thickness = 0.002;
  p.cover_areal_density = 1.2;
  EXPECT_EQ((BookSim<float, 5, 4>(p).coverCount()), 2);
}

}  // namespace
}  // namespace folio::sim
