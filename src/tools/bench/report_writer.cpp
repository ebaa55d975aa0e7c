// The report files of folio-bench: see report_writer.h.
#include "tools/bench/report_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <ostream>
#include <stdexcept>

#include "tools/bench/svg_plot.h"
#include "tools/tool_main.h"

namespace folio::bench {
namespace {

using book::Precision;
using tools::percentile;
double median(const std::vector<double>& v) { return percentile(v, 0.5); }

std::string num(double v, int digits = 4) {
  if (!std::isfinite(v)) return "nan";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

const char* kConfigColumns =
    "config,grid,precision,newton,constraint_hessian,dt,solver,cover,is_default,steps_solved,"
    "frame_ms,step_ms_median,step_ms_p99,assembly_ms,factor_ms,solve_ms,line_search_ms,collisions_ms,"
    "kkt_residual_median,kkt_residual_max,step_error_mm_median,step_error_mm_max,traj_rms_mm,traj_max_mm,"
    "traj_frames,traj_mismatch_frames,stretch_max_mean,stretch_rmse,dog_residual_max,penetration_max_mm,"
    "constraint_residual_max,nonfinite_frames,inertia_corrections,allocs_per_frame,kkt_size,"
    "kkt_bandwidth,state_bytes,left_before,left_after";

const SolverRow* solverRow(const SolverReport& s, const std::string& n) {
  for (const auto& r : s.rows)
    if (r.name == n) return &r;
  return nullptr;
}

void solversMd(std::ostream& md, const SolverReport& s) {
  md << "## Solvers on the same KKT systems\n\n"
     << s.systems << " systems captured from the default configuration's run (n = "
     << s.n << " with the page), each solver timed "
     << s.reps << " times per system, interleaved (dense: 3 times). Residual: relative, "
        "against the unregularized matrix, double.\n\n"
     << "| solver | factor ms | solve ms | factor + solve ms | max residual | failures | factor MFLOP (median) | factor GFLOP/s |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : s.rows)
    md << "| " << r.name << " | " << num(r.factor_ms, 3) << " | " << num(r.solve_ms, 3) << " | " << num(r.total_ms, 3)
       << " | " << num(r.residual_max, 2) << " | " << r.failures << " | " << (r.mflop > 0 ? num(r.mflop, 3) : "")
       << " | " << (r.gflops > 0 ? num(r.gflops, 3) : "") << " |\n";
  md << "\nSingle-core float FMA peak (" << s.peak_before.unit << "), measured before and after the solver timings: "
     << num(s.peak_before.gflops, 3) << " / " << num(s.peak_after.gflops, 3) << " GFLOP/s.\n\n";
}

double peakGflops(const SolverReport& s) { return std::max(s.peak_before.gflops, s.peak_after.gflops); }

void solverRatiosMd(std::ostream& md, const SolverReport& s) {
  const SolverRow* sky = solverRow(s, "skyline-float");
  const SolverRow* lu = solverRow(s, "sparselu");
  const SolverRow* sl = solverRow(s, "simplicial-ldlt-float");
  const double peak_gflops = peakGflops(s);
  if (sky && lu) md << "| SparseLU<double> (symbolic reuse) / skyline float, factor + solve | " << num(lu->total_ms / sky->total_ms, 3) << "x | goal >= 10x |\n";
  if (sky && sl) md << "| SimplicialLDLT<float> / skyline float, factor + solve | " << num(sl->total_ms / sky->total_ms, 3) << "x | goal >= 2x |\n";
  for (const char* name : {"supernodal-float", "supernodal-amd-double"}) {
    const SolverRow* sn = solverRow(s, name);
    if (!sn) continue;
    if (sl && sl->mflop > 0) md << "| " << name << " factor MFLOP / SimplicialLDLT<float> fill | " << num(sn->mflop / sl->mflop, 3) << "x | goal <= 1.5x |\n";
    if (sl) md << "| SimplicialLDLT<float> / " << name << ", factor + solve | " << num(sl->total_ms / sn->total_ms, 3) << "x | goal >= 3x |\n";
    if (lu) md << "| SparseLU<double> (symbolic reuse) / " << name << ", factor + solve | " << num(lu->total_ms / sn->total_ms, 3) << "x | goal >= 20x |\n";
    if (sky) md << "| skyline float / " << name << ", factor + solve | " << num(sky->total_ms / sn->total_ms, 3) << "x | |\n";
  }
  if (sky && peak_gflops > 0) md << "| skyline float factorization rate / FMA peak | " << num(100.0 * sky->gflops / peak_gflops, 3) << " % | goal >= 25 % |\n";
}

}  // namespace

void writeSolversCsv(const std::string& dir, const SolverReport& s) {
  std::ofstream csv(dir + "/solvers.csv");
  csv << "solver,systems_timed,failures,factor_ms,solve_ms,factor_solve_ms,residual_max,factor_mflop,factor_gflops\n";
  for (const auto& r : s.rows)
    csv << r.name << ',' << r.systems << ',' << r.failures << ',' << num(r.factor_ms) << ',' << num(r.solve_ms)
        << ',' << num(r.total_ms) << ',' << num(r.residual_max) << ',' << num(r.mflop) << ',' << num(r.gflops) << "\n";
}

bool writeSolversOnlyMd(const std::string& dir, const SolverReport& s) {
  std::ofstream md(dir + "/bench.md");
  solversMd(md, s);
  md << "| ratio | measured | goal |\n|---|---|---|\n";
  solverRatiosMd(md, s);
  return bool(md);
}

void writeReport(const std::string& dir, const std::vector<Run>& runs, const Bench& b,
                 const SolverReport& s, const std::vector<BoundaryRow>& boundary) {
  const Run* ref = nullptr;
  for (const Run& r : runs)
    if (r.c.reference) ref = &r;
  const SolverRow* sky = solverRow(s, "skyline-float");
  const SolverRow* sl = solverRow(s, "simplicial-ldlt-float");
  const double peak_gflops = peakGflops(s);
  // ---- CSV
  {
    std::ofstream csv(dir + "/configs.csv");
    csv << kConfigColumns << "\n";
    for (const Run& r : runs) {
      if (r.c.reference) continue;
      const double steps_per_frame = kFrame / r.c.dt;
      const double step_med = median(r.step_ms);
      csv << '"' << r.c.name << "\"," << r.c.qx << 'x' << r.c.qy << ','
          << (r.c.precision == Precision::Double ? "double" : "float") << ',' << newtonName(r.c.newton) << ','
          << (r.c.constraint_hessian ? 1 : 0) << ',' << num(r.c.dt, 6) << ',' << solverName(r.c.solver)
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
    if (!csv) throw std::runtime_error(dir + "/configs.csv: cannot write");
  }
  {
    std::ofstream csv(dir + "/boundary.csv");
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
    std::ofstream csv(dir + "/scene_costs.csv");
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
  std::vector<PlotPoint> pts;
  for (const Run& r : runs) {
    if (r.c.reference) continue;
    pts.push_back({median(r.step_ms) * kFrame / r.c.dt, r.traj_rms_mm, r.c.name, r.c.is_default});
  }
  writeLogLogSvg(dir + "/error-vs-time.svg",
                               "folio: trajectory error against simulation time per 60 Hz frame",
                               "median simulation time per 1/60 s of motion (ms, one core)",
                               "RMS page distance from the reference (mm)", pts);
  const std::vector<int> front = paretoFront(pts);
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
  std::ofstream md(dir + "/bench.md");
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
  solversMd(md, s);

  // ---- ratios and goals
  const Run* dbl = find([](const Config& c) { return c.qx == 11 && c.precision == Precision::Double && c.newton == 1 && !c.constraint_hessian && c.solver == SolverKind::Skyline && !c.hard_cover && c.dt == kFrame; });
  const Run* n2 = find([](const Config& c) { return c.qx == 11 && c.precision == Precision::Float && c.newton == 2 && !c.constraint_hessian && c.solver == SolverKind::Skyline && c.dt == kFrame; });
  const Run* ch = find([](const Config& c) { return c.qx == 11 && c.precision == Precision::Float && c.newton == 1 && c.constraint_hessian; });
  const double def_ms = median(def.step_ms);
  md << "## Ratios\n\n| ratio | measured | seed / goal |\n|---|---|---|\n";
  solverRatiosMd(md, s);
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
    md << "Constraint Hessian: it enters from a step's second Newton iteration on (the last step's "
       << "multipliers belong to a configuration the collisions and the hand have moved since) and an "
       << "iteration whose matrix with it has the wrong inertia drops it (" << ch->corrections
       << " times on the benchmark with one iteration, each one more factorization; the default "
       << "needs " << def.corrections << " inertia corrections). On this light page the DOG rows' "
       << "lambda Hess C (to -3e3 N/m on the rows' tangent space) outweighs the page's own Hessian "
       << "(0.06-0.13 N/m, a node's inertia m/h^2), so away from a solution the Lagrangian's "
       << "Hessian is indefinite; the solver's "
       << "uniform shift that used to restore the inertia held the page back. With one Newton "
       << "iteration it is the default's step but for the corrections; leaving it out saves "
       << num(100.0 * (1.0 - def_ms / median(ch->step_ms)), 3) << " % (seed 7 %).\n\n";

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
  if (!md) throw std::runtime_error(dir + "/bench.md: cannot write");
}

}  // namespace folio::bench
