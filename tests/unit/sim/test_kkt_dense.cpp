// The skyline LDL^T on real KKT systems of a page turn against a dense double-precision solve
// of the same matrix.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cstdio>
#include <ostream>
#include <string>

#include "sim/book_sim.h"
#include "support/scenes.h"

namespace folio::sim {
namespace {

// How a book's frames are checked. The reference paperback's tests assert every check on every
// sampled frame. The other books (KktDenseBooks) sample fewer frames (the dense solves are most of
// the cost under emulation), and their float variant checks the skyline's residual alone, with no
// dense solve: in float the 5000-leaf book's rounded matrix is nearly singular where the exact one
// is singular (the DOG rows), and the dense LU then took a step 0.6 m long along that direction
// (frame 12: dense residual 6.5e-9, primal difference 0.98) while the skyline's regularized step
// stayed 0.03 m.
struct Checks {
  int stride = 6;                  // every stride-th frame
  int frames = 60;                 // frames stepped
  bool reference = true;           // solve densely too: its floor and the primal difference
  double frame0_dense = 1e-8;      // the dense floor's bound on the singular frame 0
  bool frame0_relative = false;    // frame 0: the skyline within 2x the dense floor instead
};

template <class S>
void checkTurnFrames(const SimParams& p, double float_bound, double target, int refinements,
                     const Checks& checks = {}) {
  BookSim<S, 11, 8> sim(p);
  ASSERT_TRUE(sim.beginActivePage(Side::Right));
  const int node = BookSim<S, 11, 8>::pageIndex(10, 4);
  int sampled = 0;
  for (int f = 0; f < checks.frames; ++f) {
    sim.setGrab(0, node, test::turnArc(p, std::min(1.0, f / 45.0), 0.105));
    if (f % checks.stride == 0) {
      std::vector<double> b;
      sim.assembleStepSystem(b);
      auto& ldlt = sim.solverInUse();
      const int n = ldlt.size();
      Eigen::MatrixXd a(n, n);
      std::vector<S> e(n, S(0));
      std::vector<double> col(n);
      for (int i = 0; i < n; ++i) {
        e[i] = 1;
        ldlt.multiply(e.data(), col.data());
        a.col(i) = Eigen::Map<Eigen::VectorXd>(col.data(), n);
        e[i] = 0;
      }
      ASSERT_TRUE(ldlt.factor());
      EXPECT_EQ(ldlt.stats().negative_pivots, n - ldlt.numPrimal()) << "frame " << f;
      std::vector<S> x(b.begin(), b.end());
      ldlt.solve(x.data(), target, refinements);
      const Eigen::Map<const Eigen::VectorXd> bv(b.data(), n);
      Eigen::VectorXd xs(n);
      for (int i = 0; i < n; ++i) xs[i] = double(x[i]);
      const double res = (a * xs - bv).norm() / bv.norm();
      if (!checks.reference) {  // the skyline's residual alone (no dense solve: its cost)
        EXPECT_LE(res, float_bound) << "frame " << f;
        std::printf("frame %2d n %d residual %.2e\n", f, n, res);
        ++sampled;
        const StepInfo info = sim.step();
        ASSERT_TRUE(info.finite) << "frame " << f;
        continue;
      }
      // Dense reference in double (one refinement step): its residual is the floor any solver
      // can reach here. On frame 0 the page is flat and the DOG rows around a vertex are
      // dependent, so the matrix is singular up to round-off and the floor is how consistent the
      // float-evaluated right-hand side is: 3e-13 on x86-64, 2.5e-9 in the NEON armhf build
      // (refinement leaves that unchanged: the system is inconsistent, not badly solved).
      // Frame 0 takes the rank-revealing full-pivoting LU; the others are regular and partial
      // pivoting (blocked, several times faster under emulation) is the standard reference.
      auto denseSolve = [&](const auto& lu) {
        Eigen::VectorXd y = lu.solve(bv);
        y += lu.solve(bv - a * y);
        return y;
      };
      const Eigen::VectorXd xd = f == 0 ? denseSolve(Eigen::FullPivLU<Eigen::MatrixXd>(a))
                                        : denseSolve(Eigen::PartialPivLU<Eigen::MatrixXd>(a));
      const double res_dense = (a * xd - bv).norm() / bv.norm();
      // On the singular frame 0 no solver gets below the dense floor: there the skyline is held
      // to twice that floor (the books other than the reference paperback).
      const double bound =
          f == 0 && checks.frame0_relative ? std::max(float_bound, 2 * res_dense) : float_bound;
      EXPECT_LE(res, bound) << "frame " << f;
      EXPECT_LE(res_dense, f == 0 ? checks.frame0_dense : 1e-9) << "frame " << f;
      // The primal step itself: the KKT matrix is nearly singular where DOG rows are nearly
      // dependent (a flat page), so the residual above is the sharp test; this one only catches
      // a grossly wrong step.
      const int np = ldlt.numPrimal();
      const double dx = (xs.head(np) - xd.head(np)).norm() / std::max(1e-30, xd.head(np).norm());
      EXPECT_LE(dx, 0.1) << "frame " << f;
      std::printf("frame %2d n %d residual %.2e (dense %.2e) primal difference %.2e\n", f, n, res,
                  res_dense, dx);
      ++sampled;
    }
    const StepInfo info = sim.step();
    ASSERT_TRUE(info.finite) << "frame " << f;
  }
  EXPECT_EQ(sampled, (checks.frames - 1) / checks.stride + 1);
}

// Float with the refinement settings of the step itself.
TEST(KktDense, FloatSkylineMatchesDenseDoubleOnTurnFrames) {
  checkTurnFrames<float>(test::sampleBook(), 1e-4, 1e-6, 2);
}
TEST(KktDense, DoubleSkylineMatchesDenseDoubleOnTurnFrames) {
  checkTurnFrames<double>(test::sampleBook(), 1e-7, 1e-12, 4);
}

// Books over the book file's range of leaves: a 1-leaf book's binding edge is 0.1 mm wide, a
// 5000-leaf one's 0.48 m; between them the bundled sample book (24 leaves) as folio reads it.
struct Book {
  const char* name;
  SimParams (*params)();
};
void PrintTo(const Book& b, std::ostream* os) { *os << b.name; }

class KktDenseBooks : public ::testing::TestWithParam<Book> {};

// Frames 0, 20 and 40 (each sampled frame costs 620 matrix-vector products to read the matrix
// out, and in double a dense LU). Frame 0's dense floor is the right-hand side's consistency (see above):
// 1.7e-8 on the sample book, whose presettle leaves its block rows 1.6e-7 off.
constexpr Checks kBookChecks{20, 41, true, 1e-7, true};

TEST_P(KktDenseBooks, FloatSkyline) {
  Checks c = kBookChecks;
  c.reference = false;
  checkTurnFrames<float>(GetParam().params(), 1e-4, 1e-6, 2, c);
}
TEST_P(KktDenseBooks, DoubleSkylineMatchesDenseDouble) {
  checkTurnFrames<double>(GetParam().params(), 1e-9, 1e-12, 4, kBookChecks);
}

INSTANTIATE_TEST_SUITE_P(
    Leaves, KktDenseBooks,
    ::testing::Values(Book{"Leaves1", [] { return test::paperbackWithLeaves(1); }},
                      Book{"SampleBook24", [] { return test::sampleBookFile(); }},
                      Book{"Leaves5000", [] { return test::paperbackWithLeaves(5000); }}),
    [](const ::testing::TestParamInfo<Book>& param_info) { return std::string(param_info.param.name); });

}  // namespace
}  // namespace folio::sim
