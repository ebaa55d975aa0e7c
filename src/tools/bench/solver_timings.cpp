// Solver timings on captured systems: see solver_timings.h.
#include "tools/bench/solver_timings.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "tools/tool_main.h"

namespace folio::bench {
namespace {

double median(const std::vector<double>& v) { return tools::percentile(v, 0.5); }

// An outside solver that records systems while it solves them.
class Capture final : public sim::KktSolver {
 public:
  Capture(int every, int limit) : every_(every), limit_(limit), timer_(SolverKind::Skyline) {}
  bool solve(int, int n, int num_primal, const std::vector<solver::KktEntry>& lower,
             std::vector<double>& rhs, double& tf, double& ts, double& res) override {
    KktSystem sys{n, num_primal, lower, rhs};
    if (count_++ % every_ == 0 && int(systems.size()) < limit_) systems.push_back(sys);
    const bool ok = timer_.run(sys, tf, ts, res);
    rhs = timer_.solution();
    return ok;
  }
  std::vector<KktSystem> systems;

 private:
  int every_, limit_, count_ = 0;
  SolverTimer timer_;
};

}  // namespace

std::vector<KktSystem> captureSystems(const Bench& b, const Config& c, int every, int limit) {
  Capture capture(every, limit);
  auto sim = sim::createSimulationProbe(sceneFor(b.scene_text, b.scene_source, c));
  sim->setKktSolver(&capture);
  input::GestureDriver driver(*sim, input::GestureDriver::flatSpreadCamera(*sim, b.aspect));
  std::size_t next = 0;
  reader::TurnLifecycle turns;
  for (int f = 0; f < b.frames; ++f) {
    while (next < b.events.size() && b.events[next].t_ms <= f * kFrame * 1e3) driver.apply(b.events[next++]);
    driver.follow();
    turns.step(*sim);
  }
  return std::move(capture.systems);
}

std::vector<SolverRow> timeSolvers(const std::vector<KktSystem>& systems, int reps, int dense_max_n) {
  struct Entry {
    std::unique_ptr<SolverTimer> timer;
    std::vector<double> f, s, t, rate, work;
    double res_max = 0;
    int failures = 0;
    bool dense = false;
  };
  std::vector<Entry> e;
  auto add = [&](SolverKind k, bool dbl = false) {
    Entry x;
    x.timer = std::make_unique<SolverTimer>(k, dbl);
    x.dense = k == SolverKind::DenseLdlt;
    e.push_back(std::move(x));
  };
  add(SolverKind::Skyline);
  add(SolverKind::Skyline, true);
  add(SolverKind::SparseLu);
  add(SolverKind::SimplicialLdltFloat);
  add(SolverKind::SimplicialLdltDouble);
  add(SolverKind::DenseLdlt);
  add(SolverKind::SupernodalFloat);
  add(SolverKind::SupernodalAmdDouble);
  add(SolverKind::SupernodalAmdFloat);
  double tf, ts, res;
  for (auto& x : e)  // analysis (first call per pattern) is not timed
    for (const auto& sys : systems)
      if (!x.dense || sys.n <= dense_max_n) x.timer->run(sys, tf, ts, res);
  for (int rep = 0; rep < reps; ++rep)
    for (const auto& sys : systems)
      for (std::size_t k = 0; k < e.size(); ++k) {
        Entry& x = e[(k + std::size_t(rep)) % e.size()];  // rotate who goes first
        if (x.dense && (sys.n > dense_max_n || rep >= 3)) continue;
        const bool ok = x.timer->run(sys, tf, ts, res);
        if (!ok) ++x.failures;
        x.f.push_back(tf * 1e3);
        x.s.push_back(ts * 1e3);
        x.t.push_back((tf + ts) * 1e3);
        x.res_max = std::max(x.res_max, std::isfinite(res) ? res : 1.0);
        if (x.timer->lastFactorFlops() > 0 && tf > 0) {
          x.rate.push_back(x.timer->lastFactorFlops() / tf * 1e-9);
          x.work.push_back(x.timer->lastFactorFlops() * 1e-6);
        }
      }
  std::vector<SolverRow> rows;
  for (auto& x : e) {
    SolverRow r;
    r.name = x.timer->name();
    r.factor_ms = median(x.f);
    r.solve_ms = median(x.s);
    r.total_ms = median(x.t);
    r.residual_max = x.res_max;
    r.gflops = x.rate.empty() ? 0.0 : median(x.rate);
    r.mflop = x.work.empty() ? 0.0 : median(x.work);
    r.systems = int(x.t.size());
    r.failures = x.failures;
    rows.push_back(r);
  }
  return rows;
}

}  // namespace folio::bench
