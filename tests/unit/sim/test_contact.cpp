// The contacts inside the step (SimParams::contact, book_sim_contact.h) against the projection
// after it, on a page turned by Newton run to convergence: the converged page must stay paper.
// Solved to convergence with the projection after the step, the page falls through the block
// within the step and the projection then shortens the edges over the fold (measured: 15 % mean
// maximum stretch on the benchmark sequence, mostly compression); with the contacts in the step
// it stays within a few per mille.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "sim/book_sim.h"
#include "support/scenes.h"

namespace folio::sim {
namespace contact_test {  // its own: the test binary compiles its files together
namespace {

using Sim = BookSim<float, 11, 8>;

struct TurnStretch {
  double max_mean = 0, worst = 0;
  int left_gained = 0;
};

// The reference paperback's top right leaf dragged along test::turnArc over 0.75 s with up to
// `newton` iterations a step, released, then stepped 1 s more; the per-frame maximum edge stretch
// averaged over the frames with the page.
TurnStretch turnConverged(book::Contact contact, int newton) {
  SimParams p = test::sampleBook();
  p.newton_iterations = newton;
  p.contact = contact;
  Sim sim(p);
  const int left = sim.leftLeaves();
  EXPECT_TRUE(sim.beginActivePage(Side::Right));
  const int drag = int(0.75 / p.dt), frames = drag + int(1.0 / p.dt);
  TurnStretch r;
  int counted = 0;
  for (int f = 0; f < frames && sim.hasActivePage(); ++f) {
    if (f < drag)
      sim.setGrab(0, Sim::pageIndex(11, 4), test::turnArc(p, double(f + 1) / drag, 0.5 * p.height));
    else
      sim.releaseGrab(0);
    const StepInfo info = sim.step();
    EXPECT_TRUE(info.finite) << "frame " << f;
    const FrameMetrics m = sim.metrics();
    r.max_mean += m.stretch_max;
    r.worst = std::max(r.worst, m.stretch_max);
    ++counted;
    if (info.fore_edge_lying && f > drag + 15) {
      sim.mergeActivePage();
      break;
    }
  }
  r.max_mean /= std::max(counted, 1);
  r.left_gained = sim.leftLeaves() - left;
  std::printf("contact %s, up to %d Newton iterations: stretch max mean %.4f, worst %.4f, left +%d\n",
              contact == book::Contact::Project ? "project" : "in the step", newton, r.max_mean,
              r.worst, r.left_gained);
  return r;
}

TEST(ContactInTheStep, ConvergedTurnStaysPaper) {
  const TurnStretch step = turnConverged(book::Contact::Auto, 30);  // auto at 30: in the step
  EXPECT_LT(step.max_mean, 0.02);
  EXPECT_EQ(step.left_gained, 1);
}

TEST(ContactInTheStep, ProjectionAfterAConvergedStepCompressesThePage) {
  // Why the contacts go into the step when Newton converges: the same turn with the projection.
  const TurnStretch projected = turnConverged(book::Contact::Project, 30);
  EXPECT_GT(projected.max_mean, 0.04);
}

}  // namespace
}  // namespace contact_test
}  // namespace folio::sim
