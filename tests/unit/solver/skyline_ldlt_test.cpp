// SkylineLdlt and SupernodalLdlt (float and double) against dense double-precision references:
// the typed tests run on every factorization; the untyped ones are the skyline's own.
#include "solver/skyline_ldlt.h"
#include "solver/supernodal_ldlt.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "unit/solver/kkt_systems.h"

namespace folio::solver {
namespace {

using test::KktSystem;

// ||b - A x|| / ||b|| with the dense double matrix.
double relativeResidual(const Eigen::MatrixXd& a, const Eigen::VectorXd& x,
                        const Eigen::VectorXd& b) {
  return (b - a * x).norm() / b.norm();
}

template <class Scalar>
struct Solved {
  bool factored = false;
  Eigen::VectorXd x;
  FactorStats stats;
};

// Factors `s` and solves A x = b; b given in double, rounded to Scalar.
template <class Solver, class Scalar = typename Solver::scalar_type>
Solved<Scalar> factorAndSolve(Solver& solver, const KktSystem& s,
                              const Eigen::VectorXd& b, double target = 1e-12, int steps = 4) {
  s.load(solver);
  Solved<Scalar> out;
  out.factored = solver.factor();
  std::vector<Scalar> rhs(b.size());
  for (int i = 0; i < b.size(); ++i) rhs[i] = static_cast<Scalar>(b[i]);
  solver.solve(rhs.data(), target, steps);
  out.x.resize(b.size());
  for (int i = 0; i < b.size(); ++i) out.x[i] = static_cast<double>(rhs[i]);
  out.stats = solver.stats();
  return out;
}

// A right-hand side in the range of A (consistent even when J is rank-deficient).
Eigen::VectorXd consistentRhs(const Eigen::MatrixXd& a, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Eigen::VectorXd x(a.cols());
  for (int i = 0; i < x.size(); ++i) x[i] = g(rng);
  return a * x;
}

bool allFinite(const Eigen::VectorXd& x) { return x.allFinite(); }

template <class Solver>
class LdltTyped : public ::testing::Test {};
using Solvers = ::testing::Types<SkylineLdlt<float>, SkylineLdlt<double>, SupernodalLdlt<float>,
                                 SupernodalLdlt<double>, test::SupernodalAmd<float>,
                                 test::SupernodalAmd<double>>;
TYPED_TEST_SUITE(LdltTyped, Solvers);

template <class Scalar>
constexpr double residualBound() {
  return sizeof(Scalar) == 4 ? 1e-4 : 1e-10;
}

// Full-rank random KKT systems: residual and the solution itself against FullPivLU (double).
TYPED_TEST(LdltTyped, FullRankMatchesDenseSolve) {
  using Solver = TypeParam;
  using Scalar = typename Solver::scalar_type;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const int np = 20 + 7 * static_cast<int>(seed), m = np / 3;
    const KktSystem s = test::randomKkt(np, m, seed, 5);
    const Eigen::MatrixXd a = s.dense();
    Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
    ASSERT_EQ(lu.rank(), a.rows()) << "seed " << seed;
    const Eigen::VectorXd b = consistentRhs(a, seed + 100);
    const Eigen::VectorXd x_ref = lu.solve(b);
    Solver solver;
    solver.analyze(s.pattern);
    const auto r = factorAndSolve(solver, s, b);
    ASSERT_TRUE(r.factored) << "seed " << seed;
    EXPECT_EQ(r.stats.negative_pivots, m);
    EXPECT_EQ(r.stats.inertia_corrections, 0);
    ASSERT_TRUE(allFinite(r.x));
    EXPECT_LE(relativeResidual(a, r.x, b), residualBound<Scalar>()) << "seed " << seed;
    EXPECT_LE(r.stats.relative_residual, residualBound<Scalar>());
    const double err = (r.x - x_ref).norm() / x_ref.norm();
    EXPECT_LE(err, sizeof(Scalar) == 4 ? 1e-3 : 1e-9) << "seed " << seed;
  }
}

// Rank-deficient J: zero rows and exact duplicate rows. The regularized factor must not break
// down, and refinement against the unregularized (singular, consistent) system must converge.
TYPED_TEST(LdltTyped, RankDeficientConstraints) {
  using Solver = TypeParam;
  using Scalar = typename Solver::scalar_type;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const int np = 30 + 5 * static_cast<int>(seed), m = np / 2;
    const KktSystem s = test::randomKkt(np, m, seed, 4, /*zero_rows=*/3, /*duplicate_rows=*/4);
    const Eigen::MatrixXd a = s.dense();
    ASSERT_LT(Eigen::FullPivLU<Eigen::MatrixXd>(a).rank(), a.rows() - 6) << "not rank-deficient";
    const Eigen::VectorXd b = consistentRhs(a, seed + 7);
    Solver solver;
    solver.analyze(s.pattern);
    const auto r = factorAndSolve(solver, s, b);
    ASSERT_TRUE(r.factored) << "seed " << seed;
    EXPECT_EQ(r.stats.negative_pivots, m);
    EXPECT_EQ(r.stats.inertia_corrections, 0);
    ASSERT_TRUE(allFinite(r.x));
    EXPECT_LE(relativeResidual(a, r.x, b), residualBound<Scalar>()) << "seed " << seed;
    // The primal part is unique even though the multipliers are not: compare it.
    const Eigen::VectorXd x_ref = a.completeOrthogonalDecomposition().solve(b);
    const double err = (r.x.head(np) - x_ref.head(np)).norm() / x_ref.head(np).norm();
    EXPECT_LE(err, sizeof(Scalar) == 4 ? 1e-3 : 1e-8) << "seed " << seed;
  }
}

// The DOG-page stand-in, flat (rank-deficient J) and rolled (generic), in both orderings.
TYPED_TEST(LdltTyped, GridKkt) {
  using Solver = TypeParam;
  using Scalar = typename Solver::scalar_type;
  for (double bend : {0.0, 3.0}) {
    const test::GridKkt g = test::gridKkt(12, 9, 15, bend);
    const KktSystem& s = g.system;
    ASSERT_EQ(s.pattern.n, 620);
    const Eigen::MatrixXd a = s.dense();
    const Eigen::VectorXd b = consistentRhs(a, 5);
    for (bool natural : {false, true}) {
      Solver solver;
      if (natural)
        solver.analyze(s.pattern, test::identity(s.pattern.n));
      else
        solver.analyze(s.pattern);
      const auto r = factorAndSolve(solver, s, b);
      ASSERT_TRUE(r.factored) << "bend " << bend << " natural " << natural;
      EXPECT_EQ(r.stats.negative_pivots, s.numConstraints());
      EXPECT_EQ(r.stats.inertia_corrections, 0);
      ASSERT_TRUE(allFinite(r.x));
      EXPECT_LE(relativeResidual(a, r.x, b), residualBound<Scalar>())
          << "bend " << bend << " natural " << natural;
      // The default call (target 1e-6, 2 steps) as the simulation uses it; the reported residual
      // is the one of the returned x (for the rounded b and the matrix as stored in Scalar: in
      // float the stored matrix differs from `a` by its rounding, ~1e-8 of the residual).
      std::vector<Scalar> rhs(b.size());
      Eigen::VectorXd b_rounded(b.size()), x(b.size());
      for (int i = 0; i < b.size(); ++i) b_rounded[i] = rhs[i] = static_cast<Scalar>(b[i]);
      solver.solve(rhs.data());
      for (int i = 0; i < b.size(); ++i) x[i] = rhs[i];
      const double reported = solver.stats().relative_residual;
      EXPECT_LE(reported, 1e-6);
      EXPECT_NEAR(reported, relativeResidual(a, x, b_rounded),
                  (sizeof(Scalar) == 4 ? 1e-2 : 1e-6) * reported + (sizeof(Scalar) == 4 ? 2e-8 : 1e-16));
      EXPECT_LE(relativeResidual(a, x, b), std::max(1e-6, residualBound<Scalar>()));
      std::printf("[ info     ] grid %s bend %.0f %s: residual %.2e after %d steps, clamped %d\n",
                  sizeof(Scalar) == 4 ? "float" : "double", bend, natural ? "natural" : "orderKkt",
                  solver.stats().relative_residual, solver.stats().refinement_steps,
                  solver.stats().clamped_pivots);
    }
  }
}

// The residual that refinement and stats().relative_residual use walks only the structural
// nonzeros (SkylineLdlt: the columns of each block with a nonzero, not its envelope): it must be
// the dense double residual of the matrix as stored (entries rounded to Scalar) at the returned x,
// to the rounding of a double sum. Dropping one structural nonzero from the walk moves it by
// that entry's term, orders of magnitude more than the 1e-6 relative (+ 1e-12) allowed here.
TYPED_TEST(LdltTyped, ResidualIsTheDenseOneOfTheStoredMatrix) {
  using Solver = TypeParam;
  using Scalar = typename Solver::scalar_type;
  std::vector<KktSystem> systems;
  for (double bend : {0.0, 3.0}) systems.push_back(test::gridKkt(12, 9, 15, bend).system);
  for (unsigned seed = 1; seed <= 4; ++seed) systems.push_back(test::randomKkt(60, 20, seed, 5));
  for (std::size_t k = 0; k < systems.size(); ++k) {
    const KktSystem& s = systems[k];
    // The values as the solver holds them: rounded to Scalar, duplicates summed in Scalar.
    Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> a_stored =
        Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>::Zero(s.pattern.n, s.pattern.n);
    for (const auto& e : s.entries) {
      a_stored(e.i, e.j) += static_cast<Scalar>(e.v);
      if (e.i != e.j) a_stored(e.j, e.i) += static_cast<Scalar>(e.v);
    }
    const Eigen::MatrixXd a = a_stored.template cast<double>();
    const Eigen::VectorXd b = consistentRhs(a, 11 + static_cast<unsigned>(k));
    Solver solver;
    solver.analyze(s.pattern);
    s.load(solver);
    ASSERT_TRUE(solver.factor()) << "system " << k;
    ASSERT_EQ(solver.stats().hessian_shift, 0.0) << "system " << k;  // residual of A itself
    for (int steps : {0, 2}) {
      std::vector<Scalar> rhs(b.size());
      Eigen::VectorXd b_rounded(b.size()), x(b.size());
      for (int i = 0; i < b.size(); ++i) b_rounded[i] = rhs[i] = static_cast<Scalar>(b[i]);
      solver.solve(rhs.data(), 0.0, steps);
      for (int i = 0; i < b.size(); ++i) x[i] = rhs[i];
      const double dense = relativeResidual(a, x, b_rounded);
      const double reported = solver.stats().relative_residual;
      EXPECT_GT(dense, 0.0);
      // (+ 1e-12: refined in double, both are roundings of a double sum, ~1e-16.)
      EXPECT_NEAR(reported, dense, 1e-6 * dense + 1e-12)
          << "system " << k << ", " << steps << " steps";
    }
  }
}

// Refactoring with new values on the same pattern; add() accumulates duplicates; multiply().
TYPED_TEST(LdltTyped, RefactorAccumulateMultiply) {
  using Solver = TypeParam;
  using Scalar = typename Solver::scalar_type;
  const KktSystem s1 = test::randomKkt(40, 15, 3, 4);
  KktSystem s2 = s1;
  for (auto& e : s2.entries) e.v *= (e.i == e.j ? 2.0 : 0.5);
  Solver solver;
  solver.analyze(s1.pattern);
  EXPECT_EQ(solver.size(), 55);
  EXPECT_EQ(solver.numPrimal(), 40);
  for (const KktSystem* s : std::vector<const KktSystem*>{&s1, &s2, &s1}) {
    // Each entry given as two halves.
    solver.setZero();
    for (const auto& e : s->entries) {
      solver.add(e.i, e.j, static_cast<Scalar>(e.v / 2));
      solver.add(e.j, e.i, static_cast<Scalar>(e.v / 2));
    }
    const Eigen::MatrixXd a = s->dense();
    std::vector<Scalar> x(55);
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u(-1, 1);
    for (auto& v : x) v = static_cast<Scalar>(u(rng));
    std::vector<double> y(55);
    solver.multiply(x.data(), y.data());
    Eigen::VectorXd xd(55);
    for (int i = 0; i < 55; ++i) xd[i] = x[i];
    const Eigen::VectorXd y_ref = a * xd;
    for (int i = 0; i < 55; ++i) EXPECT_NEAR(y[i], y_ref[i], 1e-6 * (1 + std::abs(y_ref[i])));
    const Eigen::VectorXd b = consistentRhs(a, 4);
    ASSERT_TRUE(solver.factor());
    std::vector<Scalar> rhs(55);
    for (int i = 0; i < 55; ++i) rhs[i] = static_cast<Scalar>(b[i]);
    solver.solve(rhs.data(), 1e-12, 4);
    Eigen::VectorXd xs(55);
    for (int i = 0; i < 55; ++i) xs[i] = rhs[i];
    EXPECT_LE(relativeResidual(a, xs, b), residualBound<Scalar>());
  }
}

// A factorization on the same pattern forgets the one before: setZero clears what was added, and
// the fill between the structural columns starts from zero again, not from the last L. The grid
// KKT (fill between its structural columns) factored with other values first must solve bit for
// bit as a fresh solver does.
TYPED_TEST(LdltTyped, RefactorIsAFreshFactorization) {
  using Solver = TypeParam;
  using Scalar = typename Solver::scalar_type;
  const test::GridKkt g = test::gridKkt();
  test::KktSystem other = g.system;
  for (auto& e : other.entries) e.v *= (e.i == e.j ? 3.0 : -0.7);
  Solver reused, fresh;
  reused.analyze(g.system.pattern);
  fresh.analyze(g.system.pattern);
  other.load(reused);
  ASSERT_TRUE(reused.factor());
  g.system.load(reused);
  g.system.load(fresh);
  std::vector<KktEntry> a, b;
  reused.exportLower(a);
  fresh.exportLower(b);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k].value, b[k].value) << k;
  ASSERT_TRUE(reused.factor());
  ASSERT_TRUE(fresh.factor());
  const Eigen::VectorXd rhs = consistentRhs(g.system.dense(), 5);
  std::vector<Scalar> x(rhs.size()), y(rhs.size());
  for (int i = 0; i < rhs.size(); ++i) x[i] = y[i] = static_cast<Scalar>(rhs[i]);
  reused.solve(x.data(), 0.0, 0);  // no refinement: it would hide a wrong factor
  fresh.solve(y.data(), 0.0, 0);
  for (int i = 0; i < rhs.size(); ++i) ASSERT_EQ(x[i], y[i]) << "unknown " << i;
}

// addAt(slot(i, j), v) is add(i, j, v): the same values bit for bit, in either triangle, on the
// grid-shaped KKT system; and slot() refuses what add() may not be given.
TYPED_TEST(LdltTyped, SlotsAddLikeLookups) {
  using Solver = TypeParam;
  using Scalar = typename Solver::scalar_type;
  const test::GridKkt g = test::gridKkt();
  const KktSystem& s = g.system;
  Solver by_add, by_slot;
  by_add.analyze(s.pattern);
  by_slot.analyze(s.pattern);
  std::vector<std::int32_t> slots;
  for (const auto& e : s.entries) {
    EXPECT_EQ(by_slot.slot(e.i, e.j), by_slot.slot(e.j, e.i));
    slots.push_back(by_slot.slot(e.i, e.j));
  }
  by_add.setZero();
  by_slot.setZero();
  for (std::size_t k = 0; k < s.entries.size(); ++k) {
    by_add.add(s.entries[k].i, s.entries[k].j, static_cast<Scalar>(s.entries[k].v));
    by_slot.addAt(slots[k], static_cast<Scalar>(s.entries[k].v));
  }
  std::vector<KktEntry> a, b;
  by_add.exportLower(a);
  by_slot.exportLower(b);
  ASSERT_EQ(a.size(), b.size());
  int nonzero = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].row, b[k].row);
    EXPECT_EQ(a[k].col, b[k].col);
    EXPECT_EQ(a[k].value, b[k].value) << "(" << a[k].row << ", " << a[k].col << ")";
    nonzero += a[k].value != 0.0;
  }
  EXPECT_GT(nonzero, s.pattern.n);
  EXPECT_THROW(static_cast<void>(by_slot.slot(-1, 0)), std::invalid_argument);
  EXPECT_THROW(static_cast<void>(by_slot.slot(0, s.pattern.n)), std::invalid_argument);
}

TEST(SkylineLdlt, SlotOutsideThePatternThrows) {
  KktPattern p;  // 0-1 coupled, 2 alone: (2, 0) and (2, 1) are stored (one block of 8 rows), not in the pattern
  p.n = 3;
  p.num_primal = 3;
  p.entries = {{0, 1}};
  SkylineLdlt<float> solver;
  solver.analyze(p, test::identity(3));
  EXPECT_GE(solver.slot(1, 0), 0);
  EXPECT_GE(solver.slot(2, 2), 0);
  EXPECT_THROW(static_cast<void>(solver.slot(2, 0)), std::invalid_argument);
  EXPECT_THROW(static_cast<void>(solver.slot(1, 2)), std::invalid_argument);
}

// A badly scaled system (rows differing by 1e6): equilibration keeps the float solve accurate.
TYPED_TEST(LdltTyped, BadlyScaled) {
  using Solver = TypeParam;
  using Scalar = typename Solver::scalar_type;
  KktSystem s = test::randomKkt(60, 20, 11, 4);
  std::vector<double> d(80);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> e(-3, 3);
  for (auto& v : d) v = std::pow(10.0, e(rng));
  for (auto& en : s.entries) en.v *= d[en.i] * d[en.j];
  const Eigen::MatrixXd a = s.dense();
  const Eigen::VectorXd b = consistentRhs(a, 3);
  Solver solver;
  solver.analyze(s.pattern);
  const auto r = factorAndSolve(solver, s, b);
  ASSERT_TRUE(r.factored);
  EXPECT_EQ(r.stats.inertia_corrections, 0);
  EXPECT_LE(relativeResidual(a, r.x, b), residualBound<Scalar>());
}

// Inertia correction: H with negative eigenvalues that the constraints do not cure.
TYPED_TEST(LdltTyped, InertiaCorrection) {
  using Solver = TypeParam;
  using Scalar = typename Solver::scalar_type;
  KktSystem s = test::randomKkt(50, 6, 21, 4);
  const int np = 50, m = 6;
  for (auto& e : s.entries)
    if (e.i == e.j && e.i < np && e.i % 5 == 0) e.v = -e.v;  // 10 negative diagonal entries
  const Eigen::MatrixXd a = s.dense();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(a);
  const int negative = static_cast<int>((eig.eigenvalues().array() < 0).count());
  ASSERT_GT(negative, m) << "the test matrix should have the wrong inertia";

  // rhs = [-g; 0]
  std::mt19937 rng(5);
  std::normal_distribution<double> gauss;
  Eigen::VectorXd g(np), b = Eigen::VectorXd::Zero(np + m);
  for (int i = 0; i < np; ++i) b[i] = -(g[i] = gauss(rng));

  Solver solver;
  solver.analyze(s.pattern);
  const auto r = factorAndSolve(solver, s, b, 1e-10, 3);
  ASSERT_TRUE(r.factored);
  EXPECT_GT(r.stats.inertia_corrections, 0);
  EXPECT_GT(r.stats.hessian_shift, 0.0);
  EXPECT_EQ(r.stats.negative_pivots, m);
  ASSERT_TRUE(allFinite(r.x));
  const Eigen::VectorXd d = r.x.head(np);
  EXPECT_LT(d.dot(g), 0.0) << "not a descent direction";
  // J d = 0 (up to the regularization): the step stays on the linearized constraints.
  const Eigen::MatrixXd j = a.bottomLeftCorner(m, np);
  EXPECT_LE((j * d).norm(), 1e-3 * d.norm());
  std::printf("[ info     ] %s: %d corrections, shift %.1e, d.g %.3e, residual %.1e\n",
              sizeof(Scalar) == 4 ? "float" : "double", r.stats.inertia_corrections,
              r.stats.hessian_shift, d.dot(g), r.stats.relative_residual);

  // The next factorization starts near the last shift (fewer attempts).
  const auto r2 = factorAndSolve(solver, s, b, 1e-10, 3);
  ASSERT_TRUE(r2.factored);
  EXPECT_LE(r2.stats.inertia_corrections, 2);
  EXPECT_EQ(r2.stats.negative_pivots, m);
}

// An indefinite H whose KKT inertia is right (the reduced Hessian is positive definite): the
// count of negative pivots is what matters, so no shift is applied.
TYPED_TEST(LdltTyped, IndefiniteHessianWithCorrectInertia) {
  using Solver = TypeParam;
  using Scalar = typename Solver::scalar_type;
  KktSystem s;
  s.pattern.n = 3;
  s.pattern.num_primal = 2;
  s.add(0, 0, -1.0);
  s.add(1, 1, 1.0);
  s.add(2, 0, 1.0);
  Solver solver;
  solver.analyze(s.pattern);
  const Eigen::VectorXd b = Eigen::Vector3d(1.0, 2.0, 3.0);
  const auto r = factorAndSolve(solver, s, b);
  ASSERT_TRUE(r.factored);
  EXPECT_EQ(r.stats.inertia_corrections, 0);
  EXPECT_EQ(r.stats.negative_pivots, 1);
  EXPECT_LE(relativeResidual(s.dense(), r.x, b), residualBound<Scalar>());
}

// A singular Hessian block (massless unknowns with no other term) gets a shift, never a NaN.
TYPED_TEST(LdltTyped, SingularHessianShifted) {
  using Solver = TypeParam;
  KktSystem s = test::randomKkt(20, 4, 8, 3);
  s.pattern.num_primal = 22;  // two more primal unknowns that nothing touches...
  s.pattern.n = 26;
  for (auto& e : s.entries) {  // ...placed before the constraint rows
    if (e.i >= 20) e.i += 2;
    if (e.j >= 20) e.j += 2;
  }
  s.pattern.entries.clear();
  for (const auto& e : s.entries) s.pattern.entries.emplace_back(e.i, e.j);
  Solver solver;
  solver.analyze(s.pattern);
  Eigen::VectorXd b = Eigen::VectorXd::Ones(26);
  b[20] = b[21] = 0.0;
  const auto r = factorAndSolve(solver, s, b);
  ASSERT_TRUE(r.factored);
  EXPECT_GT(r.stats.inertia_corrections, 0);
  ASSERT_TRUE(allFinite(r.x));
}

// Non-finite input: factor() fails and solve() returns zeros, not NaN.
TYPED_TEST(LdltTyped, NonFiniteInputFails) {
  using Solver = TypeParam;
  using Scalar = typename Solver::scalar_type;
  const KktSystem s = test::randomKkt(20, 5, 4, 3);
  Solver solver;
  solver.analyze(s.pattern);
  s.load(solver);
  solver.add(3, 3, std::numeric_limits<Scalar>::quiet_NaN());
  EXPECT_FALSE(solver.factor());
  EXPECT_FALSE(solver.stats().factored);
  std::vector<Scalar> b(25, Scalar(1));
  solver.solve(b.data());
  for (Scalar v : b) EXPECT_EQ(v, Scalar(0));
  EXPECT_EQ(solver.stats().relative_residual, 1.0);
  // And it recovers with good values.
  s.load(solver);
  EXPECT_TRUE(solver.factor());
}

// An indefinite system whose inertia no shift up to max_shift can fix is reported as a failure.
TYPED_TEST(LdltTyped, HopelessShiftFails) {
  using Solver = TypeParam;
  KktSystem s = test::randomKkt(10, 2, 4, 3);
  for (auto& e : s.entries)
    if (e.i == e.j && e.i < 10) e.v = -1e3;
  Solver solver;
  solver.max_shift = 1e-2;
  solver.analyze(s.pattern);
  s.load(solver);
  EXPECT_FALSE(solver.factor());
  EXPECT_GT(solver.stats().inertia_corrections, 0);
  solver.max_shift = 1e3;
  EXPECT_TRUE(solver.factor());
  EXPECT_EQ(solver.stats().negative_pivots, 2);
}

TEST(SkylineLdlt, AnalyzeRejectsBadInput) {
  KktPattern p;
  p.n = 3;
  p.num_primal = 2;
  p.entries = {{0, 1}, {2, 0}};
  SkylineLdlt<float> solver;
  EXPECT_THROW(solver.analyze(p, {0, 0, 1}), std::invalid_argument);
  EXPECT_THROW(solver.analyze(p, {0, 1}), std::invalid_argument);
  p.entries.emplace_back(3, 0);
  EXPECT_THROW(solver.analyze(p), std::invalid_argument);
}

// The profile flop count is the one of the textbook envelope recurrence (checked on a tiny case);
// storage is padded to blocks of 8 rows.
TEST(SkylineLdlt, FlopCountAndEnvelope) {
  KktPattern p;  // arrow: row 3 touches everything
  p.n = 4;
  p.num_primal = 3;
  p.entries = {{3, 0}, {3, 1}, {3, 2}};
  SkylineLdlt<double> solver;
  solver.analyze(p, test::identity(4));
  EXPECT_EQ(solver.bandwidth(), 3);
  EXPECT_EQ(solver.envelopeSize(), 8 * 8);  // one block of 8 rows from column 0
  // Row 3: columns 0,1,2 with dot lengths 0,0,0 (rows 0..2 hold only their diagonal):
  // 3 divisions, pivot 2*3+1; rows 0..2: 1 each.
  EXPECT_DOUBLE_EQ(solver.profileFlops(), 3.0 + 3.0 + 7.0);
  EXPECT_GT(solver.factorFlops(), 0.0);
}

}  // namespace
}  // namespace folio::solver
