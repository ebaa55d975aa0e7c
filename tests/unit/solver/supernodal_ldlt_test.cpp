// SupernodalLdlt's own checks (the shared ones, dense reference, inertia, refinement, run on it
// through the typed tests of skyline_ldlt_test.cpp): the ordering keeps every constraint row after
// its primal unknowns, the work is close to SimplicialLDLT's AMD fill, the solution agrees with
// the skyline's, and bad input is refused.
#include "solver/supernodal_ldlt.h"

#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "unit/solver/kkt_systems.h"

namespace folio::solver {
namespace supernodal_ldlt_test {
namespace {

// The fill flops of Eigen's SimplicialLDLT (AMD) on a pattern, counted as folio-bench counts them.
double simplicialFillFlops(const test::KktSystem& s) {
  std::vector<Eigen::Triplet<double>> t;
  for (const auto& e : s.entries) {
    t.emplace_back(std::max(e.i, e.j), std::min(e.i, e.j), 1.0);
  }
  for (int r = 0; r < s.pattern.n; ++r) t.emplace_back(r, r, 1.0);
  Eigen::SparseMatrix<double> a(s.pattern.n, s.pattern.n);
  a.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> ldlt;
  ldlt.analyzePattern(a);
  ldlt.factorize(a);
  const auto& l = ldlt.matrixL().nestedExpression();
  double f = 0;
  for (int j = 0; j < s.pattern.n; ++j) {
    const double c = double(l.outerIndexPtr()[j + 1] - l.outerIndexPtr()[j]);
    f += c * (c + 1);
  }
  return f;
}

// Every constraint row comes after each primal unknown it touches.
void expectConstraintsLate(const test::KktSystem& s, const std::vector<int>& perm) {
  for (const auto& [i, j] : s.pattern.entries) {
    const int c = std::max(i, j), p = std::min(i, j);
    if (c >= s.pattern.num_primal && p < s.pattern.num_primal) {
      EXPECT_GT(perm[c], perm[p]) << "constraint row " << c << " before unknown " << p;
    }
  }
}

// The work of one factorization: with the AMD ordering within 1.5x of SimplicialLDLT's fill (the
// issue's goal); with the default (constraint rows late) below the skyline's blocked kernel.
TEST(SupernodalLdlt, GridWork) {
  for (auto [nx, ny] : {std::pair{12, 9}, std::pair{22, 16}}) {
    const test::GridKkt g = test::gridKkt(nx, ny, 15, 3.0);
    const test::KktSystem& s = g.system;
    SupernodalLdlt<float> late;
    late.analyze(s.pattern);
    expectConstraintsLate(s, late.permutation());
    test::SupernodalAmd<double> amd;
    amd.analyze(s.pattern);
    const double simplicial = simplicialFillFlops(s);
    SkylineLdlt<float> skyline;
    skyline.analyze(s.pattern);
    std::printf("[ info     ] grid %dx%d n %d: SimplicialLDLT fill %.3f MFLOP; supernodal amd %.3f "
                "(fill %.3f, %d supernodes), constraints-late %.3f (fill %.3f, %d supernodes); "
                "skyline %.3f\n",
                nx, ny, s.pattern.n, simplicial * 1e-6, amd.factorFlops() * 1e-6,
                amd.fillFlops() * 1e-6, amd.numSupernodes(), late.factorFlops() * 1e-6,
                late.fillFlops() * 1e-6, late.numSupernodes(), skyline.factorFlops() * 1e-6);
    EXPECT_NEAR(amd.fillFlops(), simplicial, 0.02 * simplicial);  // the same ordering
    EXPECT_LE(amd.factorFlops(), 1.5 * simplicial);
    EXPECT_LT(late.factorFlops(), skyline.factorFlops());
  }
}

// Same system, same right-hand side: the two factorizations agree (double, tight).
TEST(SupernodalLdlt, AgreesWithSkyline) {
  const test::GridKkt g = test::gridKkt(12, 9, 15, 3.0);
  const test::KktSystem& s = g.system;
  SupernodalLdlt<double> sn;
  SkylineLdlt<double> sky;
  sn.analyze(s.pattern);
  sky.analyze(s.pattern);
  s.load(sn);
  s.load(sky);
  ASSERT_TRUE(sn.factor());
  ASSERT_TRUE(sky.factor());
  EXPECT_EQ(sn.stats().negative_pivots, sky.stats().negative_pivots);
  std::vector<double> b1(s.pattern.n), b2;
  for (int i = 0; i < s.pattern.n; ++i) b1[i] = 1.0 + (i % 5);
  b2 = b1;
  sn.solve(b1.data(), 1e-14, 4);
  sky.solve(b2.data(), 1e-14, 4);
  double diff = 0, norm = 0;
  for (int i = 0; i < s.pattern.n; ++i) {
    diff = std::max(diff, std::abs(b1[i] - b2[i]));
    norm = std::max(norm, std::abs(b2[i]));
  }
  EXPECT_LE(diff, 1e-8 * norm);
}

// With a given ordering that puts constraint rows first, the factorization still runs (the
// quasi-definite matrix factors in any order) and solves after refinement, in double.
TEST(SupernodalLdlt, ConstraintsFirstOrderingInDouble) {
  const test::KktSystem s = test::randomKkt(40, 12, 6, 4);
  const int n = s.pattern.n, np = s.pattern.num_primal;
  std::vector<int> perm(n);
  for (int i = 0; i < n; ++i) perm[i] = i < np ? i + (n - np) : i - np;
  SupernodalLdlt<double> solver;
  solver.analyze(s.pattern, perm);
  s.load(solver);
  ASSERT_TRUE(solver.factor());
  EXPECT_EQ(solver.stats().negative_pivots, n - np);
  std::vector<double> b(n, 1.0);
  solver.solve(b.data(), 1e-12, 4);
  EXPECT_LE(solver.stats().relative_residual, 1e-9);
}

TEST(SupernodalLdlt, SlotOutsideThePatternThrows) {
  KktPattern p;
  p.n = 3;
  p.num_primal = 3;
  p.entries = {{0, 1}};
  SupernodalLdlt<float> solver;
  solver.analyze(p, test::identity(3));
  EXPECT_GE(solver.slot(1, 0), 0);
  EXPECT_GE(solver.slot(2, 2), 0);
  EXPECT_THROW(static_cast<void>(solver.slot(2, 0)), std::invalid_argument);
  EXPECT_THROW(static_cast<void>(solver.slot(1, 2)), std::invalid_argument);
  EXPECT_THROW(static_cast<void>(solver.slot(0, 3)), std::invalid_argument);
}

TEST(SupernodalLdlt, AnalyzeRejectsBadInput) {
  KktPattern p;
  p.n = 3;
  p.num_primal = 2;
  p.entries = {{0, 1}, {2, 0}};
  SupernodalLdlt<double> solver;
  EXPECT_THROW(solver.analyze(p, {0, 0, 1}), std::invalid_argument);
  EXPECT_THROW(solver.analyze(p, {0, 1}), std::invalid_argument);
  p.entries.emplace_back(3, 0);
  EXPECT_THROW(solver.analyze(p), std::invalid_argument);
}

}  // namespace
}  // namespace supernodal_ldlt_test
}  // namespace folio::solver
