// No heap allocation in the frame loop: touch events through the gesture driver into the
// simulation, 1,000 frames after start-up, counted by the replaced operator new
// (tests/support/alloc_counter).
#include <gtest/gtest.h>

#include "book/book_file.h"
#include "input/gesture_driver.h"
#include "reader/turn_lifecycle.h"
#include "sim/simulation_probe.h"
#include "support/alloc_counter.h"

namespace folio {
namespace {

TEST(FrameLoop, ThousandFramesAllocateNothing) {
  const std::string dir = std::string(FOLIO_SOURCE_DIR);
  auto sim = sim::createSimulationProbe(book::loadSceneFile(dir + "/assets/sample/book.ini"));
  const view::Camera camera = input::GestureDriver::defaultCamera(*sim, 1872.0f / 1404.0f);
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

}  // namespace
}  // namespace folio
