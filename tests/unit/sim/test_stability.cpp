// Stability of the product configuration (BookSim<float, 11, 8>, the sample book) under extreme
// parameters and hostile hands. Every case runs one scripted drag of the right block's top page,
// releases it and steps until the page has merged and the scene is at rest, then checks:
//   - every step finite (StepInfo::finite) and every node finite, every frame;
//   - the residual after the first kWarmupFrames frames, split by units: the DOG rows
//     (StepInfo::dog_residual, cosine differences) below kDogBound and the metric rows (binding,
//     fix, block segments; StepInfo::metric_residual, m) below kMetricBound;
//   - the page's max edge stretch |l/l0 - 1| (FrameMetrics::stretch_max) below kStretchBound;
//   - the page merges and the scene comes to rest within kRestLimitSeconds after the release;
//   - a turn script turns the page: it ends one leaf further left, merged lying on the block, not
//     by the simulation's 4 s time-out; unless the page is too stiff for its weight to bend it
//     (gravity number below kStandsBelow), which must not turn: it stands, as a card would; or
//     the hand too weak to lift it (hand number below kHandLiftsAbove), which must not turn either;
//   - no leaf is lost; the presettled blocks each stay on their side of the binding and the new page
//     starts above the table.
// The knobs are swept alone from the default (weights x0.1 .. x1e4, mass x0.01 .. x100, dt 1/240 ..
// 1/15). A case with a known issue prints the checks its note names (KNOWN ISSUE, with the figure)
// and asserts them neither way; every other check of that case is asserted as for any case. No
// case is asserted to fail: a figure near a bound differs between architectures (x86-64,
// qemu-aarch64, qemu-arm), so a bound is asserted only where every one of them passes it with a
// margin.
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
#include "support/knife_edge.h"
#include "support/scenes.h"

namespace folio::sim {
namespace stability_test {  // its own: the test binary compiles its files together
namespace {

using Sim = BookSim<float, 11, 8>;

// The rows have two units: the DOG rows are cosine differences (dimensionless), the binding, fix
// and block segment rows are lengths (m). One bound over both compared metres with cosines.
constexpr double kDogBound = 0.2;
constexpr double kMetricBound = 1e-3;  // m
constexpr double kStretchBound = 0.5;
constexpr double kRestLimitSeconds = 20.0;  // simulated, after the release
constexpr int kWarmupFrames = 3;            // frames after beginActivePage not in the residual max
// A sheet whose weight cannot bend it stands where the hand left it, as a card does: its gravity
// number q W^3 / B (areal weight q, width W, bending stiffness B; the clamped sheet's alpha) below
// this, a turn case is asserted not to turn. Today's cases are 0.0011 .. 1110, the default 11.
constexpr double kStandsBelow = 0.5;
// A hand too weak to lift the page: the grab's spring (2 pos held, N/m) pulls at a lag of a page
// width W with this many of the held leaves' weights at most (the hand number 2 pos W / (m g)),
// and a rigid page held near its fore-edge already needs about 0.55 of its weight to rise about
// the binding (half its weight at half the width, held at 0.9 W). Below this a turn case is
// asserted not to turn. Today's cases are 0.12 .. 1.2e5, the default 12.
constexpr double kHandLiftsAbove = 0.5;
constexpr double kPi = 3.14159265358979323846;

enum class Script { Turn, Far, Jump, Shake };

struct Case {
  std::string name;
  std::function<void(SimParams&)> tweak;
  Script script = Script::Turn;
  // The drag should turn the page: it ends one leaf further left, merged lying on the block (not by
  // the 4 s time-out).
  bool turns = false;
  // Non-empty: a known open defect. The checks it names are printed, not asserted either way;
  // everything else is asserted as for any case.
  std::string known_issue = {};
  // The book before the tweak; empty: the 200-leaf reference paperback (test::sampleBook).
  std::function<SimParams()> book = {};
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

struct Result {
  std::string name;
  int drag_frames = 0;
  int nonfinite_steps = 0, first_nonfinite = -1;  // StepInfo::finite false
  int nonfinite_nodes = 0;                         // frames with a non-finite node read-out
  double residual_max = 0, residual_all = 0;       // after the warm-up / over every frame
  double dog_max = 0, metric_max = 0;              // the same split by units, after the warm-up
  int residual_frame = -1;                         // frame of residual_max
  double stretch_max = 0;
  int stretch_frame = -1;
  double penetration_max = 0;
  int merge_frame = -1;  // frames after the release until the merge
  int rest_frame = -1;   // frames after the release until at rest (-1: never)
  bool merge_timeout = false;  // merged by the simulation's 4 s time-out, not lying still
  bool turned = false;         // ended one leaf further left
  int left = 0, right = 0, leaves = 0;
  int flipped_nodes = 0;      // midline nodes on the other block's side after the presettle
  double page_low = 0;        // lowest page node below the table after beginActivePage (m, >= 0)
  double dt = 0, wall = 0;
  int max_halvings = 0;
  double gravity_number = 0;  // q W^3 / B of the case's page (kStandsBelow)
  double hand_number = 0;     // 2 pos W / (m g) of the case's hand and leaf (kHandLiftsAbove)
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
  SimParams p = c.book ? c.book() : test::sampleBook();
  c.tweak(p);
  test::applyKnifeEdgePerturbation(p);  // scripts/knife-edges.sh; none in the test command
  Result r;
  r.name = c.name;
  int left0 = 0;
  r.dt = p.dt;
  r.leaves = p.leaves;
  r.gravity_number = p.areal_density * p.gravity * p.width * p.width * p.width / p.bend3d;
  r.hand_number = 2 * p.pos * p.width / (p.areal_density * p.width * p.height * p.gravity);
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
  left0 = sim.leftLeaves();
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
      std::printf("trace %4d %s res %.3e metric %.2e stretch %.3e dog %.3e pen %.2e newton %d ls %d inertia %d "
                  "kkt %.1e corr %d merged %d rest %d edge (%.4f %.4f %.4f)\n",
                  frame, sim.grabbed() ? "drag" : "free", info.constraint_residual, info.metric_residual, m.stretch_max,
                  m.dog_residual, m.penetration, info.newton_iterations,
                  info.line_search_halvings, info.inertia_corrections, info.kkt_residual, info.corrections,
                  int(info.merged), int(info.at_rest), e.x(), e.y(), e.z());
    }
    if (!info.finite) {
      if (r.first_nonfinite < 0) r.first_nonfinite = frame;
      ++r.nonfinite_steps;
    }
    if (!nodesFinite(sim)) ++r.nonfinite_nodes;
    r.max_halvings = std::max(r.max_halvings, info.line_search_halvings);
    r.residual_all = std::max(r.residual_all, info.constraint_residual);
    if (frame >= kWarmupFrames) {
      r.dog_max = std::max(r.dog_max, info.dog_residual);
      r.metric_max = std::max(r.metric_max, info.metric_residual);
    }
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
  r.turned = r.left == left0 + 1;
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

void printRow(const Result& r) {
  std::printf(
      "STABILITY %-22s dt 1/%-3.0f drag %3d | dog %.3e metric %.2e m | residual %.3e (f%4d, all %.3e) | stretch %.3e "
      "(f%4d) | pen %.2e mm | merge %4d%s rest %5d (%.2f s) | L/R %d/%d | flipped %d | "
      "page below table %.1f mm | nonfinite %d/%d | ls<=%d | %.2f s wall\n",
      r.name.c_str(), 1.0 / r.dt, r.drag_frames, r.dog_max, r.metric_max, r.residual_max, r.residual_frame, r.residual_all,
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
  // Each check a case can break; a known issue prints the ones its note names and asserts the
  // rest.
  const bool stands = r.gravity_number < kStandsBelow;
  const bool weak = r.hand_number < kHandLiftsAbove;
  struct Check {
    const char* what;
    bool ok;
    double value, bound;
  };
  const Check checks[] = {
      {"dog residual", r.dog_max < kDogBound, r.dog_max, kDogBound},
      {"metric residual (m)", r.metric_max < kMetricBound, r.metric_max, kMetricBound},
      {"stretch", r.stretch_max < kStretchBound, r.stretch_max, kStretchBound},
      {"not turned", !c.turns || stands || weak || r.turned, double(r.left), double(r.left)},
      {"no time-out", !c.turns || stands || !r.merge_timeout, double(r.merge_frame), 4.0 / r.dt},
      {"stands", !c.turns || !stands || !r.turned, r.gravity_number, kStandsBelow},
      {"hand too weak", !c.turns || !weak || !r.turned, r.hand_number, kHandLiftsAbove},
  };
  for (const Check& k : checks) {
    const bool known = !c.known_issue.empty() && c.known_issue.find(k.what) != std::string::npos;
    if (known) {
      std::printf("KNOWN ISSUE %s: %s %.3g (bound %.3g) %s: %s\n", c.name.c_str(), k.what,
                  k.value, k.bound, k.ok ? "passes here" : "fails here", c.known_issue.c_str());
    } else {
      EXPECT_TRUE(k.ok) << c.name << ": " << k.what << " " << k.value << " (bound " << k.bound
                        << ")";
    }
  }
  EXPECT_GE(r.merge_frame, 0) << c.name << ": the page never merged";
  EXPECT_GE(r.rest_frame, 0) << c.name << ": not at rest " << kRestLimitSeconds
                             << " s after the release";
  EXPECT_EQ(r.left + r.right, r.leaves) << c.name << ": leaves lost or gained";
  EXPECT_EQ(r.flipped_nodes, 0) << c.name << ": the presettle folded a block over the binding";
  EXPECT_LT(r.page_low, 1e-4) << c.name << ": the new page starts below the table";
}


Case turn(const std::string& name, std::function<void(SimParams&)> f) {
  Case c{name, std::move(f), Script::Turn};
  c.turns = true;
  return c;
}

// Each knob swept alone from the default: every weight x0.1 .. x1e4, the paper's mass x0.01 .. x100,
// dt 1/240 .. 1/15, plus hostile hands and extreme books.
std::vector<Case> cases() {
  std::vector<Case> v;
  v.push_back(turn("Baseline", [](SimParams&) {}));
  struct Weight {
    const char* name;
    double SimParams::*w;
  };
  const Weight weights[] = {{"Bend3d", &SimParams::bend3d}, {"Bend2d", &SimParams::bend2d},
                            {"Glue", &SimParams::glue},     {"Iso3d", &SimParams::iso3d},
                            {"Pos", &SimParams::pos}};
  for (const Weight& w : weights)
    for (const auto& [tag, f] : {std::pair<const char*, double>{"X0_1", 0.1}, {"X1000", 1e3}, {"X1e4", 1e4}}) {
      auto member = w.w;
      const double factor = f;
      v.push_back(turn(std::string(w.name) + tag, [member, factor](SimParams& p) { p.*member *= factor; }));
    }
  v.push_back(turn("AllWeightsX1000", [](SimParams& p) {
    p.bend3d *= 1000;
    p.bend2d *= 1000;
    p.glue *= 1000;
    p.iso3d *= 1000;
    p.pos *= 1000;
  }));
  for (const auto& [tag, f] : {std::pair<const char*, double>{"MassX0_01", 0.01}, {"MassX0_1", 0.1}, {"MassX100", 100.0}}) {
    const double factor = f;
    v.push_back(turn(tag, [factor](SimParams& p) { p.areal_density *= factor; }));
    // As a book file's grammage does it (deriveParams: the hand's weight is per unit mass).
    v.push_back(turn(std::string(tag) + "WithHand", [factor](SimParams& p) {
      p.areal_density *= factor;
      p.pos *= factor;
    }));
  }
  for (int hz : {240, 120, 60, 30, 15})
    v.push_back(turn("Dt1_" + std::to_string(hz), [hz](SimParams& p) { p.dt = 1.0 / hz; }));
  v.push_back(Case{"FarTarget", [](SimParams&) {}, Script::Far});
  v.push_back(Case{"JumpingTarget", [](SimParams&) {}, Script::Jump});
  v.push_back(Case{"Shake30Hz", [](SimParams&) {}, Script::Shake});
  for (int n : {2, 2000})
    v.push_back(turn("Leaves" + std::to_string(n), [n](SimParams& p) {
      p.leaves = n;
      p.left_leaves = n / 2;
    }));
  // Books over the book file's range (1..5000 leaves; Leaves2 above is the 2-leaf one) and the
  // bundled 24-leaf sample book read through the book file reader: the default turn and the 1000x
  // glue. (Book1LeafGlueX1000 was dog residual 0.48, stretch 4.2, 29 mm deep: the empty cover
  // stood up on a token glue and the hand pulled the page through it.)
  const std::pair<const char*, std::function<SimParams()>> books[] = {
      {"Book1Leaf", [] { return test::paperbackWithLeaves(1); }},
      {"SampleBook", [] { return test::sampleBookFile(); }},
      {"Book5000Leaves", [] { return test::paperbackWithLeaves(5000); }},
  };
  for (const auto& [name, book] : books) {
    Case base = turn(std::string(name) + "Baseline", [](SimParams&) {});
    base.book = book;
    v.push_back(base);
    // Not the 5000-leaf book: it merges only by the 4 s time-out there (the 1000x glue stands
    // each block's first midline segment up, its top surface 0.24 m off rises from the gutter
    // at 78 degrees and the released page leans on it upright, in double too), a known issue
    // that would cost 4 s of emulated time a run to print.
    if (std::string(name) == "Book5000Leaves") continue;
    Case glue = turn(std::string(name) + "GlueX1000", [](SimParams& p) { p.glue *= 1e3; });
    glue.book = book;
    v.push_back(glue);
  }
  // The projected corrections (SimParams::project_corrections) under a solve that is refined less
  // than the default's 1e-6: the Newton corrections left these two cases crushed (DOG residual
  // 0.48 and 0.90 at 1e-5, 0.9 at 1e-4; the default passes only by its rounding).
  for (const auto& [tag, tol] : {std::pair<const char*, double>{"1e_5", 1e-5}, {"5e_5", 5e-5}, {"1e_4", 1e-4}}) {
    const double tolerance = tol;
    auto projected = [tolerance](SimParams& p) {
      p.project_corrections = true;
      p.kkt_tolerance = tolerance;
    };
    v.push_back(Case{std::string("JumpingTargetProjectedKkt") + tag, projected, Script::Jump});
    Case glue = turn(std::string("SampleBookGlueX1000ProjectedKkt") + tag, [projected](SimParams& p) {
      p.glue *= 1e3;
      projected(p);
    });
    glue.book = [] { return test::sampleBookFile(); };
    v.push_back(glue);
  }
  v.push_back(turn("Aspect0_3", [](SimParams& p) { p.height = 0.3 * p.width; }));
  v.push_back(turn("Aspect3", [](SimParams& p) { p.height = 3.0 * p.width; }));
  // Open defects (float, one Newton step plus the corrections); each note names the checks it
  // leaves unasserted. Figures: x86-64 / qemu-aarch64.
  const std::pair<const char*, const char*> open[] = {
      {"Iso3dX1000", "not turned, merged only by the 4 s time-out (no time-out check): the page "
                     "stays upright after the release. One Newton step locks against a membrane "
                     "1000x stiffer: its rotation lengthens the edges at second order, which costs so much that the "
                     "step barely lifts the page (the fore-edge rose 48 mm in the sample turn, "
                     "double, no inertia correction); 30 iterations turn it"},
      {"Iso3dX1e4", "not turned, merged only by the 4 s time-out (no time-out check), as "
                    "Iso3dX1000"},
      {"PosX0_1", "not turned: a 10x weaker hand lags the arc and the page falls back"},
      {"PosX1000", "stretch 0.41 / 0.29: a hand as stiff as the membrane (1.7e3 N/m against "
                   "2e3) pulls its node out of the page at the end of the drag (too close to "
                   "the bound to assert)"},
      {"PosX1e4", "stretch 0.32 / 0.46: as PosX1000"},
      {"MassX0_1WithHand", "not turned, merged only by the 4 s time-out (no time-out check): "
                           "the light page (gravity number 1.1, near kStandsBelow) stays up "
                           "after the release"},
      {"Dt1_15", "not turned: 11 frames of drag at 1/15 s, the page falls back"},
      {"SampleBookGlueX1000", "not turned: the 24-leaf book at 1000x glue turns on x86-64, "
                              "qemu-aarch64 and qemu-arm but falls back in the NEON armhf build "
                              "(its DOG rows 1e-6 off there): the glue raises each block's first "
                              "segment upright, and the page's turn over it is marginal"},
  };
  for (const auto& [name, note] : open)
    for (Case& c : v)
      if (c.name == name) c.known_issue = note;
  // The projected variants assert the rows the projection restores; the lengths it does not.
  for (Case& c : v)
    if (c.name.rfind("SampleBookGlueX1000Projected", 0) == 0)
      c.known_issue = "not turned, as SampleBookGlueX1000; stretch 0.504 at 1e-5 in the report's "
                      "-march=native build (the page 7.6 mm into the thin left block; 0.049 on "
                      "portable x86-64): the projection restores the rows, not the edge lengths "
                      "after the collisions' push";
  return v;
}

INSTANTIATE_TEST_SUITE_P(Stability, StabilityTurn, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace stability_test
}  // namespace folio::sim
