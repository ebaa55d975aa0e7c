// kkt_count: aarch64 instructions of one factor + solve of the simulation's own KKT systems, per
// solver (issue 12 part 2: does SupernodalLdlt beat the skyline on the device by counts?). Not
// built by CMake: a measurement by hand, against a preset's libraries (build folio-sim first):
//   B=build/host; g++ -O3 -DNDEBUG -std=c++20 -Isrc -isystem /usr/include/eigen3
//     scripts/device-cost/kkt_count.cpp -o kkt_count-host $B/src/libfolio_input.a
//     $B/src/reader/libfolio_turn.a $B/src/libfolio_sim.a $B/src/libfolio_touch.a
//     $B/src/libfolio_view.a $B/src/libfolio_solver.a $B/src/libfolio_book.a
//     $B/src/image/libfolio_image.a -lpng -lz -ljpeg $B/src/libfolio_core.a
//   (the same with B=build/aarch64 and aarch64-linux-gnu-g++ for kkt_count-aarch64)
//   kkt_count-host capture tests/data/bench_book.ini tests/data/bench.gesture 40 80 default.sys
//       the with-page systems of frames 41-80 (folio-sim's count window), solved by
//       SkylineLdlt<float> as the step does
//   qemu-aarch64 -cpu cortex-a53 -L /usr/aarch64-linux-gnu -plugin insn_count.so,out=R.tb
//     kkt_count-aarch64 run default.sys SOLVER R     for R = 1 and 2: the difference is one pass,
//       assembly (addAt through slots) + factor + solve (default refinement) of every system;
//       SOLVER: skyline | supernodal | supernodal-amd | supernodal-amd-double | assembly (the
//       skyline's assembly alone, to take off)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "book/book_file.h"
#include "input/gesture_driver.h"
#include "input/gesture_script.h"
#include "reader/turn_lifecycle.h"
#include "sim/simulation_probe.h"
#include "solver/skyline_ldlt.h"
#include "solver/supernodal_ldlt.h"

using namespace folio;
struct Sys { int n, np; std::vector<solver::KktEntry> lower; std::vector<double> rhs; };

struct Capture final : sim::KktSolver {
  bool on = false;
  std::vector<Sys> systems;
  std::map<int, std::unique_ptr<solver::SkylineLdlt<float>>> s;
  bool solve(int, int n, int np, const std::vector<solver::KktEntry>& lower, std::vector<double>& rhs,
             double& tf, double& ts, double& res) override {
    if (on && n > 100) systems.push_back({n, np, lower, rhs});
    auto& l = s[n];
    if (!l) {
      l = std::make_unique<solver::SkylineLdlt<float>>();
      solver::KktPattern p; p.n = n; p.num_primal = np;
      for (auto& e : lower) p.entries.emplace_back(e.row, e.col);
      l->analyze(p);
    }
    l->setZero();
    for (auto& e : lower) l->add(e.row, e.col, float(e.value));
    const bool ok = l->factor();
    std::vector<float> b(rhs.begin(), rhs.end());
    l->solve(b.data());
    for (int i = 0; i < n; ++i) rhs[i] = b[i];
    tf = ts = 0; res = l->stats().relative_residual;
    return ok;
  }
};

template <class Solver>
long long runAll(const std::vector<Sys>& systems, int reps, bool amd, bool assembly_only, double& res_max, int& shifts) {
  std::map<int, std::unique_ptr<Solver>> solvers;
  std::map<int, std::vector<std::int32_t>> slots;
  for (auto& sy : systems) {
    auto& l = solvers[sy.n];
    if (l) continue;
    l = std::make_unique<Solver>();
    if constexpr (!std::is_same_v<Solver, solver::SkylineLdlt<float>>) if (amd) l->ordering = Solver::Ordering::Amd;
    solver::KktPattern p; p.n = sy.n; p.num_primal = sy.np;
    for (auto& e : sy.lower) p.entries.emplace_back(e.row, e.col);
    l->analyze(p);
    auto& sl = slots[sy.n];
    for (auto& e : sy.lower) sl.push_back(l->slot(e.row, e.col));
  }
  using Scalar = typename Solver::scalar_type;
  std::vector<Scalar> b;
  long long solves = 0;
  for (int r = 0; r < reps; ++r)
    for (auto& sy : systems) {
      Solver& l = *solvers[sy.n];
      const auto& sl = slots[sy.n];
      l.setZero();
      for (std::size_t k = 0; k < sy.lower.size(); ++k) l.addAt(sl[k], Scalar(sy.lower[k].value));
      if (assembly_only) continue;
      l.factor();
      b.assign(sy.rhs.begin(), sy.rhs.end());
      l.solve(b.data());
      res_max = std::max(res_max, l.stats().relative_residual);
      shifts += l.stats().inertia_corrections;
      ++solves;
    }
  return solves;
}

int main(int argc, char** argv) {
  if (argc >= 7 && !std::strcmp(argv[1], "capture")) {
    book::SceneSpec spec = book::loadSceneFile(argv[2]);
    auto events = input::loadGestureFile(argv[3]);
    const int first = std::atoi(argv[4]), last = std::atoi(argv[5]);
    auto simp = sim::createSimulationProbe(spec);
    Capture cap;
    simp->setKktSolver(&cap);
    input::GestureDriver driver(*simp, input::GestureDriver::flatSpreadCamera(*simp, 1872.f / 1404.f));
    reader::TurnLifecycle turns;
    std::size_t next = 0;
    for (int f = 0; f < last; ++f) {
      const double t_ms = double(f) * spec.sim.dt * 1e3;
      while (next < events.size() && events[next].t_ms <= t_ms) driver.apply(events[next++]);
      cap.on = f >= first;
      turns.step(*simp);
    }
    FILE* o = std::fopen(argv[6], "wb");
    const int count = int(cap.systems.size());
    std::fwrite(&count, 4, 1, o);
    for (auto& s : cap.systems) {
      const int m = int(s.lower.size());
      std::fwrite(&s.n, 4, 1, o); std::fwrite(&s.np, 4, 1, o); std::fwrite(&m, 4, 1, o);
      std::fwrite(s.lower.data(), sizeof(solver::KktEntry), m, o);
      std::fwrite(s.rhs.data(), 8, s.n, o);
    }
    std::fclose(o);
    std::printf("captured %d systems\n", count);
    return 0;
  }
  if (argc >= 5 && !std::strcmp(argv[1], "run")) {
    FILE* in = std::fopen(argv[2], "rb");
    int count = 0;
    if (std::fread(&count, 4, 1, in) != 1) return 1;
    std::vector<Sys> systems(count);
    for (auto& s : systems) {
      int m = 0;
      if (std::fread(&s.n, 4, 1, in) != 1 || std::fread(&s.np, 4, 1, in) != 1 || std::fread(&m, 4, 1, in) != 1) return 1;
      s.lower.resize(m); s.rhs.resize(s.n);
      if (std::fread(s.lower.data(), sizeof(solver::KktEntry), m, in) != std::size_t(m)) return 1;
      if (std::fread(s.rhs.data(), 8, s.n, in) != std::size_t(s.n)) return 1;
    }
    const std::string kind = argv[3];
    const int reps = std::atoi(argv[4]);
    double res = 0; int shifts = 0; long long solves = 0;
    if (kind == "skyline" || kind == "assembly") solves = runAll<solver::SkylineLdlt<float>>(systems, reps, false, kind == "assembly", res, shifts);
    else if (kind == "supernodal-amd-double") solves = runAll<solver::SupernodalLdlt<double>>(systems, reps, true, false, res, shifts);
    else solves = runAll<solver::SupernodalLdlt<float>>(systems, reps, kind == "supernodal-amd", false, res, shifts);
    std::printf("%s: %d systems x %d reps, %lld solves, residual max %.3g, shifts %d\n", kind.c_str(), count, reps, solves, res, shifts);
    return 0;
  }
  std::fprintf(stderr, "usage: see the header\n");
  return 2;
}
