#pragma once
// What folio-bench writes into its output directory: configs.csv, boundary.csv, scene_costs.csv,
// solvers.csv, error-vs-time.svg and bench.md (definitions, tables, ratios), from the figures of
// one run. scripts/report.sh and tests/integration/bench_smoke.sh parse these: keep the columns.
#include <cstddef>
#include <string>
#include <vector>

#include "tools/bench/boundary_sweep.h"
#include "tools/bench/fma_peak.h"
#include "tools/bench/interleaved_run.h"
#include "tools/bench/solver_timings.h"

namespace folio::bench {

// The solver timings and what they were measured on.
struct SolverReport {
  std::vector<SolverRow> rows;
  std::size_t systems = 0;  // captured systems
  int n = 0;                // size of the first (with the page)
  int reps = 0;             // timings per system
  FmaPeak peak_before, peak_after;
};

void writeSolversCsv(const std::string& dir, const SolverReport& s);
// bench.md of --solvers-only: the solver table and its ratios. Returns false when it cannot write.
bool writeSolversOnlyMd(const std::string& dir, const SolverReport& s);
// Everything else, from the interleaved runs (the default first, one of them the reference), the
// solver timings and the boundary sweep. Throws std::runtime_error when a file cannot be written.
void writeReport(const std::string& dir, const std::vector<Run>& runs, const Bench& b,
                 const SolverReport& s, const std::vector<BoundaryRow>& boundary);

}  // namespace folio::bench
