// folio-bench: what each millisecond of the simulation buys. Replays the recorded benchmark
// sequence (tests/data/bench.gesture) on a grid of configurations, all in one process and
// interleaved frame by frame (so ratios hold on a noisy machine), and writes report/ tables, CSV
// and the error-against-time plot. scripts/report.sh adds what needs other programs (callgrind,
// the stability suite, binary sizes) and assembles report/report.md. Definitions of every figure
// are in the "Definitions" section this program writes.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "book/book_file.h"
#include "core/error.h"
#include "input/gesture_driver.h"
#include "input/gesture_script.h"
#include "reader/turn_lifecycle.h"
#include "sim/simulation_probe.h"
#include "tools/bench/fma_peak.h"
#include "tools/bench/kkt_solvers.h"
#include "tools/bench/svg_plot.h"
#include "tools/tool_main.h"

// ---------------------------------------------------------------- heap allocation counter
// The link wraps malloc/calloc/realloc (-Wl,--wrap, see src/CMakeLists.txt): every allocation of
// this program's own code (std::vector through operator new, Eigen's aligned_malloc) is counted.
extern "C" {
void* __real_malloc(std::size_t);
void* __real_calloc(std::size_t, std::size_t);
void* __real_realloc(void*, std::size_t);
std::atomic<long> g_folio_allocations{0};
void* __wrap_malloc(std::size_t n) {
  g_folio_allocations.fetch_add(1, std::memory_order_relaxed);
  return __real_malloc(n);
}
void* __wrap_calloc(std::size_t n, std::size_t s) {
  g_folio_allocations.fetch_add(1, std::memory_order_relaxed);
  return __real_calloc(n, s);
}
void* __wrap_realloc(void* p, std::size_t n) {
  g_folio_allocations.fetch_add(1, std::memory_order_relaxed);
  return __real_realloc(p, n);
}
}
// libstdc++'s own operator new calls malloc inside the shared library, out of the wrap's reach:
// replace it here so std::vector and friends are counted too.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace {

using folio::InputError;
using folio::bench::SolverKind;
using folio::book::Precision;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

constexpr double kFrame = 1.0 / 60.0;  // the display frame: inputs and samples are on this clock

double ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

using folio::tools::percentile;
double median(const std::vector<double>& v) { return percentile(v, 0.5); }

// ---------------------------------------------------------------- configurations

struct Config {
  std::string name;
  int qx = 11, qy = 8;
  Precision precision = Precision::Float;
  int newton = 1;            // 30 = "converged" (stops when a Newton step moves < 0.1 um)
  bool constraint_hessian = false;
  double dt = kFrame;
  SolverKind solver = SolverKind::Skyline;
  bool hard_cover = false;
  bool is_default = false;
  bool reference = false;    // the reference trajectory; not a point of the plot
  int max_frames = 0;        // > 0: only the first max_frames display frames (costly runs)
};

// "Converged": up to 30 Newton iterations; the simulation stops earlier once a Newton step moves
// no node by more than 0.1 um (on the benchmark it mostly does not, see the report).
constexpr int kConverged = 30;
// The step-error probe: the same step redone in double with this many iterations.
constexpr int kProbeIterations = 10;
// The reference trajectory and the 22x16 configurations cover the first frames only (a 22x16
// double step costs ~50 x the default's).
constexpr int kReferenceFrames = 300;

std::string newtonName(int n) { return n >= kConverged ? "conv" : std::to_string(n); }
std::string dtName(double dt) {
  char b[32];
  std::snprintf(b, sizeof b, "1/%.0f", 1.0 / dt);
  return b;
}
std::string describe(const Config& c) {
  std::ostringstream s;
  s << c.qx << 'x' << c.qy << ' ' << (c.precision == Precision::Double ? "double" : "float") << " N"
    << newtonName(c.newton) << (c.constraint_hessian ? " CH" : "") << ' ' << dtName(c.dt);
  if (c.solver != SolverKind::Skyline) s << ' ' << folio::bench::solverName(c.solver);
  if (c.hard_cover) s << " hard";
  return s.str();
}

std::vector<Config> configurations(bool tiny) {
  std::vector<Config> v;
  auto add = [&](Config c) {
    c.name = describe(c);
    v.push_back(c);
  };
  Config def;
  def.is_default = true;
  if (tiny) {
    def.qx = 5, def.qy = 4;
    add(def);
    Config c = def;
    c.is_default = false;
    c.precision = Precision::Double;
    add(c);
    c = def, c.is_default = false, c.newton = 2;
    add(c);
    c = def, c.is_default = false, c.solver = SolverKind::SparseLu;
    add(c);
    c = def, c.is_default = false, c.qx = 8, c.qy = 6;
    add(c);
    Config ref;
    ref.qx = 8, ref.qy = 6, ref.precision = Precision::Double, ref.newton = 4;
    ref.dt = kFrame / 2, ref.reference = true;
    ref.name = "reference " + describe(ref);
    v.push_back(ref);
    return v;
  }
  add(def);
  const int grids[][2] = {{5, 4}, {8, 6}, {11, 8}, {16, 12}, {22, 16}};
  for (const auto& g : grids)
    for (Precision p : {Precision::Float, Precision::Double}) {
      if (g[0] == 11 && p == Precision::Float) continue;  // the default
      Config c;
      c.qx = g[0], c.qy = g[1], c.precision = p;
      if (g[0] >= 22) c.max_frames = kReferenceFrames;
      add(c);
    }
  for (int n : {2, 3, kConverged}) {
    Config c;
    c.newton = n;
    add(c);
  }
  {
    Config c;
    c.precision = Precision::Double, c.newton = kConverged;
    add(c);
  }
  for (int n : {1, 2}) {
    Config c;
    c.constraint_hessian = true, c.newton = n;
    add(c);
  }
  for (double dt : {1.0 / 30, 1.0 / 120}) {
    Config c;
    c.dt = dt;
    add(c);
  }
  for (SolverKind s : {SolverKind::SparseLu, SolverKind::SimplicialLdltFloat, SolverKind::DenseLdlt}) {
    Config c;
    c.solver = s;
    add(c);
  }
  {
    Config c;
    c.hard_cover = true;
    add(c);
  }
  Config ref;
  ref.qx = 22, ref.qy = 16, ref.precision = Precision::Double, ref.newton = 4;
  ref.dt = kFrame / 4, ref.reference = true, ref.max_frames = kReferenceFrames;
  ref.name = "reference " + describe(ref);
  v.push_back(ref);
  return v;
}

// ---------------------------------------------------------------- one configuration's run

constexpr int kSampleU = 6, kSampleV = 5;  // fixed (u, v) points of the page surface
constexpr int kSamples = kSampleU * kSampleV;

struct FrameSample {
  bool valid = false;        // the configuration has a state at this display frame
  bool page = false;
  int left = 0;
  std::array<Eigen::Vector3d, kSamples> p{};
};

struct Run {
  Config c;
  std::unique_ptr<folio::sim::SimulationProbe> sim, probe;
  std::unique_ptr<folio::input::GestureDriver> driver;
  folio::reader::TurnLifecycle turns;
  std::unique_ptr<folio::sim::KktSolver> outside;
  std::size_t next_event = 0;
  long steps = 0;
  // Per solved step (ms).
  std::vector<double> step_ms, assembly, factor, solve, line_search, collisions;
  std::vector<double> rest_ms;          // step() calls at rest
  std::vector<double> nopage_ms;        // solved steps without an active page
  std::vector<double> kkt_res;
  std::vector<double> step_err_mm;      // RMS over page nodes vs the converged step
  std::vector<FrameSample> samples;
  double stretch_max_sum = 0, stretch_rms_sum = 0, dog_max = 0, pen_max = 0, cres_max = 0;
  long page_frames = 0, nonfinite = 0, corrections = 0;
  long alloc_steps = 0, allocations = 0;  // allocations inside driver.apply + step, solved steps
  double traj_rms_mm = std::nan(""), traj_max_mm = std::nan("");
  long traj_frames = 0, traj_mismatch = 0;
  std::vector<double> state;
  int left_before = 0;
};

folio::book::SceneSpec sceneFor(const std::string& text, const std::string& source, const Config& c) {
  std::string t = text;
  if (c.hard_cover) {
    const auto at = t.find("type = soft");
    if (at == std::string::npos) throw InputError(source, 0, "no 'type = soft' line to make a hard cover of");
    t.replace(at, 11, "type = hard");
  }
  folio::book::SceneSpec spec = folio::book::parseSceneText(t, source);
  spec.sim.grid_x = c.qx;
  spec.sim.grid_y = c.qy;
  spec.sim.precision = c.precision;
  spec.sim.newton_iterations = c.newton;
  spec.sim.constraint_hessian = c.constraint_hessian;
  spec.sim.dt = c.dt;
  return spec;
}

Eigen::Vector3d pageAt(const folio::sim::Simulation& sim, double u, double v) {
  const int qx = sim.gridX(), qy = sim.gridY();
  const double x = u * qx, y = v * qy;
  const int i = std::min(int(x), qx - 1), j = std::min(int(y), qy - 1);
  const double fx = x - i, fy = y - j;
  return (1 - fx) * (1 - fy) * sim.pageNode(i, j) + fx * (1 - fy) * sim.pageNode(i + 1, j) +
         (1 - fx) * fy * sim.pageNode(i, j + 1) + fx * fy * sim.pageNode(i + 1, j + 1);
}

FrameSample sample(const folio::sim::Simulation& sim) {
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

double pageDistanceRmsMm(const folio::sim::Simulation& a, const folio::sim::Simulation& b) {
  double sum = 0;
  int n = 0;
  for (int i = 0; i <= a.gridX(); ++i)
    for (int j = 0; j <= a.gridY(); ++j) {
      sum += (a.pageNode(i, j) - b.pageNode(i, j)).squaredNorm();
      ++n;
    }
  return std::sqrt(sum / n) * 1e3;
}

struct Bench {
  std::string scene_text, scene_source;
  std::vector<folio::input::TouchEvent> events;
  int frames = 750;
  int step_error_every = 10;
  float aspect = 1872.0f / 1404.0f;
};

void setUp(Run& r, const Bench& b) {
  const auto spec = sceneFor(b.scene_text, b.scene_source, r.c);
  r.sim = folio::sim::createSimulationProbe(spec);
  if (r.c.solver != SolverKind::Skyline) {
    r.outside = folio::bench::makeKktSolver(r.c.solver);
    r.sim->setKktSolver(r.outside.get());
  }
  if (!r.c.reference && b.step_error_every > 0) {
    Config pc = r.c;
    pc.precision = Precision::Double, pc.newton = kProbeIterations;
    pc.solver = SolverKind::Skyline;
    r.probe = folio::sim::createSimulationProbe(sceneFor(b.scene_text, b.scene_source, pc));
  }
  const auto camera = folio::input::GestureDriver::defaultCamera(*r.sim, b.aspect);
  r.driver = std::make_unique<folio::input::GestureDriver>(*r.sim, camera);
  r.samples.assign(std::size_t(b.frames), FrameSample{});
  for (auto* v : {&r.step_ms, &r.assembly, &r.factor, &r.solve, &r.line_search, &r.collisions,
                  &r.rest_ms, &r.nopage_ms, &r.kkt_res})
    v->reserve(std::size_t(b.frames) * 8);
  r.left_before = r.sim->leftLeaves();
}

// Advances r to the end of display frame f; samples there when a step ends on it.
void advance(Run& r, const Bench& b, int f) {
  if (r.c.max_frames > 0 && f >= r.c.max_frames) return;
  const double end = double(f + 1) * kFrame / r.c.dt;  // in steps
  const long target = long(std::floor(end + 1e-6));
  while (r.steps < target) {
    const double t_ms = double(r.steps) * r.c.dt * 1e3;
    const long a0 = g_folio_allocations.load(std::memory_order_relaxed);
    while (r.next_event < b.events.size() && b.events[r.next_event].t_ms <= t_ms)
      r.driver->apply(b.events[r.next_event++]);
    // Probes are costly on fine grids: fewer of them there.
    const long every = long(b.step_error_every) * (r.c.qx >= 22 ? 10 : r.c.qx >= 16 ? 4 : 1);
    const bool probe_now = r.probe && b.step_error_every > 0 && r.steps % every == 0;
    if (probe_now) {
      const long s0 = g_folio_allocations.load(std::memory_order_relaxed);
      r.sim->saveState(r.state);
      g_folio_allocations.fetch_sub(g_folio_allocations.load() - s0);  // not part of the frame
    }
    const auto t0 = Clock::now();
    const folio::sim::StepInfo info = r.turns.step(*r.sim);
    const double t = ms(t0, Clock::now());
    const long allocs = g_folio_allocations.load(std::memory_order_relaxed) - a0;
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
    const folio::sim::FrameMetrics m = r.sim->metrics();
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

// ---------------------------------------------------------------- solvers on captured systems

// Records every `every`-th system of a run (up to `limit`) while solving it with the skyline in
// float, the kernel the simulation uses itself.
class Capture final : public folio::sim::KktSolver {
 public:
  Capture(int every, int limit) : every_(every), limit_(limit), timer_(SolverKind::Skyline) {}
  bool solve(int, int n, int num_primal, const std::vector<folio::solver::KktEntry>& lower,
             std::vector<double>& rhs, double& tf, double& ts, double& res) override {
    folio::bench::KktSystem sys{n, num_primal, lower, rhs};
    if (count_++ % every_ == 0 && int(systems.size()) < limit_) systems.push_back(sys);
    const bool ok = timer_.run(sys, tf, ts, res);
    rhs = timer_.solution();
    return ok;
  }
  std::vector<folio::bench::KktSystem> systems;

 private:
  int every_, limit_, count_ = 0;
  folio::bench::SolverTimer timer_;
};

struct SolverRow {
  std::string name;
  double factor_ms = 0, solve_ms = 0, total_ms = 0, residual_max = 0, gflops = 0, mflop = 0;
  int systems = 0, failures = 0;
};

std::vector<SolverRow> timeSolvers(const std::vector<folio::bench::KktSystem>& systems, int reps,
                                   int dense_max_n) {
  struct Entry {
    std::unique_ptr<folio::bench::SolverTimer> timer;
    std::vector<double> f, s, t, rate, work;
    double res_max = 0;
    int failures = 0;
    bool dense = false;
  };
  std::vector<Entry> e;
  auto add = [&](SolverKind k, bool dbl = false) {
    Entry x;
    x.timer = std::make_unique<folio::bench::SolverTimer>(k, dbl);
    x.dense = k == SolverKind::DenseLdlt;
    e.push_back(std::move(x));
  };
  add(SolverKind::Skyline);
  add(SolverKind::Skyline, true);
  add(SolverKind::SparseLu);
  add(SolverKind::SimplicialLdltFloat);
  add(SolverKind::SimplicialLdltDouble);
  add(SolverKind::DenseLdlt);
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

// ---------------------------------------------------------------- stability boundary

struct BoundaryRow {
  std::string precision, knob;
  double value = 0;
  bool stable = false;
  double residual_max = 0, stretch_max = 0, rest_s = -1;
  long nonfinite = 0;
};

BoundaryRow boundaryRun(const folio::sim::SimParams& p, const std::vector<folio::input::TouchEvent>& events,
                        float aspect) {
  BoundaryRow row;
  auto sim = folio::sim::createSimulationProbe(p);
  const auto camera = folio::input::GestureDriver::defaultCamera(*sim, aspect);
  folio::input::GestureDriver driver(*sim, camera);
  const int leaves = sim->leftLeaves() + sim->rightLeaves();
  const double last_s = events.empty() ? 0 : events.back().t_ms * 1e-3;
  const long max_steps = long(std::ceil((last_s + 8.0) / p.dt));
  std::size_t next = 0;
  int page_steps = 0;
  folio::reader::TurnLifecycle turns;
  for (long k = 0; k < max_steps; ++k) {
    const double t_ms = double(k) * p.dt * 1e3;
    while (next < events.size() && events[next].t_ms <= t_ms) driver.apply(events[next++]);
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

std::vector<BoundaryRow> boundarySweep(const folio::book::SceneSpec& base,
                                       const std::vector<folio::input::TouchEvent>& turn, float aspect,
                                       bool tiny) {
  std::vector<BoundaryRow> rows;
  for (Precision prec : {Precision::Float, Precision::Double}) {
    folio::book::SceneSpec spec = base;
    spec.sim.precision = prec;
    const folio::sim::SimParams p0 = folio::sim::deriveParams(spec);
    const char* pn = prec == Precision::Float ? "float" : "double";
    const std::vector<double> dts = tiny ? std::vector<double>{1.0 / 60, 1.0 / 15}
                                         : std::vector<double>{1.0 / 60, 1.0 / 30, 1.0 / 20, 1.0 / 15,
                                                               1.0 / 10, 1.0 / 6};
    for (double dt : dts) {
      folio::sim::SimParams p = p0;
      p.dt = dt;
      BoundaryRow r = boundaryRun(p, turn, aspect);
      r.precision = pn, r.knob = "dt (s)", r.value = dt;
      rows.push_back(r);
      std::fprintf(stderr, "  boundary %s dt 1/%.0f: %s\n", pn, 1 / dt, r.stable ? "stable" : "UNSTABLE");
    }
    const std::vector<double> ks = tiny ? std::vector<double>{1, 1e3} : std::vector<double>{1, 10, 1e2, 1e3, 1e4, 1e5, 1e6};
    for (double k : ks) {
      folio::sim::SimParams p = p0;
      p.bend3d *= k, p.bend2d *= k, p.glue *= k, p.iso3d *= k, p.pos *= k;
      BoundaryRow r = boundaryRun(p, turn, aspect);
      r.precision = pn, r.knob = "all weights x", r.value = k;
      rows.push_back(r);
      std::fprintf(stderr, "  boundary %s weights x%g: %s\n", pn, k, r.stable ? "stable" : "UNSTABLE");
    }
    const std::vector<double> ms_ = tiny ? std::vector<double>{1} : std::vector<double>{1, 0.1, 0.01, 1e-3};
    for (double m : ms_) {
      folio::sim::SimParams p = p0;
      p.areal_density *= m;
      BoundaryRow r = boundaryRun(p, turn, aspect);
      r.precision = pn, r.knob = "paper mass x", r.value = m;
      rows.push_back(r);
      std::fprintf(stderr, "  boundary %s mass x%g: %s\n", pn, m, r.stable ? "stable" : "UNSTABLE");
    }
  }
  return rows;
}

// ---------------------------------------------------------------- output

std::string num(double v, int digits = 4) {
  if (!std::isfinite(v)) return "nan";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

struct Options {
  std::string out = "report";
  std::string scene, gesture, turn;
  bool tiny = false, solvers_only = false;
  int frames = 0;
  int reps = 15;
};

[[noreturn]] void usageError(const std::string& what) { folio::tools::usageError("folio-bench", what); }

const char* kUsage =
    "usage: folio-bench [--out DIR] [--scene FILE] [--gesture FILE] [--turn FILE] [--frames N]\n"
    "                   [--reps N] [--tiny] [--solvers-only]\n"
    "  Replays the benchmark gesture on every configuration, interleaved, and writes DIR/\n"
    "  (default report/): configs.csv, solvers.csv, boundary.csv, scene_costs.csv, bench.md,\n"
    "  error-vs-time.svg. --tiny: a few small configurations and frames (the test suite's run).\n"
    "  --solvers-only: only the solver timings on captured systems (solvers.csv, bench.md).\n"
    "  Defaults: --scene tests/data/bench_book.ini --gesture tests/data/bench.gesture\n"
    "            --turn assets/sample/turn.gesture (the stability boundary's gesture), 750 frames.\n";

Options parseArgs(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usageError(a + " needs a value");
      return argv[++i];
    };
    auto integer = [&](int lo, int hi) { return folio::tools::integerArg("folio-bench", a, value(), lo, hi); };
    if (a == "--out") o.out = value();
    else if (a == "--scene") o.scene = value();
    else if (a == "--gesture") o.gesture = value();
    else if (a == "--turn") o.turn = value();
    else if (a == "--frames") o.frames = integer(1, 100000);
    else if (a == "--reps") o.reps = integer(1, 1000);
    else if (a == "--tiny") o.tiny = true;
    else if (a == "--solvers-only") o.solvers_only = true;
    else if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      std::exit(0);
    } else usageError("unknown option '" + a + "'");
  }
  return o;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open the file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const char* kConfigColumns =
    "config,grid,precision,newton,constraint_hessian,dt,solver,cover,is_default,steps_solved,"
    "frame_ms,step_ms_median,step_ms_p99,assembly_ms,factor_ms,solve_ms,line_search_ms,collisions_ms,"
    "kkt_residual_median,kkt_residual_max,step_error_mm_median,step_error_mm_max,traj_rms_mm,traj_max_mm,"
    "traj_frames,traj_mismatch_frames,stretch_max_mean,stretch_rmse,dog_residual_max,penetration_max_mm,"
    "constraint_residual_max,nonfinite_frames,inertia_corrections,allocs_per_frame,kkt_size,"
    "kkt_bandwidth,state_bytes,left_before,left_after";

int run(const Options& o) {
  Bench b;
  const std::string src = FOLIO_SOURCE_DIR;
  b.scene_source = o.scene.empty() ? src + "/tests/data/bench_book.ini" : o.scene;
  b.scene_text = readFile(b.scene_source);
  b.events = folio::input::loadGestureFile(o.gesture.empty() ? src + "/tests/data/bench.gesture" : o.gesture);
  const auto turn = folio::input::loadGestureFile(o.turn.empty() ? src + "/assets/sample/turn.gesture" : o.turn);
  b.frames = o.frames ? o.frames : (o.tiny ? 90 : 750);
  b.step_error_every = o.tiny ? 5 : 10;
  fs::create_directories(o.out);

  // 1. Every configuration, interleaved frame by frame.
  std::vector<Config> configs = configurations(o.tiny);
  if (o.solvers_only) configs.resize(1);  // the default: only its systems are needed
  std::vector<Run> runs(o.solvers_only ? 0 : configs.size());
  for (std::size_t k = 0; k < runs.size(); ++k) {
    runs[k].c = configs[k];
    setUp(runs[k], b);
  }
  std::fprintf(stderr, "folio-bench: %zu configurations x %d frames (%.1f s of input), interleaved\n",
               runs.size(), b.frames, b.frames * kFrame);
  const auto t_start = Clock::now();
  for (int f = 0; f < b.frames; ++f) {
    for (std::size_t k = 0; k < runs.size(); ++k) advance(runs[(k + std::size_t(f)) % runs.size()], b, f);
    if ((f + 1) % 75 == 0 || f + 1 == b.frames)
      std::fprintf(stderr, "  frame %d/%d, %.0f s\n", f + 1, b.frames,
                   std::chrono::duration<double>(Clock::now() - t_start).count());
  }
  const Run* ref = nullptr;
  for (const Run& r : runs)
    if (r.c.reference) ref = &r;
  for (Run& r : runs)
    if (!r.c.reference) compareWithReference(r, *ref);
  if (o.solvers_only) std::fprintf(stderr, "folio-bench: solvers only\n");

  // 2. The solvers on systems captured from the default configuration.
  std::fprintf(stderr, "folio-bench: capturing KKT systems of the default configuration\n");
  Config dc = configs.front();
  Capture capture(o.tiny ? 10 : 12, o.tiny ? 3 : 40);
  {
    auto sim = folio::sim::createSimulationProbe(sceneFor(b.scene_text, b.scene_source, dc));
    sim->setKktSolver(&capture);
    folio::input::GestureDriver driver(*sim, folio::input::GestureDriver::defaultCamera(*sim, b.aspect));
    std::size_t next = 0;
    folio::reader::TurnLifecycle turns;
    for (int f = 0; f < b.frames; ++f) {
      while (next < b.events.size() && b.events[next].t_ms <= f * kFrame * 1e3) driver.apply(b.events[next++]);
      turns.step(*sim);
    }
  }
  const folio::bench::FmaPeak peak = folio::bench::measureFmaPeak(o.tiny ? 0.05 : 1.0);
  std::fprintf(stderr, "folio-bench: FMA peak %.1f GFLOP/s (%s); timing %zu systems x %d reps\n",
               peak.gflops, peak.unit.c_str(), capture.systems.size(), o.tiny ? 2 : o.reps);
  const auto solvers = timeSolvers(capture.systems, o.tiny ? 2 : o.reps, 1500);
  const folio::bench::FmaPeak peak_after = folio::bench::measureFmaPeak(o.tiny ? 0.05 : 1.0);
  const double peak_gflops = std::max(peak.gflops, peak_after.gflops);

  // 3. Stability boundary.
  const auto solverRow = [&](const std::string& n) -> const SolverRow* {
    for (const auto& s : solvers)
      if (s.name == n) return &s;
    return nullptr;
  };
  const SolverRow* sky = solverRow("skyline-float");
  const SolverRow* lu = solverRow("sparselu");
  const SolverRow* sl = solverRow("simplicial-ldlt-float");
  const auto solversMd = [&](std::ostream& md) {
    md << "## Solvers on the same KKT systems\n\n"
       << capture.systems.size() << " systems captured from the default configuration's run (n = "
       << (capture.systems.empty() ? 0 : capture.systems.front().n) << " with the page), each solver timed "
       << (o.tiny ? 2 : o.reps) << " times per system, interleaved (dense: 3 times). Residual: relative, "
          "against the unregularized matrix, double.\n\n"
       << "| solver | factor ms | solve ms | factor + solve ms | max residual | failures | factor MFLOP (median) | factor GFLOP/s |\n"
       << "|---|---|---|---|---|---|---|---|\n";
    for (const auto& s : solvers)
      md << "| " << s.name << " | " << num(s.factor_ms, 3) << " | " << num(s.solve_ms, 3) << " | " << num(s.total_ms, 3)
         << " | " << num(s.residual_max, 2) << " | " << s.failures << " | " << (s.mflop > 0 ? num(s.mflop, 3) : "")
         << " | " << (s.gflops > 0 ? num(s.gflops, 3) : "") << " |\n";
    md << "\nSingle-core float FMA peak (" << peak.unit << "), measured before and after the solver timings: "
       << num(peak.gflops, 3) << " / " << num(peak_after.gflops, 3) << " GFLOP/s.\n\n";
  };
  const auto solverRatiosMd = [&](std::ostream& md) {
    if (sky && lu) md << "| SparseLU<double> (symbolic reuse) / skyline float, factor + solve | " << num(lu->total_ms / sky->total_ms, 3) << "x | goal >= 10x |\n";
    if (sky && sl) md << "| SimplicialLDLT<float> / skyline float, factor + solve | " << num(sl->total_ms / sky->total_ms, 3) << "x | goal >= 2x |\n";
    if (sky && peak_gflops > 0) md << "| skyline float factorization rate / FMA peak | " << num(100.0 * sky->gflops / peak_gflops, 3) << " % | goal >= 25 % |\n";
  };
  {
    std::ofstream csv(o.out + "/solvers.csv");
    csv << "solver,systems_timed,failures,factor_ms,solve_ms,factor_solve_ms,residual_max,factor_mflop,factor_gflops\n";
    for (const auto& s : solvers)
      csv << s.name << ',' << s.systems << ',' << s.failures << ',' << num(s.factor_ms) << ',' << num(s.solve_ms)
          << ',' << num(s.total_ms) << ',' << num(s.residual_max) << ',' << num(s.mflop) << ',' << num(s.gflops) << "\n";
  }
  if (o.solvers_only) {
    std::ofstream md(o.out + "/bench.md");
    solversMd(md);
    md << "| ratio | measured | goal |\n|---|---|---|\n";
    solverRatiosMd(md);
    return md ? 0 : 1;
  }

  std::fprintf(stderr, "folio-bench: stability boundary\n");
  folio::book::SceneSpec base = sceneFor(b.scene_text, b.scene_source, dc);
  const auto boundary = boundarySweep(base, turn, b.aspect, o.tiny);

  // ---- CSV
  {
    std::ofstream csv(o.out + "/configs.csv");
    csv << kConfigColumns << "\n";
    for (const Run& r : runs) {
      if (r.c.reference) continue;
      const double steps_per_frame = kFrame / r.c.dt;
      const double step_med = median(r.step_ms);
      csv << '"' << r.c.name << "\"," << r.c.qx << 'x' << r.c.qy << ','
          << (r.c.precision == Precision::Double ? "double" : "float") << ',' << newtonName(r.c.newton) << ','
          << (r.c.constraint_hessian ? 1 : 0) << ',' << num(r.c.dt, 6) << ',' << folio::bench::solverName(r.c.solver)
          << ',' << (r.c.hard_cover ? "hard" : "soft") << ',' << (r.c.is_default ? 1 : 0) << ','
          << r.step_ms.size() << ',' << num(step_med * steps_per_frame) << ',' << num(step_med) << ','
          << num(percentile(r.step_ms, 0.99)) << ',' << num(median(r.assembly)) << ',' << num(median(r.factor))
          << ',' << num(median(r.solve)) << ',' << num(median(r.line_search)) << ',' << num(median(r.collisions))
          << ',' << num(median(r.kkt_res)) << ',' << num(percentile(r.kkt_res, 1.0)) << ','
          << num(median(r.step_err_mm)) << ',' << num(percentile(r.step_err_mm, 1.0)) << ','
          << num(r.traj_rms_mm) << ',' << num(r.traj_max_mm) << ',' << r.traj_frames << ',' << r.traj_mismatch
          << ',' << num(r.page_frames ? r.stretch_max_sum / double(r.page_frames) : 0.0) << ','
          << num(r.page_frames ? r.stretch_rms_sum / double(r.page_frames) : 0.0) << ',' << num(r.dog_max) << ','
          << num(r.pen_max * 1e3) << ',' << num(r.cres_max) << ',' << r.nonfinite << ',' << r.corrections << ','
          << num(r.alloc_steps ? double(r.allocations) / double(r.alloc_steps) : 0.0) << ',' << r.sim->kktSize()
          << ',' << r.sim->kktBandwidth() << ',' << r.sim->stateBytes() << ',' << r.left_before << ','
          << r.sim->leftLeaves() << "\n";
    }
    if (!csv) throw std::runtime_error(o.out + "/configs.csv: cannot write");
  }
  {
    std::ofstream csv(o.out + "/boundary.csv");
    csv << "precision,knob,value,stable,residual_max,stretch_max,nonfinite_steps,rest_s\n";
    for (const auto& r : boundary)
      csv << r.precision << ",\"" << r.knob << "\"," << num(r.value) << ',' << (r.stable ? 1 : 0) << ','
          << num(r.residual_max) << ',' << num(r.stretch_max) << ',' << r.nonfinite << ',' << num(r.rest_s) << "\n";
  }
  const Run& def = runs.front();
  const Run* hard = nullptr;
  for (const Run& r : runs)
    if (r.c.hard_cover) hard = &r;
  {
    std::ofstream csv(o.out + "/scene_costs.csv");
    csv << "scene,steps,step_ms_median,kkt_size,cover_nodes\n";
    csv << "at rest," << def.rest_ms.size() << ',' << num(median(def.rest_ms)) << ",0," << def.sim->coverCount() << "\n";
    csv << "no active page (blocks moving)," << def.nopage_ms.size() << ',' << num(median(def.nopage_ms)) << ",,"
        << def.sim->coverCount() << "\n";
    csv << "active page soft cover," << def.step_ms.size() << ',' << num(median(def.step_ms)) << ','
        << def.sim->kktSize() << ',' << def.sim->coverCount() << "\n";
    if (hard)
      csv << "active page hard cover," << hard->step_ms.size() << ',' << num(median(hard->step_ms)) << ','
          << hard->sim->kktSize() << ',' << hard->sim->coverCount() << "\n";
  }

  // ---- plot
  std::vector<folio::bench::PlotPoint> pts;
  for (const Run& r : runs) {
    if (r.c.reference) continue;
    pts.push_back({median(r.step_ms) * kFrame / r.c.dt, r.traj_rms_mm, r.c.name, r.c.is_default});
  }
  folio::bench::writeLogLogSvg(o.out + "/error-vs-time.svg",
                               "folio: trajectory error against simulation time per 60 Hz frame",
                               "median simulation time per 1/60 s of motion (ms, one core)",
                               "RMS page distance from the reference (mm)", pts);
  const std::vector<int> front = folio::bench::paretoFront(pts);
  const bool default_on_front = std::find(front.begin(), front.end(), 0) != front.end();
  // The metric's resolution, from this run: float and double runs of the same configuration
  // share the model and differ only by rounding (and the solver's regularization), so the
  // spread of their trajectory errors is what (c) cannot tell apart.
  double resolution = 0;
  std::string resolution_pair;
  for (const Run& a : runs)
    for (const Run& d : runs) {
      if (a.c.reference || d.c.reference || a.c.precision != Precision::Float ||
          d.c.precision != Precision::Double)
        continue;
      Config x = a.c;
      x.precision = Precision::Double;
      if (describe(x) != describe(d.c) || a.c.max_frames != d.c.max_frames) continue;
      const double diff = std::abs(a.traj_rms_mm - d.traj_rms_mm);
      if (std::isfinite(diff) && diff > resolution) {
        resolution = diff;
        resolution_pair = a.c.name + " / " + d.c.name;
      }
    }
  // Who beats the default: faster and less wrong (raw), and by more than the resolution.
  std::vector<std::string> beats_raw, beats_resolved;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const auto &p = pts[i], &d0 = pts[0];
    if (!(p.x > 0 && p.y > 0 && std::isfinite(p.y)) || p.x > d0.x || p.y > d0.y) continue;
    beats_raw.push_back(p.label + " (" + num(p.x, 3) + " ms, " + num(p.y, 3) + " mm)");
    if (p.y < d0.y - resolution) beats_resolved.push_back(p.label);
  }

  // ---- markdown
  std::ofstream md(o.out + "/bench.md");
  md << "## Definitions\n\n"
     << "- **ms / frame**: median wall time of the solved steps (`Simulation::step`, steps at rest left out) "
        "times the steps per 1/60 s of motion (2 at dt 1/120, 0.5 at dt 1/30): the cost of one 60 Hz frame. "
        "Parts (assembly, factorization, solve, line search, collisions) are medians of the step's own timers.\n"
     << "- **KKT residual** (a, solver): ||b - A x|| / ||b|| of each Newton system, against the unregularized "
        "matrix, double.\n"
     << "- **step error** (b): every " << b.step_error_every << "th step (x4 on 16x12, x10 on 22x16) with an "
        "active page, the state before the step is loaded into a double simulation of the same grid and dt that "
        "redoes the step with " << kProbeIterations << " Newton iterations; RMS distance (mm) over the page nodes "
        "between the two results.\n"
     << "- **trajectory RMS** (c): the page surface sampled at " << kSampleU << " x " << kSampleV
        << " fixed (u, v) points (bilinear in the grid) at every 1/60 s, RMS distance (mm) from the reference run "
        "(" << ref->c.name << ") over the frames where both have the same active leaf; frames where one has an "
        "active page and the other not (or another leaf) are counted, not measured. The reference covers the first "
     << (ref->c.max_frames > 0 ? ref->c.max_frames : b.frames) << " frames, so (c) does too.\n"
     << "- **physical** (d): stretch max mean = mean over frames with a page of the largest |l/l0 - 1| of its "
        "edges; stretch RMSE = mean over those frames of the RMS of l/l0 - 1; DOG residual = largest angle "
        "difference at a vertex (rad). Clamped-sheet tip errors against the heavy elastica are in the suite "
        "table below.\n"
     << "- **allocs / step**: malloc/calloc/realloc calls (link-time wrap, operator new included) inside the "
        "gesture driver and `step()` per solved step.\n\n";
  md << "## Configurations (" << b.frames << " frames of the benchmark sequence, interleaved)\n\n"
     << "22x16 configurations run the first " << kReferenceFrames << " frames only (their cost). "
        "Default: 11x8, float, one Newton step, no constraint Hessian, dt 1/60, skyline LDL^T.\n\n"
     << "| configuration | ms / frame | step p99 | assembly | factor | solve | line search | collisions "
        "| KKT residual (median) | step error mm (median / max) | trajectory RMS mm | stretch max mean "
        "| stretch RMSE | DOG residual max | allocs / step |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Run& r : runs) {
    if (r.c.reference) continue;
    const double sm = median(r.step_ms);
    md << "| " << (r.c.is_default ? "**" + r.c.name + "** (default)" : r.c.name) << " | " << num(sm * kFrame / r.c.dt, 3)
       << " | " << num(percentile(r.step_ms, 0.99), 3) << " | " << num(median(r.assembly), 3) << " | "
       << num(median(r.factor), 3) << " | " << num(median(r.solve), 3) << " | " << num(median(r.line_search), 3)
       << " | " << num(median(r.collisions), 3) << " | " << num(median(r.kkt_res), 2) << " | "
       << num(median(r.step_err_mm), 2) << " / " << num(percentile(r.step_err_mm, 1.0), 2) << " | "
       << num(r.traj_rms_mm, 3) << (r.traj_mismatch ? " (" + std::to_string(r.traj_mismatch) + " frames differ)" : "")
       << " | " << num(r.page_frames ? r.stretch_max_sum / double(r.page_frames) : 0.0, 3) << " | "
       << num(r.page_frames ? r.stretch_rms_sum / double(r.page_frames) : 0.0, 3) << " | " << num(r.dog_max, 2)
       << " | " << num(r.alloc_steps ? double(r.allocations) / double(r.alloc_steps) : 0.0, 3) << " |\n";
  }
  md << "\nThe default configuration (" << num(pts[0].x, 3) << " ms, " << num(pts[0].y, 3) << " mm) is "
     << (default_on_front ? "**on**" : "**not on**")
     << " the raw Pareto front of trajectory error against time. Raw front (fastest first):";
  for (int i : front) md << (i == front.front() ? " " : ", ") << pts[std::size_t(i)].label;
  md << ".";
  if (!beats_raw.empty()) {
    md << " Faster and at most as wrong:";
    for (const auto& b_ : beats_raw) md << (b_ == beats_raw.front() ? " " : "; ") << b_;
    md << ".";
  }
  md << " Resolution of the trajectory error in this run (largest float-vs-double spread of one "
        "configuration, " << resolution_pair << "): " << num(resolution, 3) << " mm. Configurations that beat the "
        "default by more than that: " << (beats_resolved.empty() ? std::string("none") : "") ;
  for (const auto& b_ : beats_resolved) md << (b_ == beats_resolved.front() ? "" : ", ") << b_;
  md << ".\n\n![error against time](error-vs-time.svg)\n\n";

  auto find = [&](auto pred) -> const Run* {
    for (const Run& r : runs)
      if (!r.c.reference && pred(r.c)) return &r;
    return nullptr;
  };
  solversMd(md);

  // ---- ratios and goals
  const Run* dbl = find([](const Config& c) { return c.qx == 11 && c.precision == Precision::Double && c.newton == 1 && !c.constraint_hessian && c.solver == SolverKind::Skyline && !c.hard_cover && c.dt == kFrame; });
  const Run* n2 = find([](const Config& c) { return c.qx == 11 && c.precision == Precision::Float && c.newton == 2 && !c.constraint_hessian && c.solver == SolverKind::Skyline && c.dt == kFrame; });
  const Run* ch = find([](const Config& c) { return c.qx == 11 && c.precision == Precision::Float && c.newton == 1 && c.constraint_hessian; });
  const double def_ms = median(def.step_ms);
  md << "## Ratios\n\n| ratio | measured | seed / goal |\n|---|---|---|\n";
  solverRatiosMd(md);
  if (peak_gflops > 0 && median(def.factor) > 0)  // the same kernel inside the step, warm caches
    md << "| skyline float factorization rate inside the default step / FMA peak | "
       << num(100.0 * def.sim->factorFlops() / (median(def.factor) * 1e-3) * 1e-9 / peak_gflops, 3) << " % ("
       << num(def.sim->factorFlops() / (median(def.factor) * 1e-3) * 1e-9, 3) << " GFLOP/s, the first attempt's "
       << num(def.sim->factorFlops() * 1e-6, 3) << " MFLOP per factorization) | goal >= 25 % |\n";
  if (dbl) md << "| step, float / double (11x8) | " << num(def_ms / median(dbl->step_ms), 3) << " |  |\n";
  if (n2) md << "| step, 1 vs 2 Newton steps | " << num(100.0 * (def_ms / median(n2->step_ms) - 1.0), 3) << " % | seed -45 % |\n";
  if (ch) md << "| step, constraint Hessian off vs on | " << num(100.0 * (def_ms / median(ch->step_ms) - 1.0), 3) << " % | seed -7 % |\n";
  md << "| default step median | " << num(def_ms, 3) << " ms | goal <= 0.5 ms |\n"
     << "| heap allocations per solved step (default) | " << num(def.alloc_steps ? double(def.allocations) / double(def.alloc_steps) : 0.0, 3) << " | goal 0 |\n\n";
  // Why the solver goals land where they do, from this run's own figures.
  if (sky && sl && sl->mflop > 0)
    md << "Work per factorization: the skyline's blocked envelope runs " << num(sky->mflop, 3)
       << " MFLOP, SimplicialLDLT's AMD ordering leaves " << num(sl->mflop, 3) << " MFLOP of fill ("
       << num(sky->mflop / sl->mflop, 2) << "x less); the skyline is faster only because its dense 8x8 tiles run at "
       << num(sky->gflops, 3) << " GFLOP/s against " << num(sl->gflops, 3)
       << " GFLOP/s of scalar sparse updates. Reaching 2x needs less envelope (an ordering with less fill) "
          "or a faster kernel, not just more GFLOP/s.\n\n";
  if (n2 && ch)
    md << "Constraint Hessian: on the benchmark it costs " << ch->corrections << " inertia corrections ("
       << "each one more factorization) where the default needs " << def.corrections
       << "; with them the page barely follows the hand (see its trajectory error), so its -"
       << num(100.0 * (1.0 - def_ms / median(ch->step_ms)), 3) << " % is not the seed's -7 %.\n\n";

  md << "## What a scene does not need (same run)\n\n| scene | steps | step median ms | KKT size | cover nodes |\n|---|---|---|---|---|\n"
     << "| book at rest | " << def.rest_ms.size() << " | " << num(median(def.rest_ms), 3) << " | 0 | " << def.sim->coverCount() << " |\n"
     << "| no active page, blocks moving | " << def.nopage_ms.size() << " | " << num(median(def.nopage_ms), 3) << " |  | " << def.sim->coverCount() << " |\n"
     << "| active page, soft cover | " << def.step_ms.size() << " | " << num(def_ms, 3) << " | " << def.sim->kktSize() << " | " << def.sim->coverCount() << " |\n";
  if (hard)
    md << "| active page, hard cover | " << hard->step_ms.size() << " | " << num(median(hard->step_ms), 3) << " | " << hard->sim->kktSize() << " | " << hard->sim->coverCount() << " |\n";
  md << "\nSimulation state of the default configuration: " << def.sim->stateBytes() << " bytes (static after start-up).\n\n";

  md << "## Stability boundary (the sample turn, then rest)\n\nStable = no non-finite step, constraint residual < 0.2 after the page's first 3 steps, stretch < 0.5, back at rest within 8 s, no leaf lost.\n\n"
     << "| precision | knob | value | stable | residual max | stretch max | rest after s |\n|---|---|---|---|---|---|---|\n";
  for (const auto& r : boundary)
    md << "| " << r.precision << " | " << r.knob << " | " << num(r.value, 4) << " | " << (r.stable ? "yes" : "**no**") << " | "
       << num(r.residual_max, 3) << " | " << num(r.stretch_max, 3) << " | " << num(r.rest_s, 3) << " |\n";
  for (const char* pn : {"float", "double"})
    for (const char* knob : {"dt (s)", "all weights x", "paper mass x"}) {
      double best = std::nan("");
      bool small = std::string(knob) == "paper mass x";
      for (const auto& r : boundary)  // the last stable value before the first unstable one
        if (r.precision == pn && r.knob == knob) {
          if (!r.stable) break;
          best = r.value;
        }
      md << "\n- " << pn << ", " << knob << ": " << (small ? "smallest" : "largest") << " stable value tried " << num(best, 4);
    }
  md << "\n";
  if (!md) throw std::runtime_error(o.out + "/bench.md: cannot write");
  std::fprintf(stderr, "folio-bench: wrote %s/ (configs.csv, solvers.csv, boundary.csv, scene_costs.csv, bench.md, error-vs-time.svg) in %.0f s\n",
               o.out.c_str(), std::chrono::duration<double>(Clock::now() - t_start).count());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parseArgs(argc, argv);
  return folio::tools::runTool("folio-bench", [&] { return run(o); });
}
