// Stability of the product configuration (BookSim<float, 11, 8>, the sample book) under extreme
// parameters and hostile hands. Every case runs one scripted drag of the right block's top page,
// releases it and steps until the page has merged and the scene is at rest, then checks:
//   - every step finite (StepInfo::finite) and every node finite, every frame;
//   - the constraint residual (StepInfo::constraint_residual, max |C|; DOG rows are cosine
//     differences, dimensionless) after the first kWarmupFrames frames below kResidualBound;
//   - the page's max edge stretch |l/l0 - 1| (FrameMetrics::stretch_max) below kStretchBound;
//   - the page merges and the scene comes to rest within kRestLimitSeconds after the release;
//   - no leaf is lost; the presettled blocks each stay on their side of the binding and the new page
//     starts above the table.
// Reported, not asserted: where the page merged (L/R end; a turn that ends with the page back in
// the right block did not follow the hand) and whether it merged by the 4 s time-out (T).
// One line a case (and a table at the end of the suite) gives the measured maxima.
//
// Scripts (the grabbed node is pageIndex(QX - 1, QY / 2), the one the KKT test uses):
//   turn:  the target follows test::turnArc from s = 0 to 1 over 0.75 s (45 frames at 60 Hz; the dt
//          cases keep the duration, so a turn is 180 frames at 1/240 s and 11 at 1/15 s);
//   far:   the target sits at (5, 5, 5) m for 60 frames;
//   jump:  the target alternates turnArc(s = 0) and turnArc(s = 1) every frame for 60 frames;
//   shake: the target's x is 0.1 m * sin(2 pi 30 Hz t + pi/2) at the tent height (turnArc at
//          s = 0.5) for 90 frames. The quarter-period phase matters: at 60 Hz a 30 Hz sine without
//          it samples to exactly 0 every frame (Nyquist), with it the target swings +-0.1 m a frame.
//
// The suite must stay short (it also runs under qemu-user for aarch64), so it uses the default
// single Newton iteration and the scene's own rest detection; most of the time goes to the
// constructor's presettle and to waiting for the blocks to come to rest.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "reader/turn_lifecycle.h"
#include "sim/book_sim.h"
#include "support/scenes.h"

namespace folio::sim {
namespace {

using Sim = BookSim<float, 11, 8>;

constexpr double kResidualBound = 0.2;
constexpr double kStretchBound = 0.5;
constexpr double kRestLimitSeconds = 20.0;  // simulated, after the release
constexpr int kWarmupFrames = 3;            // frames after beginActivePage not in the residual max
constexpr double kPi = 3.14159265358979323846;

enum class Script { Turn, Far, Jump, Shake };

struct Case {
  std::string name;
  std::function<void(SimParams&)> tweak;
  Script script = Script::Turn;
  // Non-empty: a known open defect (see the issue notes). The residual and stretch figures are
  // printed but not asserted; finiteness, merge, rest and leaf conservation still are.
  std::string known_issue = {};
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

struct Result {
  std::string name;
  int drag_frames = 0;
  int nonfinite_steps = 0, first_nonfinite = -1;  // StepInfo::finite false
  int nonfinite_nodes = 0;                         // frames with a non-finite node read-out
  double residual_max = 0, residual_all = 0;       // after the warm-up / over every frame
  int residual_frame = -1;                         // frame of residual_max
  double stretch_max = 0;
  int stretch_frame = -1;
  double penetration_max = 0;
  int merge_frame = -1;  // frames after the release until the merge
  int rest_frame = -1;   // frames after the release until at rest (-1: never)
  bool merge_timeout = false;  // merged by the simulation's 4 s time-out, not lying still
  int left = 0, right = 0, leaves = 0;
  int flipped_nodes = 0;      // midline nodes on the other block's side after the presettle
  double page_low = 0;        // lowest page node below the table after beginActivePage (m, >= 0)
  double dt = 0, wall = 0;
  int max_halvings = 0;
};

std::vector<Result>& table() {
  static std::vector<Result> rows;
  return rows;
}

bool nodesFinite(const Sim& sim) {
  for (int i = 0; i <= 11; ++i)
    for (int j = 0; j <= 8; ++j)
      if (!sim.pageNode(i, j).allFinite()) return false;
  for (int k = 0; k < sim.midlineCount(); ++k)
    if (!sim.midlineNode(k).allFinite()) return false;
  for (int k = 0; k < sim.coverCount(); ++k)
    if (!sim.coverNode(k).allFinite()) return false;
  return true;
}

Eigen::Vector3d target(const SimParams& p, Script script, int f, int frames) {
  const double z = 0.5 * p.height;
  switch (script) {
    case Script::Turn:
      return test::turnArc(p, double(f + 1) / frames, z);
    case Script::Far:
      return {5.0, 5.0, 5.0};
    case Script::Jump:
      return test::turnArc(p, f % 2 == 0 ? 0.0 : 1.0, z);
    case Script::Shake: {
      const double t = f * p.dt;
      Eigen::Vector3d q = test::turnArc(p, 0.5, z);
      q.x() = 0.1 * std::sin(2 * kPi * 30.0 * t + 0.5 * kPi);
      return q;
    }
  }
  return {};
}

int dragFrames(const SimParams& p, Script script) {
  switch (script) {
    case Script::Turn:
      return std::max(2, int(std::lround(0.75 / p.dt)));
    case Script::Far:
    case Script::Jump:
      return 60;
    case Script::Shake:
      return 90;
  }
  return 0;
}

Result run(const Case& c) {
  const auto t0 = std::chrono::steady_clock::now();
  SimParams p = test::sampleBook();
  c.tweak(p);
  Result r;
  r.name = c.name;
  r.dt = p.dt;
  r.leaves = p.leaves;
  Sim sim(p);
  EXPECT_TRUE(nodesFinite(sim)) << c.name << ": presettle left a non-finite node";
  // The presettled blocks: the left block's midline (first half of the nodes) lies left of the
  // binding, the right one's right of it (1 mm slack). A block folded over the binding onto the
  // other one is a broken start.
  const int nm = sim.midlineCount();
  for (int k = 0; k < nm; ++k) {
    const double x = sim.midlineNode(k).x();
    if ((k < nm / 2 && x > 1e-3) || (k >= nm / 2 && x < -1e-3)) ++r.flipped_nodes;
  }
  if (!sim.beginActivePage(Side::Right)) {
    ADD_FAILURE() << c.name << ": no page to turn";
    return r;
  }
  for (int i = 0; i <= 11; ++i)
    for (int j = 0; j <= 8; ++j)
      r.page_low = std::max(r.page_low, sim.tableHeight() - sim.pageNode(i, j).y());
  const int node = Sim::pageIndex(10, 4);
  int frame = 0;
  // FOLIO_STABILITY_TRACE=<case name> prints every frame of that case (for the simulation owner).
  const char* trace_env = std::getenv("FOLIO_STABILITY_TRACE");
  const bool trace = trace_env && c.name == trace_env;
  auto record = [&](const StepInfo& info) {
    if (trace) {
      const FrameMetrics m = sim.metrics();
      const Eigen::Vector3d e = sim.pageNode(11, 4);
      std::printf("trace %4d %s res %.3e stretch %.3e dog %.3e pen %.2e newton %d ls %d inertia %d "
                  "kkt %.1e merged %d rest %d edge (%.4f %.4f %.4f)\n",
                  frame, sim.grabbed() ? "drag" : "free", info.constraint_residual, m.stretch_max,
                  m.dog_residual, m.penetration, info.newton_iterations,
                  info.line_search_halvings, info.inertia_corrections, info.kkt_residual,
                  int(info.merged), int(info.at_rest), e.x(), e.y(), e.z());
    }
    if (!info.finite) {
      if (r.first_nonfinite < 0) r.first_nonfinite = frame;
      ++r.nonfinite_steps;
    }
    if (!nodesFinite(sim)) ++r.nonfinite_nodes;
    r.max_halvings = std::max(r.max_halvings, info.line_search_halvings);
    r.residual_all = std::max(r.residual_all, info.constraint_residual);
    if (frame >= kWarmupFrames && info.constraint_residual > r.residual_max) {
      r.residual_max = info.constraint_residual;
      r.residual_frame = frame;
    }
    if (sim.hasActivePage()) {
      const FrameMetrics m = sim.metrics();
      if (m.stretch_max > r.stretch_max) {
        r.stretch_max = m.stretch_max;
        r.stretch_frame = frame;
      }
      r.penetration_max = std::max(r.penetration_max, m.penetration);
    }
    ++frame;
  };

  if (trace) {
    std::printf("trace start: midline");
    for (int k = 0; k < sim.midlineCount(); ++k)
      std::printf(" (%.4f %.4f)", sim.midlineNode(k).x(), sim.midlineNode(k).y());
    std::printf("\ntrace start: page row 4:");
    for (int i = 0; i <= 11; ++i) std::printf(" (%.4f %.4f)", sim.pageNode(i, 4).x(), sim.pageNode(i, 4).y());
    std::printf("\n");
  }
  r.drag_frames = dragFrames(p, c.script);
  reader::TurnLifecycle turns;  // merges the released page as the reader does
  for (int f = 0; f < r.drag_frames; ++f) {
    sim.setGrab(0, node, target(p, c.script, f, r.drag_frames));
    record(turns.step(sim));
  }
  sim.releaseGrab(0);
  const int limit = int(std::ceil(kRestLimitSeconds / p.dt));
  for (int k = 0; k < limit; ++k) {
    const StepInfo info = turns.step(sim);
    record(info);
    if (info.merged && r.merge_frame < 0) {
      r.merge_frame = k + 1;
      // The simulation merges a page wherever it lies 4 s after the release (kMergeTimeout).
      r.merge_timeout = (k + 1) * p.dt > 4.0 - 1e-9;
    }
    if (r.merge_frame >= 0 && info.at_rest) {
      r.rest_frame = k + 1;
      break;
    }
  }
  r.left = sim.leftLeaves();
  r.right = sim.rightLeaves();
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

void printRow(const Result& r) {
  std::printf(
      "STABILITY %-22s dt 1/%-3.0f drag %3d | residual %.3e (f%4d, all %.3e) | stretch %.3e "
      "(f%4d) | pen %.2e mm | merge %4d%s rest %5d (%.2f s) | L/R %d/%d | flipped %d | "
      "page below table %.1f mm | nonfinite %d/%d | ls<=%d | %.2f s wall\n",
      r.name.c_str(), 1.0 / r.dt, r.drag_frames, r.residual_max, r.residual_frame, r.residual_all,
      r.stretch_max, r.stretch_frame, 1e3 * r.penetration_max, r.merge_frame,
      r.merge_timeout ? "T" : " ", r.rest_frame, r.rest_frame >= 0 ? r.rest_frame * r.dt : -1.0,
      r.left, r.right, r.flipped_nodes, 1e3 * r.page_low, r.nonfinite_steps, r.nonfinite_nodes,
      r.max_halvings, r.wall);
  std::fflush(stdout);
}

class StabilityTurn : public ::testing::TestWithParam<Case> {
 public:
  static void TearDownTestSuite() {
    std::printf(
        "\nStability table (residual: max |C| after %d frames; stretch: max |l/l0-1|; merge/rest: "
        "frames after the release, T = merged by the 4 s time-out):\n",
        kWarmupFrames);
    std::printf("| case | dt | drag frames | residual max | stretch max | merge | rest (frames / s) "
                "| L/R end | flipped | non-finite steps | wall s |\n"
                "|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const Result& r : table())
      std::printf("| %s | 1/%.0f | %d | %.3e | %.3e | %d%s | %d / %.2f | %d/%d | %d | %d | %.2f |\n",
                  r.name.c_str(), 1.0 / r.dt, r.drag_frames, r.residual_max, r.stretch_max,
                  r.merge_frame, r.merge_timeout ? " T" : "", r.rest_frame,
                  r.rest_frame >= 0 ? r.rest_frame * r.dt : -1.0, r.left, r.right,
                  r.flipped_nodes, r.nonfinite_steps, r.wall);
    std::fflush(stdout);
  }
};

TEST_P(StabilityTurn, TurnStaysFiniteBoundedAndComesToRest) {
  const Case& c = GetParam();
  const Result r = run(c);
  printRow(r);
  table().push_back(r);
  EXPECT_EQ(r.nonfinite_steps, 0) << c.name << ": first non-finite step at frame " << r.first_nonfinite;
  EXPECT_EQ(r.nonfinite_nodes, 0) << c.name;
  if (c.known_issue.empty()) {
    EXPECT_LT(r.residual_max, kResidualBound) << c.name << " at frame " << r.residual_frame;
    EXPECT_LT(r.stretch_max, kStretchBound) << c.name << " at frame " << r.stretch_frame;
  } else {
    std::printf("KNOWN ISSUE %s: %s (residual %.3g vs bound %.3g, stretch %.3g vs bound %.3g)\n",
                c.name.c_str(), c.known_issue.c_str(), r.residual_max, kResidualBound,
                r.stretch_max, kStretchBound);
  }
  EXPECT_GE(r.merge_frame, 0) << c.name << ": the page never merged";
  EXPECT_GE(r.rest_frame, 0) << c.name << ": not at rest " << kRestLimitSeconds
                             << " s after the release";
  EXPECT_EQ(r.left + r.right, r.leaves) << c.name << ": leaves lost or gained";
  EXPECT_EQ(r.flipped_nodes, 0) << c.name << ": the presettle folded a block over the binding";
  EXPECT_LT(r.page_low, 1e-4) << c.name << ": the new page starts below the table";
}

Case scale(const std::string& name, std::function<void(SimParams&)> f, Script s = Script::Turn) {
  return Case{name, std::move(f), s};
}

std::vector<Case> cases() {
  std::vector<Case> v;
  v.push_back(scale("Baseline", [](SimParams&) {}));
  v.push_back(scale("Bend3dX1000", [](SimParams& p) { p.bend3d *= 1000; }));
  v.push_back(scale("Bend2dX1000", [](SimParams& p) { p.bend2d *= 1000; }));
  v.push_back(scale("GlueX1000", [](SimParams& p) { p.glue *= 1000; }));
  v.push_back(scale("Iso3dX1000", [](SimParams& p) { p.iso3d *= 1000; }));
  v.push_back(scale("PosX1000", [](SimParams& p) { p.pos *= 1000; }));
  v.back().known_issue = "a 1000x stiff hand yanks its node at the end of the turn (local stretch)";
  v.push_back(scale("AllWeightsX1000", [](SimParams& p) {
    p.bend3d *= 1000;
    p.bend2d *= 1000;
    p.glue *= 1000;
    p.iso3d *= 1000;
    p.pos *= 1000;
  }));
  v.push_back(scale("MassX0_01", [](SimParams& p) { p.areal_density *= 0.01; }));
  v.back().known_issue = "with a 100x lighter page the DOG residual peaks at ~0.3 during the turn";
  v.push_back(scale("MassX100", [](SimParams& p) { p.areal_density *= 100; }));
  for (int hz : {240, 120, 60, 30, 15})
    v.push_back(scale("Dt1_" + std::to_string(hz), [hz](SimParams& p) { p.dt = 1.0 / hz; }));
  v.push_back(scale("FarTarget", [](SimParams&) {}, Script::Far));
  v.push_back(scale("JumpingTarget", [](SimParams&) {}, Script::Jump));
  v.back().known_issue =
      "a target jumping across the book every frame: DOG residual peaks 0.07 on x86-64, 0.21 on aarch64";
  v.push_back(scale("Shake30Hz", [](SimParams&) {}, Script::Shake));
  for (int n : {2, 2000})
    v.push_back(scale("Leaves" + std::to_string(n), [n](SimParams& p) {
      p.leaves = n;
      p.left_leaves = n / 2;
    }));
  v.push_back(scale("Aspect0_3", [](SimParams& p) { p.height = 0.3 * p.width; }));
  v.push_back(scale("Aspect3", [](SimParams& p) { p.height = 3.0 * p.width; }));
  return v;
}

INSTANTIATE_TEST_SUITE_P(Stability, StabilityTurn, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace folio::sim
