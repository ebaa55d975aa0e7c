// The frame loop of touch events through the gesture driver into the simulation: no heap
// allocation in 1,000 frames after start-up, counted by the replaced operator new
// (tests/support/alloc_counter); and the gestures of the benchmark sequence a reader makes turn
// one leaf each.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "book/book_file.h"
#include "input/gesture_driver.h"
#include "reader/turn_lifecycle.h"
#include "sim/params.h"
#include "sim/simulation_probe.h"
#include "support/alloc_counter.h"
#include "support/knife_edge.h"

namespace folio {
namespace {

TEST(FrameLoop, ThousandFramesAllocateNothing) {
  const std::string dir = std::string(FOLIO_SOURCE_DIR);
  auto sim = sim::createSimulationProbe(book::loadSceneFile(dir + "/assets/sample/book.ini"));
  const view::Camera camera = input::GestureDriver::flatSpreadCamera(*sim, 1872.0f / 1404.0f);
  input::GestureDriver driver(*sim, camera);
  // Forward turn, reverse turn and a peek, one after the other (parsed before counting).
  std::vector<input::TouchEvent> events;
  double offset = 0;
  for (const char* g : {"/assets/sample/turn.gesture", "/tests/data/reverse.gesture",
                        "/tests/data/peek.gesture"}) {
    auto part = input::loadGestureFile(dir + g);
    for (auto e : part) {
      e.t_ms += offset;
      events.push_back(e);
    }
    offset = events.back().t_ms + 4000;  // time to fall, merge and rest
  }
  const double dt_ms = sim->params().dt * 1e3;
  const int left_before = sim->leftLeaves();
  std::size_t next = 0;
  int solved = 0, with_page = 0;
  const long before = test::allocationCount();
  reader::TurnLifecycle turns;
  for (int f = 0; f < 1000; ++f) {
    while (next < events.size() && events[next].t_ms <= f * dt_ms) driver.apply(events[next++]);
    driver.follow();
    const sim::StepInfo info = turns.step(*sim);
    solved += info.solved;
    with_page += sim->metrics().has_page;
  }
  EXPECT_EQ(test::allocationCount() - before, 0);
  // The loop did real work: all three gestures were applied and pages were simulated.
  EXPECT_EQ(next, events.size());
  EXPECT_GT(with_page, 150);
  EXPECT_GT(solved, 200);
  EXPECT_EQ(sim->leftLeaves(), left_before);  // +1 forward, -1 reverse, 0 peek
}

// The benchmark's book with a finger driving it, and the events of tests/data/bench.gesture from
// t0_ms to t1_ms, moved to start at 0.
struct BenchGesture {
  std::unique_ptr<sim::SimulationProbe> sim;
  input::GestureDriver driver;
  std::vector<input::TouchEvent> events;

  BenchGesture(double t0_ms, double t1_ms)
      : BenchGesture(t0_ms, t1_ms,
                     book::loadSceneFile(std::string(FOLIO_SOURCE_DIR) + "/tests/data/bench_book.ini")) {}
  BenchGesture(double t0_ms, double t1_ms, const book::SceneSpec& spec)
      : BenchGesture(t0_ms, t1_ms, sim::deriveParams(spec)) {}
  BenchGesture(double t0_ms, double t1_ms, const sim::SimParams& params)
      : sim(sim::createSimulationProbe(params)),
        driver(*sim, input::GestureDriver::flatSpreadCamera(*sim, 1872.0f / 1404.0f)) {
    for (auto e : input::loadGestureFile(std::string(FOLIO_SOURCE_DIR) + "/tests/data/bench.gesture"))
      if (e.t_ms >= t0_ms && e.t_ms <= t1_ms) {
        e.t_ms -= t0_ms;
        events.push_back(e);
      }
  }
};

// The page's nodes, numbered i (gridY + 1) + j, into out (sized to fit).
void copyPageNodes(const sim::SimulationProbe& sim, std::vector<Eigen::Vector3d>& out) {
  const int nx = sim.gridX(), ny = sim.gridY();
  for (int i = 0; i <= nx; ++i)
    for (int j = 0; j <= ny; ++j) out[i * (ny + 1) + j] = sim.pageNode(i, j);
}

// One gesture of the benchmark (BenchGesture); runs until the page has merged or 5 s after the
// last event. Returns how many leaves the left block gained (a back-turn: -1).
int leavesTurnedBy(double t0_ms, double t1_ms) {
  BenchGesture g(t0_ms, t1_ms);
  EXPECT_GT(g.events.size(), 5u);
  const double dt_ms = g.sim->params().dt * 1e3;
  const int left_before = g.sim->leftLeaves();
  reader::TurnLifecycle turns;
  std::size_t next = 0;
  bool pressed = false;
  for (int f = 0; f * dt_ms < t1_ms - t0_ms + 5000; ++f) {
    while (next < g.events.size() && g.events[next].t_ms <= f * dt_ms) {
      g.driver.apply(g.events[next++]);
      pressed |= g.sim->grabbed();
    }
    g.driver.follow();
    if (turns.step(*g.sim).merged) break;
  }
  EXPECT_TRUE(pressed) << "the finger took no page";
  EXPECT_FALSE(g.sim->hasActivePage()) << "the page never came to rest";
  return g.sim->leftLeaves() - left_before;
}

TEST(BenchGestures, FlickBackTurnsOneLeaf) {
  // 150 ms from the left block's fore-edge to the right (1.6 m/s across the book): the page
  // lags the hand (let go at once, it fell back onto the left block); thrown, it turns.
  EXPECT_EQ(leavesTurnedBy(10300, 10450), -1);
}

TEST(BenchGestures, FarCornerBackTurnTurnsOneLeaf) {
  // Taken at the far corner of the left block, dragged back across the book to the right.
  EXPECT_EQ(leavesTurnedBy(2200, 3000), -1);
}

// The benchmark's peek: lifted off the right block, let go, it falls back onto it. Once its
// fore-edge has lain there a few frames (the landing), the page may still settle, but no node may
// turn back on its way by more than max_reversal (jitter: one Newton step falling through the
// block and the collisions pushing it back left nodes going 0.5-1 mm up and down every other
// frame: 1.19 mm back without the settling iterations), and the settling must die out: the last
// frame before the merge moves less than kLastMove.
void expectDroppedPageRests(int newton_iterations, book::Contact contact, double max_reversal) {
  constexpr double kLastMove = 0.05e-3;  // m
  book::SceneSpec spec = book::loadSceneFile(std::string(FOLIO_SOURCE_DIR) + "/tests/data/bench_book.ini");
  spec.sim.newton_iterations = newton_iterations;
  spec.sim.contact = contact;
  sim::SimParams params = sim::deriveParams(spec);
  test::applyKnifeEdgePerturbation(params);  // scripts/knife-edges.sh; none in the test command
  BenchGesture g(4300, 5700, params);
  auto& sim = g.sim;
  const double dt_ms = sim->params().dt * 1e3;
  const int nx = sim->gridX(), ny = sim->gridY(), nodes = (nx + 1) * (ny + 1);
  std::vector<Eigen::Vector3d> before(nodes), last_move(nodes, Eigen::Vector3d::Zero());
  reader::TurnLifecycle turns;
  std::size_t next = 0;
  int lying = 0, checked = 0;
  double reversal = 0, move = 0;
  for (int f = 0; f * dt_ms < 6000; ++f) {
    while (next < g.events.size() && g.events[next].t_ms <= f * dt_ms) g.driver.apply(g.events[next++]);
    g.driver.follow();
    if (!sim->hasActivePage()) continue;
    copyPageNodes(*sim, before);
    const sim::StepInfo info = turns.step(*sim);
    if (info.merged) break;
    lying = info.fore_edge_lying ? lying + 1 : 0;
    if (lying <= 5) continue;  // landing
    move = 0;
    for (int i = 0; i <= nx; ++i)
      for (int j = 0; j <= ny; ++j) {
        const int k = i * (ny + 1) + j;
        const Eigen::Vector3d d = sim->pageNode(i, j) - before[k];
        move = std::max(move, d.norm());
        // How far this frame's move goes back along the last frame's.
        if (checked > 0 && last_move[k].norm() > 0)
          reversal = std::max(reversal, -d.dot(last_move[k].normalized()));
        last_move[k] = d;
      }
    ++checked;
  }
  std::printf("dropped page, %d Newton iterations: %d frames lying, largest reversal %.4f mm, last "
              "frame's move %.4f mm\n",
              newton_iterations, checked, reversal * 1e3, move * 1e3);
  EXPECT_FALSE(sim->hasActivePage()) << "the page never merged";
  EXPECT_GE(checked, 5);
  EXPECT_LT(reversal, max_reversal) << "m back in a frame";
  EXPECT_LT(move, kLastMove) << "m in the last frame";
}

TEST(BenchGestures, PageDroppedOnItsBlockRestsWithoutJitter) {
  // Above the model's own rebound (0.09-0.12 mm solved to convergence, the test below), far below
  // the jitter (0.8-1.3 mm a frame). The bound was 0.02 mm while the settling iterations knew no
  // block: they passed it only by their count and rounding (3 corrections 0.001 mm, 2 corrections
  // 0.8-1.3 mm, 3 corrections with solves refined to 5e-6: 0.165 mm, last frame 0.056 mm). With
  // the block in them: 0.034-0.082 mm, last frame 0.011-0.019 mm, over solves refined to
  // 1e-6 .. 1e-4 (x86-64); with the block but without the settling iterations 0.153 mm, last
  // frame 0.077 mm.
  expectDroppedPageRests(1, book::Contact::Auto, 0.15e-3);
}

TEST(BenchGestures, PageDroppedOnItsBlockRestsWithTheContactsInTheStep) {
  // Three Newton iterations a frame (auto: the contacts inside the step). The landing bounces:
  // 0.07 mm back at 3 iterations, 0.09-0.12 mm at 5, 10 and 30 (the model's own rebound, not
  // the solver's), and then settles.
  expectDroppedPageRests(3, book::Contact::Auto, 0.25e-3);
}

TEST(BenchGestures, PageLyingStillOnItsBlockCostsOneIterationAFrame) {
  // The benchmark's peek again, stepped without the turn lifecycle, so the page is not merged:
  // after the reader would have merged it (kMergeTime lying), it lies still on its block, and
  // every frame must then stop after its one Newton iteration. While the settling corrections
  // tested each iteration's own move, which never fell below kSettleStep (the collisions lift
  // back the block's midline nodes that every iteration drops 3.5 mm, and the page over the
  // block's corner that it pulls 0.23 mm in), a page at rest cost 1 + 3 iterations a frame.
  // (Left lying longer than the reader ever leaves it, about 2 s, with solves refined less than
  // the default, the column next to the binding can fall back into its limit cycle: 0.16 mm.)
  constexpr int kCheckedFrames = 100;
  constexpr double kStillMove = 5e-6;  // m: half the settling test's
  book::SceneSpec spec = book::loadSceneFile(std::string(FOLIO_SOURCE_DIR) + "/tests/data/bench_book.ini");
  sim::SimParams params = sim::deriveParams(spec);
  test::applyKnifeEdgePerturbation(params);  // scripts/knife-edges.sh; none in the test command
  BenchGesture g(4300, 5700, params);
  auto& sim = g.sim;
  const double dt_ms = sim->params().dt * 1e3;
  const int merge_frames = int(std::ceil(reader::TurnLifecycle::kMergeTime / sim->params().dt));
  const int nodes = (sim->gridX() + 1) * (sim->gridY() + 1);
  std::vector<Eigen::Vector3d> before(nodes), after(nodes);
  std::size_t next = 0;
  int lying = 0, checked = 0, iterations = 0;
  double move = 0;
  for (int f = 0; checked < kCheckedFrames && f < 1000; ++f) {
    while (next < g.events.size() && g.events[next].t_ms <= f * dt_ms) g.driver.apply(g.events[next++]);
    g.driver.follow();
    ASSERT_TRUE(sim->hasActivePage());
    copyPageNodes(*sim, before);
    const sim::StepInfo info = sim->step();
    lying = info.fore_edge_lying && next == g.events.size() ? lying + 1 : 0;
    if (lying <= merge_frames) continue;
    copyPageNodes(*sim, after);
    for (int k = 0; k < nodes; ++k) move = std::max(move, (after[k] - before[k]).norm());
    iterations += info.newton_iterations;
    ++checked;
  }
  std::printf("page lying still: %d frames, largest move %.4f mm, %d Newton iterations\n", checked,
              move * 1e3, iterations);
  ASSERT_EQ(checked, kCheckedFrames) << "the page never lay on its block";
  EXPECT_LT(move, kStillMove) << "m in a frame";
  EXPECT_EQ(iterations, checked) << "Newton iterations";
}

}  // namespace
}  // namespace folio
