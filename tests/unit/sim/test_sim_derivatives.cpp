// The assembled system against finite differences (double): gradient of the incremental
// potential, its Hessian, the constraint Jacobian and the lambda-weighted constraint Hessian, on
// random configurations of a book with an active page, a hard-cover book and a clamped sheet.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "sim/book_sim.h"

namespace folio::sim {
namespace {

using Sim = BookSim<double, 5, 4>;

SimParams bookParams(book::CoverType cover, bool seed) {
  SimParams p;
  p.width = 0.15;
  p.height = 0.21;
  p.grid_x = 5;
  p.grid_y = 4;
  p.leaves = 40;
  p.left_leaves = 20;
  p.midline_nodes = 9;
  p.cover = cover;
  if (cover != book::CoverType::None) {
    p.cover_thickness = 0.002;
    p.cover_areal_density = 1.2;
    p.cover_bending_stiffness = 2.0;
  }
  p.seed_model = seed;
  p.uniform_mass = seed;
  p.bend3d = 3.3e-4;
  p.bend2d = 3.3e-4;
  p.glue = 2e-3;
  p.iso3d = 2e4;
  p.pos = 1.0;
  p.project_hessian = false;  // the exact Hessian is what finite differences see
  return p;
}

// Perturbs every free coordinate by up to `amount` (m), deterministically.
void perturb(Sim& sim, double amount, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amount, amount);
  std::vector<double> q(sim.numPrimal());
  sim.freeCoords(q.data());
  for (double& v : q) v += u(rng);
  sim.setFreeCoords(q.data());
}

struct Checked {
  double grad = 0, hess = 0, jac = 0, chess = 0;
};

Checked check(Sim& sim) {
  const int n = sim.numPrimal(), m = sim.numRows();
  std::vector<double> q(n), g(n), c(m);
  sim.freeCoords(q.data());
  const double h = 1e-7;
  Eigen::VectorXd grad(n), fd_grad(n);
  sim.energyGradient(g.data());
  for (int i = 0; i < n; ++i) grad[i] = g[i];
  Eigen::MatrixXd fd_h(n, n), fd_j(m, n);
  std::vector<double> lam(m);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (double& l : lam) l = u(rng);
  // FD of J^T lambda gives the lambda-weighted constraint Hessian.
  Eigen::MatrixXd H0, J0;
  sim.denseBlocks(H0, J0, nullptr);
  Eigen::MatrixXd Hl, Jl;
  sim.denseBlocks(Hl, Jl, lam.data());
  const Eigen::Map<Eigen::VectorXd> lv(lam.data(), m);
  Eigen::MatrixXd fd_ch(n, n);
  for (int i = 0; i < n; ++i) {
    auto at = [&](double d) {
      std::vector<double> qq = q;
      qq[i] += d;
      sim.setFreeCoords(qq.data());
    };
    at(h);
    const double ep = sim.incrementalEnergy();
    sim.energyGradient(g.data());
    Eigen::VectorXd gp = Eigen::Map<Eigen::VectorXd>(g.data(), n);
    sim.constraintValues(c.data());
    Eigen::VectorXd cp = Eigen::Map<Eigen::VectorXd>(c.data(), m);
    Eigen::MatrixXd Hp, Jp;
    sim.denseBlocks(Hp, Jp, nullptr);
    Eigen::VectorXd jtlp = Jp.transpose() * lv;
    at(-h);
    const double em = sim.incrementalEnergy();
    sim.energyGradient(g.data());
    Eigen::VectorXd gm = Eigen::Map<Eigen::VectorXd>(g.data(), n);
    sim.constraintValues(c.data());
    Eigen::VectorXd cm = Eigen::Map<Eigen::VectorXd>(c.data(), m);
    Eigen::MatrixXd Hm, Jm;
    sim.denseBlocks(Hm, Jm, nullptr);
    Eigen::VectorXd jtlm = Jm.transpose() * lv;
    fd_grad[i] = (ep - em) / (2 * h);
    fd_h.col(i) = (gp - gm) / (2 * h);
    fd_j.col(i) = (cp - cm) / (2 * h);
    fd_ch.col(i) = (jtlp - jtlm) / (2 * h);
  }
  sim.setFreeCoords(q.data());
  auto rel = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
    return (a - b).norm() / std::max(1e-12, b.norm());
  };
  Checked r;
  r.grad = rel(grad, fd_grad);
  r.hess = rel(H0, fd_h);
  r.jac = rel(J0, fd_j);
  r.chess = rel(Hl - H0, fd_ch);
  return r;
}

void expectMatches(const Checked& r) {
  EXPECT_LT(r.grad, 1e-5);
  EXPECT_LT(r.hess, 1e-5);
  EXPECT_LT(r.jac, 1e-6);
  EXPECT_LT(r.chess, 1e-5);
}

TEST(SimDerivatives, BookWithActivePageAndGrab) {
  for (bool seed : {false, true}) {
    Sim sim(bookParams(book::CoverType::Soft, seed));
    ASSERT_TRUE(sim.beginActivePage(Side::Right));
    sim.setGrab(0, Sim::pageIndex(4, 2), Eigen::Vector3d(0.05, 0.08, 0.1));
    for (unsigned trial = 0; trial < 3; ++trial) {
      perturb(sim, 0.004, 100 + trial);
      sim.freezeVelocities();
      perturb(sim, 0.002, 200 + trial);  // x != x_pred: the inertia and damping terms count
      SCOPED_TRACE(testing::Message() << "seed model " << seed << " trial " << trial);
      expectMatches(check(sim));
    }
  }
}

// The same with the hand's pull bounded (SimParams::grab_weights) and the target far enough for
// the grab to slide: the sliding branch of GrabTerm inside the whole step's energy.
TEST(SimDerivatives, BookWithASlidingGrab) {
  SimParams p = bookParams(book::CoverType::Soft, false);
  p.grab_weights = 0.5;  // reach 0.5 * leaf weight / (2 pos): well under the 0.1 m to the target
  Sim sim(p);
  ASSERT_TRUE(sim.beginActivePage(Side::Right));
  const Eigen::Vector3d target(0.05, 0.08, 0.1);
  sim.setGrab(0, Sim::pageIndex(4, 2), target);
  const double reach = p.grab_weights * p.leaf_mass() * p.gravity / (2 * p.pos);
  ASSERT_GT((sim.pageNode(4, 2) - target).norm(), 2 * reach) << "the grab would not slide";
  for (unsigned trial = 0; trial < 3; ++trial) {
    perturb(sim, 0.004, 300 + trial);
    sim.freezeVelocities();
    perturb(sim, 0.002, 400 + trial);
    SCOPED_TRACE(testing::Message() << "trial " << trial);
    expectMatches(check(sim));
  }
}

// A grab on a point of a cell (the reader's finger): the four corners share the term by their
// bilinear weights, within the spring's reach and sliding beyond it.
TEST(SimDerivatives, BookWithAPointGrab) {
  for (double weights : {0.0, 0.5}) {  // 0: the spring at any distance; 0.5: it slides
    SimParams p = bookParams(book::CoverType::Soft, false);
    p.grab_weights = weights;
    p.pos = 1e4;  // as stiff as the membrane: the whole-system norms see the grab's blocks
    Sim sim(p);
    ASSERT_TRUE(sim.beginActivePage(Side::Right));
    sim.setGrabPoint(0, Sim::pageIndex(2, 1), 0.35, 0.8, Eigen::Vector3d(0.05, 0.08, 0.1));
    ASSERT_TRUE(sim.grabbed());
    for (unsigned trial = 0; trial < 3; ++trial) {
      perturb(sim, 0.004, 500 + trial);
      sim.freezeVelocities();
      perturb(sim, 0.002, 600 + trial);
      SCOPED_TRACE(testing::Message() << "grab weights " << weights << " trial " << trial);
      expectMatches(check(sim));
    }
  }
}

TEST(SimDerivatives, PagePressedIntoItsBlockWithContactsInTheStep) {
  // The page lies on the right block; the contacts are found there, then the nodes are moved up
  // to 2 mm either way, so some press into their planes (node and corner contacts) and some not.
  SimParams p = bookParams(book::CoverType::Soft, false);
  p.contact = book::Contact::Step;
  SimParams projected = p;
  projected.contact = book::Contact::Project;
  Sim sim(p), other(projected);
  for (Sim* s : {&sim, &other}) {
    ASSERT_TRUE(s->beginActivePage(Side::Right));
    s->freezeVelocities();
    perturb(*s, 0.002, 300);
  }
  expectMatches(check(sim));
  // The contacts took part: the same state without them has another energy and Hessian.
  Eigen::MatrixXd h_step, h_projected, j;
  sim.denseBlocks(h_step, j, nullptr);
  other.denseBlocks(h_projected, j, nullptr);
  EXPECT_GT(sim.incrementalEnergy(), other.incrementalEnergy());
  EXPECT_GT((h_step - h_projected).norm(), 1e-4 * h_projected.norm());
}

TEST(SimDerivatives, HardCoverBlocksOnly) {
  Sim sim(bookParams(book::CoverType::Hard, false));
  ASSERT_FALSE(sim.hasActivePage());
  EXPECT_EQ(sim.coverCount(), 2);
  perturb(sim, 0.003, 5);
  expectMatches(check(sim));
}

TEST(SimDerivatives, ClampedSheet) {
  SimParams p = bookParams(book::CoverType::None, false);
  p.sheet = true;
  p.clamp = book::Clamp::X0;
  p.clamp_angle = 0.3;
  Sim sim(p);
  perturb(sim, 0.003, 9);
  expectMatches(check(sim));
}

// A free sheet: every edge and corner carries the free-edge bending stencils (curvature across
// the edge in a square of its own).
TEST(SimDerivatives, FreeSheetEdgeBending) {
  SimParams p = bookParams(book::CoverType::None, false);
  p.sheet = true;
  p.clamp = book::Clamp::None;
  Sim sim(p);
  perturb(sim, 0.006, 13);
  sim.freezeVelocities();
  perturb(sim, 0.002, 14);
  expectMatches(check(sim));
}

// The sign convention of the multipliers, from the step itself: it solves
// [H J^T; J 0] [dx; lambda] = [-g; -c], so at a converged step g + J^T lambda = 0 and the Lagrangian
// is E + lambda^T C; the constraint Hessian the assembly adds with those multipliers must be the
// Hessian of that Lagrangian (finite differences of g + J^T lambda), and at the step's solution
// (a constrained minimum) positive definite on the rows' tangent space. A clamped sheet pulled by
// the hand: no collisions move it after the iterations. Fails if the step stored -lambda
// (|g - J^T lambda| = 1.03 here for |g| = 0.52, |g + J^T lambda| = 7e-7) or the assembly weighted
// the Hessian by -lambda (the finite differences then differ by twice the constraint Hessian).
TEST(SimDerivatives, StepMultipliersMakeTheLagrangianStationary) {
  SimParams p = bookParams(book::CoverType::None, false);
  p.sheet = true;
  p.clamp = book::Clamp::X0;
  p.clamp_angle = 0.6;
  p.newton_iterations = 30;
  p.constraint_hessian = true;
  Sim sim(p);
  // The hand pulls the free edge's middle out and up: the rows carry the sheet against it.
  sim.setGrab(0, Sim::pageIndex(5, 2), Eigen::Vector3d(0.17, 0.06, 0.05));
  for (int f = 0; f < 4; ++f) ASSERT_TRUE(sim.step().finite);
  const int n = sim.numPrimal(), m = sim.numRows();
  std::vector<double> g(n), lam(m), q(n);
  sim.energyGradient(g.data());
  sim.multipliers(lam.data());
  const Eigen::Map<Eigen::VectorXd> gv(g.data(), n), lv(lam.data(), m);
  Eigen::MatrixXd H0, J, Hl;
  sim.denseBlocks(H0, J, nullptr);
  sim.denseBlocks(Hl, J, lam.data());
  ASSERT_GT(gv.norm(), 1e-3);  // the rows carry the sheet: a real test of the sign
  EXPECT_LT((gv + J.transpose() * lv).norm(), 1e-5 * gv.norm());
  EXPECT_GT((gv - J.transpose() * lv).norm(), gv.norm());
  // Finite differences of the Lagrangian's gradient against the assembled Hessian.
  sim.freeCoords(q.data());
  const double h = 1e-7;
  Eigen::MatrixXd fd(n, n);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd side[2];
    for (int s = 0; s < 2; ++s) {
      std::vector<double> qq = q;
      qq[i] += s == 0 ? h : -h;
      sim.setFreeCoords(qq.data());
      Eigen::MatrixXd Hs, Js;
      sim.denseBlocks(Hs, Js, nullptr);
      std::vector<double> gs(n);
      sim.energyGradient(gs.data());
      side[s] = Eigen::Map<Eigen::VectorXd>(gs.data(), n) + Js.transpose() * lv;
    }
    fd.col(i) = (side[0] - side[1]) / (2 * h);
  }
  sim.setFreeCoords(q.data());
  EXPECT_LT((Hl - fd).norm(), 1e-5 * fd.norm());
  // Second order: positive on the tangent space of the rows with +lambda.
  const Eigen::MatrixXd Z = Eigen::FullPivLU<Eigen::MatrixXd>(J).kernel();
  const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(Z).householderQ() *
                            Eigen::MatrixXd::Identity(Z.rows(), Z.cols());
  auto minEig = [&](const Eigen::MatrixXd& a) {
    return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Q.transpose() * a * Q).eigenvalues().minCoeff();
  };
  EXPECT_GT(minEig(Hl), 0.1 * minEig(H0));  // 0.47 against 0.51 for the energy alone
}

// The line search and the step's residual take the rows' values from a values-only pass; it must
// give what the assembly puts in the right-hand side (one formula for every row kind).
TEST(SimDerivatives, RowValuesMatchTheAssembledRows) {
  for (book::CoverType cover : {book::CoverType::Soft, book::CoverType::Hard}) {
    Sim sim(bookParams(cover, false));
    ASSERT_TRUE(sim.beginActivePage(Side::Right));
    perturb(sim, 0.004, 11);
    const int np = sim.numPrimal(), nr = sim.numRows();
    std::vector<double> rhs, c(std::size_t(nr), 0.0);
    sim.assembleStepSystem(rhs);
    sim.constraintValues(c.data());
    ASSERT_EQ(int(rhs.size()), np + nr);
    for (int r = 0; r < nr; ++r) EXPECT_NEAR(c[r], -rhs[np + r], 1e-12 * (1 + std::abs(c[r]))) << r;
  }
}

TEST(SimDerivatives, SoftCoverHasNoCoverNodes) {
  Sim soft(bookParams(book::CoverType::Soft, false));
  Sim none(bookParams(book::CoverType::None, false));
  Sim hard(bookParams(book::CoverType::Hard, false));
  EXPECT_EQ(soft.coverCount(), 0);
  EXPECT_EQ(none.coverCount(), 0);
  EXPECT_EQ(hard.coverCount(), 2);
  EXPECT_EQ(soft.numPrimal(), none.numPrimal());
  EXPECT_EQ(hard.numPrimal(), soft.numPrimal() + 4);
}

}  // namespace
}  // namespace folio::sim
