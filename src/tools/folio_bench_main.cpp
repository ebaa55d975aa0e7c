// folio-bench: what each millisecond of the simulation buys. Replays the recorded benchmark
// sequence (tests/data/bench.gesture) on a grid of configurations, all in one process and
// interleaved frame by frame (so ratios hold on a noisy machine), and writes report/ tables, CSV
// and the error-against-time plot. scripts/report.sh adds what needs other programs (callgrind,
// the stability suite, binary sizes) and assembles report/report.md. Definitions of every figure
// are in the "Definitions" section this program writes.
// The parts, in tools/bench/: configurations, interleaved_run (with the allocation count),
// solver_timings (captured KKT systems), boundary_sweep, report_writer.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "core/ini.h"
#include "input/gesture_script.h"
#include "tools/bench/boundary_sweep.h"
#include "tools/bench/configurations.h"
#include "tools/bench/fma_peak.h"
#include "tools/bench/interleaved_run.h"
#include "tools/bench/report_writer.h"
#include "tools/bench/solver_timings.h"
#include "tools/tool_main.h"

namespace {

namespace bench = folio::bench;
using Clock = std::chrono::steady_clock;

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

int run(const Options& o) {
  bench::Bench b;
  const std::string src = FOLIO_SOURCE_DIR;
  b.scene_source = o.scene.empty() ? src + "/tests/data/bench_book.ini" : o.scene;
  b.scene_text = folio::ini::readTextFile(b.scene_source);
  b.events = folio::input::loadGestureFile(o.gesture.empty() ? src + "/tests/data/bench.gesture" : o.gesture);
  const auto turn = folio::input::loadGestureFile(o.turn.empty() ? src + "/assets/sample/turn.gesture" : o.turn);
  b.frames = o.frames ? o.frames : (o.tiny ? 90 : 750);
  b.step_error_every = o.tiny ? 5 : 10;
  std::filesystem::create_directories(o.out);

  // 1. Every configuration, interleaved frame by frame.
  std::vector<bench::Config> configs = bench::configurations(o.tiny);
  if (o.solvers_only) configs.resize(1);  // the default: only its systems are needed
  std::vector<bench::Run> runs(o.solvers_only ? 0 : configs.size());
  for (std::size_t k = 0; k < runs.size(); ++k) {
    runs[k].c = configs[k];
    bench::setUp(runs[k], b);
  }
  std::fprintf(stderr, "folio-bench: %zu configurations x %d frames (%.1f s of input), interleaved\n",
               runs.size(), b.frames, b.frames * bench::kFrame);
  const auto t_start = Clock::now();
  bench::runInterleaved(runs, b, t_start);
  const bench::Run* ref = nullptr;
  for (const bench::Run& r : runs)
    if (r.c.reference) ref = &r;
  for (bench::Run& r : runs)
    if (!r.c.reference) bench::compareWithReference(r, *ref);
  if (o.solvers_only) std::fprintf(stderr, "folio-bench: solvers only\n");

  // 2. The solvers on systems captured from the default configuration.
  std::fprintf(stderr, "folio-bench: capturing KKT systems of the default configuration\n");
  const bench::Config dc = configs.front();
  const std::vector<bench::KktSystem> systems =
      bench::captureSystems(b, dc, o.tiny ? 10 : 12, o.tiny ? 3 : 40);
  bench::SolverReport solvers;
  solvers.systems = systems.size();
  solvers.n = systems.empty() ? 0 : systems.front().n;
  solvers.reps = o.tiny ? 2 : o.reps;
  solvers.peak_before = bench::measureFmaPeak(o.tiny ? 0.05 : 1.0);
  std::fprintf(stderr, "folio-bench: FMA peak %.1f GFLOP/s (%s); timing %zu systems x %d reps\n",
               solvers.peak_before.gflops, solvers.peak_before.unit.c_str(), systems.size(), solvers.reps);
  solvers.rows = bench::timeSolvers(systems, solvers.reps, 1500);
  solvers.peak_after = bench::measureFmaPeak(o.tiny ? 0.05 : 1.0);
  bench::writeSolversCsv(o.out, solvers);
  if (o.solvers_only) return bench::writeSolversOnlyMd(o.out, solvers) ? 0 : 1;

  // 3. Stability boundary.
  std::fprintf(stderr, "folio-bench: stability boundary\n");
  const folio::book::SceneSpec base = bench::sceneFor(b.scene_text, b.scene_source, dc);
  const auto boundary = bench::boundarySweep(base, turn, b.aspect, o.tiny);

  bench::writeReport(o.out, runs, b, solvers, boundary);
  std::fprintf(stderr, "folio-bench: wrote %s/ (configs.csv, solvers.csv, boundary.csv, scene_costs.csv, bench.md, error-vs-time.svg) in %.0f s\n",
               o.out.c_str(), std::chrono::duration<double>(Clock::now() - t_start).count());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parseArgs(argc, argv);
  return folio::tools::runTool("folio-bench", [&] { return run(o); });
}
