// The frame loop on a slow device: with max_steps_per_frame it steps once per frame time that
// passed, so a key's turn takes the same wall time at 10 frames a second as at 60, and a frame
// after a rest takes one step whatever time passed; without catching up the same turn happens,
// slower (the synthesized turn runs on the simulation's clock). Headless display (EGL surfaceless).
#include <gtest/gtest.h>

#include <memory>

#include "book/book_file.h"
#include "input/gesture_driver.h"
#include "input/touch_source.h"
#include "mesh/book_mesh.h"
#include "platform/headless/headless_display.h"
#include "reader/frame_loop.h"
#include "reader/reader.h"
#include "render/renderer.h"
#include "sim/simulation.h"

namespace folio::reader {
namespace {

struct TurnTiming {
  double merged_at_ms = -1.0;  // wall time of the frame that merged the turned page
  int steps = 0;               // steps up to and including that frame
  int frames = 0;
  int first_steps = 0;         // steps of the first frame after the key (the book was at rest)
  int left_leaves = 0;
};

// A page key at t = 0 on a book at rest, frames every frame_ms of wall time.
TurnTiming runKeyTurn(platform::HeadlessDisplay& display, double frame_ms, int max_steps) {
  const auto scene = book::parseSceneText("[book]\nleaves = 8\nopen_at_leaf = 4\n", "catch-up.ini");
  auto sim = sim::createSimulation(scene);
  mesh::BookMesh mesh(*sim);
  render::RendererOptions ro;
  ro.width = display.width();
  ro.height = display.height();
  for (int i = 0; i < 16; ++i) ro.pages.push_back({"", true});  // placeholders: no files needed
  ro.warn = [](const std::string&) {};
  display.beginFrame();
  render::Renderer renderer(ro, mesh);
  const float aspect = float(ro.width) / float(ro.height);
  const view::Camera camera = input::GestureDriver::flatSpreadCamera(*sim, aspect);
  ReaderOptions rdo;
  rdo.gestures.screen_width_px = ro.width;
  rdo.gestures.screen_height_px = ro.height;
  Reader reader(*sim, camera, rdo);
  FrameLoopOptions fo;
  fo.step_ms = sim->params().dt * 1e3;
  fo.max_steps_per_frame = max_steps;
  FrameLoop loop(reader, *sim, mesh, renderer, display, camera, fo);

  input::ReplayTouchSource none({});
  // The first frame and its still follower: the book at rest before the key.
  double now = -1000.0;
  while (loop.frame(now, none).changed || loop.busy()) now += 1000.0;
  input::TouchEvent key;
  key.kind = input::TouchKind::KeyForward;
  input::ReplayTouchSource keys({key});
  TurnTiming t;
  for (now = 0.0; now < 20000.0; now += frame_ms) {
    const FrameResult r = loop.frame(now, keys);
    if (t.frames == 0) t.first_steps = r.steps;
    ++t.frames;
    t.steps += r.steps;
    if (r.info.merged) {
      t.merged_at_ms = now;
      break;
    }
  }
  t.left_leaves = sim->leftLeaves();
  return t;
}

TEST(FrameLoop, SlowDeviceCatchesUpWithTheClock) {
  std::unique_ptr<platform::HeadlessDisplay> display;
  try {
    display = platform::HeadlessDisplay::open(96, 72);
  } catch (const platform::NoDisplayError& e) {
    GTEST_SKIP() << "EGL surfaceless is unavailable: " << e.what();
  }
  const double dt_ms = 1000.0 / 60.0;
  const TurnTiming fast = runKeyTurn(*display, dt_ms, 6);
  const TurnTiming slow = runKeyTurn(*display, 100.0, 6);         // 10 frames a second
  const TurnTiming lagging = runKeyTurn(*display, 100.0, 1);      // the same, one step a frame
  ASSERT_GT(fast.merged_at_ms, 0.0) << "the key did not turn the page at 60 frames a second";
  ASSERT_GT(slow.merged_at_ms, 0.0) << "the key did not turn the page at 10 frames a second";
  EXPECT_EQ(fast.left_leaves, 5);
  EXPECT_EQ(slow.left_leaves, 5);
  // At 60 frames a second each frame is one step; after the rest, the first slow frame too.
  EXPECT_EQ(fast.steps, fast.frames);
  EXPECT_EQ(slow.first_steps, 1);
  EXPECT_EQ(slow.steps, 1 + 6 * (slow.frames - 1));
  // The same turn: the same simulated time to the merge (within the steps' rounding), so the
  // same wall time (within a slow frame).
  EXPECT_NEAR(slow.steps, fast.steps, 6) << "slow " << slow.steps << " steps, fast " << fast.steps;
  EXPECT_NEAR(slow.merged_at_ms, fast.merged_at_ms, 100.0 + 6 * dt_ms)
      << "slow " << slow.merged_at_ms << " ms, fast " << fast.merged_at_ms << " ms";
  // One step a frame at 10 frames a second: the key's turn runs on the simulation's clock
  // (Reader), so it is the same turn, only slower: six times the wall time.
  ASSERT_GT(lagging.merged_at_ms, 0.0) << "the key did not turn the page at one step a frame";
  EXPECT_EQ(lagging.left_leaves, 5);
  EXPECT_NEAR(lagging.steps, fast.steps, 2);
  EXPECT_GT(lagging.merged_at_ms, 4.0 * fast.merged_at_ms) << "lagging " << lagging.merged_at_ms << " ms";
}

}  // namespace
}  // namespace folio::reader
