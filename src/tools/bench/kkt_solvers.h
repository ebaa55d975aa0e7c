#pragma once
// The linear solvers folio-bench compares with the built-in skyline LDL^T, on the simulation's own
// KKT systems: Eigen's SparseLU<double> with the symbolic analysis done once (the seed's solver),
// Eigen's SimplicialLDLT (float or double, AMD ordering, analyzed once) and a dense LDL^T (Eigen's
// LDLT<MatrixXd>). They allocate; they exist for the report, never for the device path.
#include <memory>
#include <string>
#include <vector>

#include "sim/simulation_probe.h"
#include "solver/kkt_pattern.h"

namespace folio::bench {

// Supernodal*: the project's SupernodalLdlt, float with constraint rows ordered late (its default),
// and with the unconstrained AMD ordering in double (SimplicialLDLT's fill) and in float (to show
// what that ordering costs in float: shifts and residuals).
enum class SolverKind {
  Skyline,
  SparseLu,
  SimplicialLdltFloat,
  SimplicialLdltDouble,
  DenseLdlt,
  SupernodalFloat,
  SupernodalAmdDouble,
  SupernodalAmdFloat
};
const char* solverName(SolverKind kind);

// One KKT system as the simulation assembled it, with its right-hand side.
struct KktSystem {
  int n = 0, num_primal = 0;
  std::vector<solver::KktEntry> lower;  // lower triangle, original indices
  std::vector<double> rhs;
};

// ||b - A x|| / ||b|| with the unregularized A (double).
double relativeResidual(int n, const std::vector<solver::KktEntry>& lower, const double* b,
                        const double* x);

// The regularization an outside solver adds on the constraint diagonal: -eps * max|A|, so that
// dependent constraint rows (the DOG rows of a flat page) do not make A singular. The skyline adds
// its own -eps after equilibration; without one, SparseLU fails on a flat page.
double outsideRegularization(SolverKind kind);

// An outside solver for SimulationProbe::setKktSolver (kind != Skyline). Analyzes each system's
// pattern on its first call and reuses it.
std::unique_ptr<sim::KktSolver> makeKktSolver(SolverKind kind);

// Times factor and solve of one solver on captured systems. Skyline runs the project's SkylineLdlt
// in `skyline_double` ? double : float. The first call per pattern does the analysis (not timed).
class SolverTimer {
 public:
  SolverTimer(SolverKind kind, bool skyline_double = false);
  ~SolverTimer();
  // One factorization + solve of `sys`; returns false on failure. Seconds in t_factor / t_solve.
  bool run(const KktSystem& sys, double& t_factor, double& t_solve, double& residual);
  const std::vector<double>& solution() const;  // of the last run
  std::string name() const;
  // Flops of the last factorization: the skyline's blocked kernel as it runs; SimplicialLDLT's
  // count from the fill of its L (sum over columns of c (c + 1)); 0 for the others.
  double lastFactorFlops() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace folio::bench
