// Reports restart steps from saved states and hand the KKT systems to outside solvers
// (SimulationProbe::saveState / loadState / setKktSolver). Checks: a state restored into a fresh
// simulation continues bit for bit; a float state continues in double within float rounding; a
// state of another grid is refused; an outside dense solver gives the built-in solver's steps.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <stdexcept>

#include "sim/book_sim.h"
#include "support/scenes.h"

namespace folio::sim {
namespace {

constexpr int kNode = BookSim<float, 11, 8>::pageIndex(10, 4);

// A page of the right block lifted and dragged part of the way over the binding.
template <class Sim>
void dragHalfway(Sim& sim, const SimParams& p, int frames) {
  ASSERT_TRUE(sim.beginActivePage(Side::Right));
  for (int f = 0; f < frames; ++f) {
    sim.setGrab(0, kNode, test::turnArc(p, 0.5 * (f + 1) / frames, 0.5 * p.height));
    sim.step();
  }
}

template <class A, class B>
double maxPageDistance(const A& a, const B& b) {
  double d = 0;
  for (int i = 0; i <= 11; ++i)
    for (int j = 0; j <= 8; ++j) d = std::max(d, (a.pageNode(i, j) - b.pageNode(i, j)).norm());
  return d;
}

TEST(SimState, RestoredStateContinuesBitForBit) {
  const SimParams p = test::sampleBook();
  BookSim<float, 11, 8> a(p), b(p);
  dragHalfway(a, p, 20);
  std::vector<double> state;
  a.saveState(state);
  b.loadState(state);
  EXPECT_TRUE(b.hasActivePage());
  EXPECT_EQ(b.leftLeaves(), a.leftLeaves());
  for (int f = 0; f < 10; ++f) {
    const Eigen::Vector3d target = test::turnArc(p, 0.5 + 0.05 * f, 0.5 * p.height);
    a.setGrab(0, kNode, target);
    b.setGrab(0, kNode, target);
    a.step();
    b.step();
  }
  EXPECT_EQ(maxPageDistance(a, b), 0.0);
  for (int k = 0; k < a.midlineCount(); ++k) EXPECT_EQ(a.midlineNode(k), b.midlineNode(k));
}

TEST(SimState, FloatStateContinuesInDouble) {
  const SimParams p = test::sampleBook();
  BookSim<float, 11, 8> a(p);
  BookSim<double, 11, 8> b(p);
  dragHalfway(a, p, 20);
  std::vector<double> state;
  a.saveState(state);
  b.loadState(state);
  EXPECT_EQ(maxPageDistance(a, b), 0.0);  // float values are exact in double
  a.step();
  b.step();
  // Not rounding alone: the skyline regularizes the constraint block with 3.8e-6 (float) against
  // 1e-7 (double) of its scale, which moves a step on near-dependent DOG rows by ~0.2 mm.
  const double d = maxPageDistance(a, b);
  EXPECT_LT(d, 1e-3) << "one step, float vs double";
  EXPECT_GT(d, 0.0) << "the two precisions cannot agree exactly";
}

TEST(SimState, StateOfAnotherGridIsRefused) {
  const SimParams p = test::sampleBook();
  BookSim<float, 5, 4> small(p);
  BookSim<float, 11, 8> sim(p);
  std::vector<double> state;
  small.saveState(state);
  EXPECT_THROW(sim.loadState(state), std::invalid_argument);
  state.clear();
  EXPECT_THROW(sim.loadState(state), std::invalid_argument);
}

// A dense double LU of the same matrix, regularized like the skyline on the constraint rows.
class DenseSolver final : public KktSolver {
 public:
  bool solve(int system, int n, int num_primal, const std::vector<solver::KktEntry>& lower,
             std::vector<double>& rhs, double& t_factor, double& t_solve, double& residual) override {
    ++calls;
    saw_page |= system == 1;
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
    double big = 0;
    for (const auto& e : lower) {
      a(e.row, e.col) += e.value;
      if (e.row != e.col) a(e.col, e.row) += e.value;
      big = std::max(big, std::abs(e.value));
    }
    for (int r = num_primal; r < n; ++r) a(r, r) -= 1e-12 * big;
    const Eigen::VectorXd b = Eigen::Map<Eigen::VectorXd>(rhs.data(), n);
    const Eigen::VectorXd x = a.fullPivLu().solve(b);
    residual = (a * x - b).norm() / b.norm();
    Eigen::Map<Eigen::VectorXd>(rhs.data(), n) = x;
    t_factor = t_solve = 0;
    return x.allFinite();
  }
  int calls = 0;
  bool saw_page = false;
};

TEST(SimState, OutsideSolverGivesTheBuiltInSteps) {
  // Every frame b restarts from a's state, so the comparison is one step at a time.
  const SimParams p = test::sampleBook();
  BookSim<double, 5, 4> a(p), b(p);
  DenseSolver dense;
  b.setKktSolver(&dense);
  ASSERT_TRUE(a.beginActivePage(Side::Right));
  std::vector<double> state;
  double worst = 0;
  for (int f = 0; f < 15; ++f) {
    a.setGrab(0, BookSim<double, 5, 4>::pageIndex(4, 2), test::turnArc(p, 0.04 * (f + 1), 0.5 * p.height));
    a.saveState(state);
    b.loadState(state);
    ASSERT_TRUE(a.step().finite);
    const StepInfo info = b.step();
    ASSERT_TRUE(info.finite);
    EXPECT_LT(info.kkt_residual, 1e-9);
    double d = 0;
    for (int i = 0; i <= 5; ++i)
      for (int j = 0; j <= 4; ++j) d = std::max(d, (a.pageNode(i, j) - b.pageNode(i, j)).norm());
    worst = std::max(worst, d);
  }
  EXPECT_EQ(dense.calls, 15);
  EXPECT_TRUE(dense.saw_page);
  std::printf("outside dense LU vs built-in skyline, one step: max page node distance %.3g m\n", worst);
  // Not exactly equal: on a near-flat page the linearized DOG rows are dependent and slightly
  // inconsistent, and the step's compromise between them depends on the regularization of the
  // constraint block (skyline: 1e-7 of its equilibrated scale; here 1e-12): ~30 um a step. A step
  // that ignored the solution would be off by millimetres.
  EXPECT_LT(worst, 1e-4) << "the same Newton step, solved by another method";
  EXPECT_GT((a.pageNode(5, 2) - Eigen::Vector3d(p.width, 0, 0)).norm(), 0.01) << "the page moved";
}

}  // namespace
}  // namespace folio::sim
