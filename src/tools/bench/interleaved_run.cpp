// The interleaved replay: see interleaved_run.h. Allocations are counted by the tests' counter
// (tests/support/alloc_counter, linked into folio-bench with the malloc wrap: src/CMakeLists.txt).
#include "tools/bench/interleaved_run.h"

#include <algorithm>
#include <cstdio>

#include "support/alloc_counter.h"

namespace folio::bench {
namespace {

using Clock = std::chrono::steady_clock;

double ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

Eigen::Vector3d pageAt(const sim::Simulation& sim, double u, double v) {
  const int qx = sim.gridX(), qy = sim.gridY();
  const double x = u * qx, y = v * qy;
  const int i = std::min(int(x), qx - 1), j = std::min(int(y), qy - 1);
  const double fx = x - i, fy = y - j;
  return (1 - fx) * (1 - fy) * sim.pageNode(i, j) + fx * (1 - fy) * sim.pageNode(i + 1, j) +
         (1 - fx) * fy * sim.pageNode(i, j + 1) + fx * fy * sim.pageNode(i + 1, j + 1);
}

FrameSample sample(const sim::Simulation& sim) {
  FrameSample s;
  s.valid = true;
  s.page = sim.hasActivePage();
  s.left = sim.leftLeaves();
  if (s.page)
    for (int a = 0; a < kSampleU; ++a)
      for (int b = 0; b < kSampleV; ++b)
        s.p[std::size_t(a * kSampleV + b)] =
            pageAt(sim, double(a) / (kSampleU - 1), double(b) / (kSampleV - 1));
  return s;
}

double pageDistanceRmsMm(const sim::Simulation& a, const sim::Simulation& b) {
  double sum = 0;
  int n = 0;
  for (int i = 0; i <= a.gridX(); ++i)
    for (int j = 0; j <= a.gridY(); ++j) {
      sum += (a.pageNode(i, j) - b.pageNode(i, j)).squaredNorm();
      ++n;
    }
  return std::sqrt(sum / n) * 1e3;
}

}  // namespace

void setUp(Run& r, const Bench& b) {
  const auto spec = sceneFor(b.scene_text, b.scene_source, r.c);
  r.sim = sim::createSimulationProbe(spec);
  if (r.c.solver != SolverKind::Skyline) {
    r.outside = makeKktSolver(r.c.solver);
    r.sim->setKktSolver(r.outside.get());
  }
  if (!r.c.reference && b.step_error_every > 0) {
    Config pc = r.c;
    pc.precision = book::Precision::Double, pc.newton = kProbeIterations;
    pc.solver = SolverKind::Skyline;
    r.probe = sim::createSimulationProbe(sceneFor(b.scene_text, b.scene_source, pc));
  }
  const auto camera = input::GestureDriver::flatSpreadCamera(*r.sim, b.aspect);
  r.driver = std::make_unique<input::GestureDriver>(*r.sim, camera);
  r.samples.assign(std::size_t(b.frames), FrameSample{});
  for (auto* v : {&r.step_ms, &r.assembly, &r.factor, &r.solve, &r.line_search, &r.collisions,
                  &r.rest_ms, &r.nopage_ms, &r.kkt_res})
    v->reserve(std::size_t(b.frames) * 8);
  r.left_before = r.sim->leftLeaves();
}

void advance(Run& r, const Bench& b, int f) {
  if (r.c.max_frames > 0 && f >= r.c.max_frames) return;
  const double end = double(f + 1) * kFrame / r.c.dt;  // in steps
  const long target = long(std::floor(end + 1e-6));
  while (r.steps < target) {
    const double t_ms = double(r.steps) * r.c.dt * 1e3;
    const long a0 = test::allocationCount();
    while (r.next_event < b.events.size() && b.events[r.next_event].t_ms <= t_ms)
      r.driver->apply(b.events[r.next_event++]);
    r.driver->follow();
    // Probes are costly on fine grids: fewer of them there.
    const long every = long(b.step_error_every) * (r.c.qx >= 22 ? 10 : r.c.qx >= 16 ? 4 : 1);
    const bool probe_now = r.probe && b.step_error_every > 0 && r.steps % every == 0;
    long not_the_frame = 0;  // the probe's state copy is not part of the frame
    if (probe_now) {
      const long s0 = test::allocationCount();
      r.sim->saveState(r.state);
      not_the_frame = test::allocationCount() - s0;
    }
    const auto t0 = Clock::now();
    const sim::StepInfo info = r.turns.step(*r.sim);
    const double t = ms(t0, Clock::now());
    const long allocs = test::allocationCount() - a0 - not_the_frame;
    ++r.steps;
    if (info.solved) {
      r.step_ms.push_back(t);
      r.assembly.push_back(info.t_assembly * 1e3);
      r.factor.push_back(info.t_factor * 1e3);
      r.solve.push_back(info.t_solve * 1e3);
      r.line_search.push_back(info.t_line_search * 1e3);
      r.collisions.push_back(info.t_collisions * 1e3);
      r.kkt_res.push_back(info.kkt_residual);
      if (!r.sim->hasActivePage()) r.nopage_ms.push_back(t);
      ++r.alloc_steps;
      r.allocations += allocs;
    } else {
      r.rest_ms.push_back(t);
    }
    if (!info.finite) ++r.nonfinite;
    r.corrections += info.inertia_corrections;
    r.cres_max = std::max(r.cres_max, info.constraint_residual);
    const sim::FrameMetrics m = r.sim->metrics();
    if (m.has_page) {
      ++r.page_frames;
      r.stretch_max_sum += m.stretch_max;
      r.stretch_rms_sum += m.stretch_rms;
      r.dog_max = std::max(r.dog_max, m.dog_residual);
      r.pen_max = std::max(r.pen_max, m.penetration);
    }
    if (probe_now && info.solved && r.sim->hasActivePage()) {
      r.probe->loadState(r.state);
      r.probe->step();
      r.step_err_mm.push_back(pageDistanceRmsMm(*r.sim, *r.probe));
    }
  }
  if (std::abs(end - double(target)) < 1e-6) r.samples[std::size_t(f)] = sample(*r.sim);
}

void runInterleaved(std::vector<Run>& runs, const Bench& b, Clock::time_point start) {
  for (int f = 0; f < b.frames; ++f) {
    for (std::size_t k = 0; k < runs.size(); ++k) advance(runs[(k + std::size_t(f)) % runs.size()], b, f);
    if ((f + 1) % 75 == 0 || f + 1 == b.frames)
      std::fprintf(stderr, "  frame %d/%d, %.0f s\n", f + 1, b.frames,
                   std::chrono::duration<double>(Clock::now() - start).count());
  }
}

void compareWithReference(Run& r, const Run& ref) {
  double sum = 0, mx = 0;
  long n = 0;
  for (std::size_t f = 0; f < r.samples.size(); ++f) {
    const FrameSample &a = r.samples[f], &b = ref.samples[f];
    if (!a.valid || !b.valid) continue;
    if (a.page != b.page || a.left != b.left) {
      ++r.traj_mismatch;
      continue;
    }
    if (!a.page) continue;
    for (int k = 0; k < kSamples; ++k) {
      const double d = (a.p[std::size_t(k)] - b.p[std::size_t(k)]).norm() * 1e3;
      sum += d * d;
      mx = std::max(mx, d);
    }
    ++n;
  }
  r.traj_frames = n;
  r.traj_rms_mm = n ? std::sqrt(sum / double(n * kSamples)) : std::nan("");
  r.traj_max_mm = n ? mx : std::nan("");
}

}  // namespace folio::bench
