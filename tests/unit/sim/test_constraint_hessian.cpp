// The constraint Hessian (SimParams::constraint_hessian) in the step: where it enters and what
// happens when it breaks the Newton matrix's inertia (book_sim_assembly.h, factorNewtonSystem).
#include <gtest/gtest.h>

#include <cstdio>

#include "sim/book_sim.h"
#include "support/scenes.h"

namespace folio::sim {
namespace {

// With the constraint Hessian the page follows the hand as without it: on a light page of book
// paper the DOG rows' lambda Hess C turns the reduced Hessian indefinite, and the solver's inertia
// correction (a shift of the whole primal diagonal) used to damp the hand's pull with it. Two
// Newton iterations a step (the constraint Hessian enters in the second). Mean distance of the
// grabbed node to the hand over the first 12 frames of a turn (float, x86-64): 20.0 mm without,
// 19.4 mm with; before the fix 46.1 mm with.
double handLag(bool constraint_hessian) {
  SimParams p = test::sceneFromText(
      "[book]\nleaves = 20\nwidth_mm = 148\nheight_mm = 210\nopen_at_leaf = 10\npaper = book\n"
      "[cover]\ntype = soft\n[sim]\ngrid = 8x6\nmidline_nodes = 9\nnewton_iterations = 2\n");
  p.constraint_hessian = constraint_hessian;
  BookSim<float, 8, 6> sim(p);
  EXPECT_TRUE(sim.beginActivePage(Side::Right));
  const int node = BookSim<float, 8, 6>::pageIndex(8, 3);
  double lag = 0;
  constexpr int kFrames = 12;
  for (int f = 0; f < kFrames; ++f) {
    const Eigen::Vector3d target = test::turnArc(p, f / 48.0, 0.105);
    sim.setGrab(0, node, target);
    EXPECT_TRUE(sim.step().finite);
    lag += (sim.pageNode(8, 3) - target).norm();
  }
  return lag / kFrames;
}

TEST(ConstraintHessian, PageFollowsTheHand) {
  const double without = handLag(false), with = handLag(true);
  std::printf("mean lag without %.2f mm, with %.2f mm\n", without * 1e3, with * 1e3);
  EXPECT_LT(with, 1.2 * without);
}

}  // namespace
}  // namespace folio::sim
