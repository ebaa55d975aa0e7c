#pragma once
// The solvers on the same KKT systems: systems captured from the default configuration's replay,
// then every solver of kkt_solvers.h timed on all of them, interleaved.
#include <string>
#include <vector>

#include "tools/bench/interleaved_run.h"
#include "tools/bench/kkt_solvers.h"

namespace folio::bench {

// Replays the sequence on configuration c and records every `every`-th KKT system (up to `limit`),
// solving each with the skyline in float, the kernel the simulation uses itself.
std::vector<KktSystem> captureSystems(const Bench& b, const Config& c, int every, int limit);

struct SolverRow {
  std::string name;
  double factor_ms = 0, solve_ms = 0, total_ms = 0, residual_max = 0, gflops = 0, mflop = 0;
  int systems = 0, failures = 0;
};

// Each solver `reps` times on every system (the dense one on systems up to dense_max_n and at
// most 3 times), who goes first rotating; medians per solver. The skyline (float, double) first.
std::vector<SolverRow> timeSolvers(const std::vector<KktSystem>& systems, int reps, int dense_max_n);

}  // namespace folio::bench
