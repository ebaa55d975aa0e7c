// The per-step calls allocate nothing once analyze() has run.
#include <gtest/gtest.h>

#include <vector>

#include "solver/skyline_ldlt.h"
#include "solver/supernodal_ldlt.h"
#include "support/alloc_counter.h"
#include "unit/solver/kkt_systems.h"

namespace folio::solver {
namespace {

template <class Solver>
void expectNoAllocation() {
  using Scalar = typename Solver::scalar_type;
  const test::GridKkt g = test::gridKkt();
  const test::KktSystem& s = g.system;
  const int n = s.pattern.n;
  Solver solver;
  solver.analyze(s.pattern);
  std::vector<Scalar> b(n), x(n);
  std::vector<double> y(n);
  for (int i = 0; i < n; ++i) b[i] = static_cast<Scalar>(1.0 + (i % 7));
  // Shift the Hessian on every other call so the inertia-correction path runs too.
  std::vector<test::Entry> negated = s.entries;
  for (auto& e : negated)
    if (e.i == e.j && e.i < s.pattern.num_primal && e.i % 3 == 0) e.v = -3.0 * e.v;

  ASSERT_GT(folio::test::allocationCount(), 0) << "the counting operator new is not linked in";
  const long before = folio::test::allocationCount();
  // Ten calls reach every path (an allocation would show on the first); 100 cost 26 s under
  // qemu-aarch64 for the double skyline alone.
  constexpr int kCalls = 10;
  int failures = 0, corrected = 0;
  for (int it = 0; it < kCalls; ++it) {
    solver.setZero();
    for (const auto& e : (it % 2 ? negated : s.entries))
      solver.add(e.i, e.j, static_cast<Scalar>(e.v));
    if (!solver.factor()) ++failures;
    corrected += solver.stats().inertia_corrections > 0;
    x = b;  // same size: no allocation
    solver.solve(x.data(), 1e-10, 3);
    solver.multiply(x.data(), y.data());
  }
  const long after = folio::test::allocationCount();
  EXPECT_EQ(after - before, 0) << "allocations in setZero/add/factor/solve/multiply";
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(corrected, kCalls / 2);
}

TEST(NoAllocation, Float) { expectNoAllocation<SkylineLdlt<float>>(); }
TEST(NoAllocation, Double) { expectNoAllocation<SkylineLdlt<double>>(); }
TEST(NoAllocation, SupernodalFloat) { expectNoAllocation<SupernodalLdlt<float>>(); }
TEST(NoAllocation, SupernodalDouble) { expectNoAllocation<SupernodalLdlt<double>>(); }
TEST(NoAllocation, SupernodalAmdFloat) { expectNoAllocation<test::SupernodalAmd<float>>(); }
TEST(NoAllocation, SupernodalAmdDouble) { expectNoAllocation<test::SupernodalAmd<double>>(); }

}  // namespace
}  // namespace folio::solver
