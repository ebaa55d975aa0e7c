// The frame loop with page decodes on the worker: after a turn into pages whose decodes have not
// finished the book is at rest but the loop stays busy (its view is incomplete), frames return
// without them, and the frame that finds them finished redraws the whole view; then the loop
// rests. The decoder is gated by the test (support/decode_gate.h): nothing depends on timing.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>

#include "book/book_file.h"
#include "image/image.h"
#include "input/gesture_driver.h"
#include "input/touch_source.h"
#include "mesh/book_mesh.h"
#include "platform/headless/headless_display.h"
#include "reader/frame_loop.h"
#include "reader/reader.h"
#include "render/page_decoder.h"
#include "render/renderer.h"
#include "sim/simulation.h"
#include "support/decode_gate.h"

namespace folio::reader {
namespace {

TEST(FrameLoop, RedrawsWhenAPageInViewArrives) {
  std::unique_ptr<platform::HeadlessDisplay> display;
  try {
    display = platform::HeadlessDisplay::open(96, 72);
  } catch (const platform::NoDisplayError& e) {
    GTEST_SKIP() << "EGL surfaceless is unavailable: " << e.what();
  }
  test::DecodeGate gate;
  gate.set(true);

  const auto scene = book::parseSceneText("[book]\nleaves = 8\nopen_at_leaf = 4\n", "arrive.ini");
  auto sim = sim::createSimulation(scene);
  mesh::BookMesh mesh(*sim);
  render::RendererOptions ro;
  ro.width = display->width();
  ro.height = display->height();
  const auto dir = std::filesystem::temp_directory_path() / "folio_frame_loop_decodes";
  std::filesystem::create_directories(dir);
  for (int i = 0; i < 16; ++i) {
    const std::string path = (dir / ("p" + std::to_string(i) + ".png")).string();
    writePng(path, Image{6, 8, 3, std::vector<std::uint8_t>(6 * 8 * 3, std::uint8_t(12 * i))});
    ro.pages.push_back({path, false});
  }
  ro.decode_thread = true;
  ro.decode = gate.fn();
  display->beginFrame();
  render::Renderer renderer(ro, mesh);  // waits for the opening's pages (the gate is open)
  const view::Camera camera = input::GestureDriver::flatSpreadCamera(*sim, float(ro.width) / float(ro.height));
  ReaderOptions rdo;
  rdo.gestures.screen_width_px = ro.width;
  rdo.gestures.screen_height_px = ro.height;
  Reader reader(*sim, camera, rdo);
  FrameLoopOptions fo;
  fo.step_ms = sim->params().dt * 1e3;
  FrameLoop loop(reader, *sim, mesh, renderer, *display, camera, fo);
  input::ReplayTouchSource none({});
  double now = 0.0;
  for (int f = 0; f < 10 && (f == 0 || loop.busy()); ++f, now += fo.step_ms) loop.frame(now, none);
  ASSERT_FALSE(loop.busy());

  gate.set(false);  // from here no decode finishes
  input::TouchEvent key;
  key.kind = input::TouchKind::KeyForward;
  key.t_ms = now;
  input::ReplayTouchSource keys({key});
  bool moved = true;
  for (int f = 0; f < 2000 && moved; ++f, now += fo.step_ms) {
    moved = loop.frame(now, keys).changed || reader.busy();
    gate.beat();
  }
  ASSERT_EQ(sim->leftLeaves(), 5);
  ASSERT_FALSE(reader.busy());
  // The right block's top leaf's verso (seen through it) was never decoded: still awaited.
  EXPECT_TRUE(renderer.viewIncomplete());
  EXPECT_TRUE(loop.busy()) << "at rest with a page in view missing, the loop must not sleep";
  const FrameResult waiting = loop.frame(now, keys);  // returns without the page
  now += fo.step_ms;
  EXPECT_FALSE(waiting.drawn);

  gate.set(true);
  for (int k = 0; k < 100 && renderer.decoding(); ++k) renderer.waitForDecode(100.0);
  int redraws = 0;
  for (int f = 0; f < 20 && loop.busy(); ++f, now += fo.step_ms) {
    const FrameResult r = loop.frame(now, keys);
    if (r.drawn) {
      ++redraws;
      EXPECT_EQ(r.region.w, ro.width);  // the whole view
      EXPECT_EQ(r.region.h, ro.height);
    }
    for (int k = 0; k < 100 && renderer.decoding(); ++k) renderer.waitForDecode(100.0);
  }
  EXPECT_GE(redraws, 1);
  EXPECT_FALSE(renderer.viewIncomplete());
  EXPECT_FALSE(loop.busy());
}

}  // namespace
}  // namespace folio::reader
