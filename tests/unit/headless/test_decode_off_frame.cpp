// Page images decode off the frame path (render/page_decoder.h): with the decode thread, a frame
// whose page is still decoding returns at once and shows blank paper there; a later frame shows
// the page, and then the same picture as a renderer that decoded synchronously. At rest, the
// pages a turn either way would show are prefetched without any draw.
//
// The decoder is gated (it blocks until the test opens the gate), so nothing here depends on
// timing: a frame that waited for a decode would return only after the gate's patience
// (support/decode_gate.h: counted from the test's last beat, so a slow frame never opens it),
// with the decode done, which the first test catches.
#include <gtest/gtest.h>

#include <fstream>

#include "render/page_decoder.h"
#include "support/decode_gate.h"
#include "unit/headless/book_scene.h"

namespace folio {
namespace decode_off_frame_test {  // its own: the test binary compiles its files together
namespace {

using test::BookOnScreen;

constexpr int kLeaves = 8, kOpen = 4, kImages = 2 * kLeaves;

using Gate = test::DecodeGate;

render::RendererOptions threaded(Gate& gate) {
  render::RendererOptions o;
  o.decode_thread = true;
  o.decode = gate.fn();
  o.wait_for_opening = false;
  return o;
}

long differing(const std::vector<std::uint8_t>& x, const std::vector<std::uint8_t>& y) {
  long n = 0;
  for (std::size_t i = 0; i < x.size(); ++i) n += x[i] != y[i];
  return n;
}

// Waits for the worker without drawing (a loop at rest does the same).
void waitIdle(render::Renderer& r) {
  for (int k = 0; k < 1000 && r.decoding(); ++k) r.waitForDecode(100.0);
}

TEST(DecodeOffFrame, AFrameNeverWaitsForADecode) {
  FOLIO_OPEN_DISPLAY_OR_SKIP(d, 320, 240);
  const auto pages = test::makePages("off_frame", kImages);
  // The reference: every page decoded in the frame that needs it.
  BookOnScreen sync(*d, test::bookScene(kLeaves, kOpen), pages);
  sync.draw();
  const auto reference = d->frame();
  // All-blank pages: what a frame shows while nothing has been decoded.
  std::vector<render::PageSource> blank = pages;
  for (auto& p : blank) p.path.clear();
  BookOnScreen empty(*d, test::bookScene(kLeaves, kOpen), blank);
  empty.draw();
  const auto blank_frame = d->frame();
  ASSERT_GT(differing(reference, blank_frame), 1000);

  Gate gate;
  BookOnScreen b(*d, test::bookScene(kLeaves, kOpen), pages, false, threaded(gate));
  gate.beat();
  const int right = b.mesh->images().right_top;
  ASSERT_GE(right, 0);
  b.draw();  // the gate is shut: this returns only if the frame does not wait
  gate.beat();
  EXPECT_EQ(gate.finished(), 0) << "the frame waited for a decode";
  EXPECT_TRUE(b.renderer->decoding());
  EXPECT_TRUE(b.renderer->viewIncomplete());
  EXPECT_FALSE(b.renderer->cache().resident(right));
  EXPECT_EQ(b.renderer->cache().texture(right), b.renderer->cache().texture(-1));  // blank paper
  EXPECT_EQ(differing(d->frame(), blank_frame), 0);
  b.draw();  // still shut: another frame, still not waiting
  EXPECT_EQ(gate.finished(), 0);
  EXPECT_FALSE(b.renderer->pagesArrived(*b.mesh));

  gate.set(true);
  waitIdle(*b.renderer);
  EXPECT_GT(gate.finished(), 0);
  // A later frame finds the decodes finished: the view is redrawn with the pages, a few uploads
  // a frame, until it is the synchronous renderer's picture exactly.
  int frames = 0;
  for (; frames < 20 && (b.renderer->viewIncomplete() || frames == 0); ++frames) {
    b.draw();
    waitIdle(*b.renderer);
  }
  EXPECT_FALSE(b.renderer->viewIncomplete());
  EXPECT_TRUE(b.renderer->cache().resident(right));
  EXPECT_EQ(differing(d->frame(), reference), 0);
}

TEST(DecodeOffFrame, PrefetchesTheNextLeavesEitherWayAtRest) {
  FOLIO_OPEN_DISPLAY_OR_SKIP(d, 320, 240);
  Gate gate;
  gate.set(true);
  BookOnScreen b(*d, test::bookScene(kLeaves, kOpen), test::makePages("prefetch", kImages), false,
                 threaded(gate));
  const book::LeafImages& im = b.mesh->images();
  ASSERT_FALSE(b.renderer->cache().resident(im.right_top));  // nothing waited for at start-up
  // A loop at rest: prefetch and wait for the worker, no draw.
  for (int k = 0; k < 100; ++k) {
    const int up = b.renderer->prefetch(*b.mesh, 1);
    if (up == 0 && !b.renderer->decoding()) break;
    b.renderer->waitForDecode(100.0);
  }
  for (int page : im.ahead) {
    ASSERT_GE(page, 0);
    EXPECT_TRUE(b.renderer->cache().resident(page)) << "ahead page " << page;
  }
  // Forward: the right top leaf's verso and the recto under it; back: the left top leaf's
  // recto and the verso under it.
  EXPECT_TRUE(b.renderer->cache().resident(book::versoImage(kOpen)));
  EXPECT_TRUE(b.renderer->cache().resident(book::rectoImage(kOpen + 1)));
  EXPECT_TRUE(b.renderer->cache().resident(book::rectoImage(kOpen - 1)));
  EXPECT_TRUE(b.renderer->cache().resident(book::versoImage(kOpen - 2)));
  EXPECT_TRUE(b.renderer->cache().resident(im.right_top));
  EXPECT_TRUE(b.renderer->cache().resident(im.left_top));
}

// A broken file still warns once and shows the placeholder when decoded on the worker.
TEST(DecodeOffFrame, ABrokenPageWarnsOnceFromTheWorker) {
  FOLIO_OPEN_DISPLAY_OR_SKIP(d, 320, 240);
  auto pages = test::makePages("broken_worker", kImages);
  const int right = 2 * kOpen;  // the right block's top at rest
  std::ofstream(pages[std::size_t(right)].path) << "not a png";
  std::vector<std::string> warnings;
  render::RendererOptions o;
  o.decode_thread = true;
  o.warn = [&](const std::string& w) { warnings.push_back(w); };
  BookOnScreen b(*d, test::bookScene(kLeaves, kOpen), pages, false, o);
  for (int k = 0; k < 5; ++k) {
    b.draw();
    waitIdle(*b.renderer);
  }
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("page_" + std::to_string(right) + ".png"), std::string::npos) << warnings[0];
  EXPECT_TRUE(b.renderer->cache().failed(right));
  EXPECT_NE(b.renderer->cache().texture(right), b.renderer->cache().texture(-1));
  EXPECT_FALSE(b.renderer->viewIncomplete());
}

}  // namespace
}  // namespace decode_off_frame_test
}  // namespace folio
