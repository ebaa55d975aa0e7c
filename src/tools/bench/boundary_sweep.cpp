// The stability boundary sweep: see boundary_sweep.h.
#include "tools/bench/boundary_sweep.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "input/gesture_driver.h"
#include "reader/turn_lifecycle.h"
#include "sim/simulation_probe.h"

namespace folio::bench {
namespace {

BoundaryRow boundaryRun(const sim::SimParams& p, const std::vector<input::TouchEvent>& events,
                        float aspect) {
  BoundaryRow row;
  auto sim = sim::createSimulationProbe(p);
  const auto camera = input::GestureDriver::flatSpreadCamera(*sim, aspect);
  input::GestureDriver driver(*sim, camera);
  const int leaves = sim->leftLeaves() + sim->rightLeaves();
  const double last_s = events.empty() ? 0 : events.back().t_ms * 1e-3;
  const long max_steps = long(std::ceil((last_s + 8.0) / p.dt));
  std::size_t next = 0;
  int page_steps = 0;
  reader::TurnLifecycle turns;
  for (long k = 0; k < max_steps; ++k) {
    const double t_ms = double(k) * p.dt * 1e3;
    while (next < events.size() && events[next].t_ms <= t_ms) driver.apply(events[next++]);
    driver.follow();
    const auto info = turns.step(*sim);
    if (!info.finite) ++row.nonfinite;
    page_steps = sim->hasActivePage() ? page_steps + 1 : 0;
    if (page_steps > 3) row.residual_max = std::max(row.residual_max, info.constraint_residual);
    const auto m = sim->metrics();
    if (m.has_page) row.stretch_max = std::max(row.stretch_max, m.stretch_max);
    if (next >= events.size() && info.at_rest && !sim->hasActivePage()) {
      row.rest_s = double(k) * p.dt - last_s;
      break;
    }
  }
  const bool kept = sim->leftLeaves() + sim->rightLeaves() == leaves;
  row.stable = row.nonfinite == 0 && row.residual_max < 0.2 && row.stretch_max < 0.5 && row.rest_s >= 0 && kept;
  return row;
}

}  // namespace

std::vector<BoundaryRow> boundarySweep(const book::SceneSpec& base,
                                       const std::vector<input::TouchEvent>& turn, float aspect,
                                       bool tiny) {
  using book::Precision;
  std::vector<BoundaryRow> rows;
  for (Precision prec : {Precision::Float, Precision::Double}) {
    book::SceneSpec spec = base;
    spec.sim.precision = prec;
    const sim::SimParams p0 = sim::deriveParams(spec);
    const char* pn = prec == Precision::Float ? "float" : "double";
    const std::vector<double> dts = tiny ? std::vector<double>{1.0 / 60, 1.0 / 15}
                                         : std::vector<double>{1.0 / 60, 1.0 / 30, 1.0 / 20, 1.0 / 15,
                                                               1.0 / 10, 1.0 / 6};
    for (double dt : dts) {
      sim::SimParams p = p0;
      p.dt = dt;
      BoundaryRow r = boundaryRun(p, turn, aspect);
      r.precision = pn, r.knob = "dt (s)", r.value = dt;
      rows.push_back(r);
      std::fprintf(stderr, "  boundary %s dt 1/%.0f: %s\n", pn, 1 / dt, r.stable ? "stable" : "UNSTABLE");
    }
    const std::vector<double> ks = tiny ? std::vector<double>{1, 1e3} : std::vector<double>{1, 10, 1e2, 1e3, 1e4, 1e5, 1e6};
    for (double k : ks) {
      sim::SimParams p = p0;
      p.bend3d *= k, p.bend2d *= k, p.glue *= k, p.iso3d *= k, p.pos *= k;
      BoundaryRow r = boundaryRun(p, turn, aspect);
      r.precision = pn, r.knob = "all weights x", r.value = k;
      rows.push_back(r);
      std::fprintf(stderr, "  boundary %s weights x%g: %s\n", pn, k, r.stable ? "stable" : "UNSTABLE");
    }
    const std::vector<double> ms_ = tiny ? std::vector<double>{1} : std::vector<double>{1, 0.1, 0.01, 1e-3};
    for (double m : ms_) {
      sim::SimParams p = p0;
      p.areal_density *= m;
      BoundaryRow r = boundaryRun(p, turn, aspect);
      r.precision = pn, r.knob = "paper mass x", r.value = m;
      rows.push_back(r);
      std::fprintf(stderr, "  boundary %s mass x%g: %s\n", pn, m, r.stable ? "stable" : "UNSTABLE");
    }
  }
  return rows;
}

}  // namespace folio::bench
