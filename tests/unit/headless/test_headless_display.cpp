// The headless display: an FBO of any size, read back top-down, damage recorded.
#include <gtest/gtest.h>

#include <GLES2/gl2.h>

#include "platform/headless/contact_sheet.h"
#include "unit/headless/book_scene.h"

namespace folio {
namespace {

class HeadlessSizes : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(HeadlessSizes, ClearsAndReadsBackTopDown) {
  const auto [w, h] = GetParam();
  FOLIO_OPEN_DISPLAY_OR_SKIP(d, w, h);
  EXPECT_EQ(d->width(), w);
  EXPECT_EQ(d->height(), h);
  d->beginFrame();
  glClearColor(1, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  // Green into the top-left 10x5 pixels: GL's scissor counts rows from the bottom.
  glEnable(GL_SCISSOR_TEST);
  glScissor(0, h - 5, 10, 5);
  glClearColor(0, 1, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  const Rect damage{0, 0, 10, 5};
  ASSERT_TRUE(d->present(&damage));
  const auto& f = d->frame();
  ASSERT_EQ(f.size(), std::size_t(w) * h * 4);
  auto at = [&](int x, int y, int c) { return int(f[(std::size_t(y) * w + x) * 4 + c]); };
  EXPECT_EQ(at(0, 0, 1), 255);
  EXPECT_EQ(at(9, 4, 1), 255);
  EXPECT_EQ(at(0, 0, 0), 0);
  EXPECT_EQ(at(10, 0, 0), 255);
  EXPECT_EQ(at(0, 5, 0), 255);
  EXPECT_EQ(at(w - 1, h - 1, 0), 255);
  EXPECT_EQ(at(w - 1, h - 1, 1), 0);
  EXPECT_EQ(d->lastDamage(), damage);
  ASSERT_TRUE(d->present(nullptr));
  EXPECT_EQ(d->lastDamage(), (Rect{0, 0, w, h}));
  EXPECT_EQ(d->presentedFrames(), 2);
  EXPECT_FALSE(d->rendererName().empty());
}

INSTANTIATE_TEST_SUITE_P(Sizes, HeadlessSizes,
                         ::testing::Values(std::pair{64, 48}, std::pair{333, 171}, std::pair{171, 333}));

TEST(HeadlessDisplay, RejectsBadSizes) {
  EXPECT_THROW(platform::HeadlessDisplay::open(0, 10), std::invalid_argument);
  EXPECT_THROW(platform::HeadlessDisplay::open(10, 9000), std::invalid_argument);
}

TEST(ContactSheet, LaysFramesOutInAGrid) {
  std::vector<Image> frames;
  for (int k = 0; k < 5; ++k) {
    Image f;
    f.width = 40;
    f.height = 20;
    f.channels = 3;
    f.pixels.assign(40 * 20 * 3, std::uint8_t(50 * k));
    frames.push_back(f);
  }
  const Image sheet = platform::contactSheet(frames, 3, 20, 2);
  EXPECT_EQ(sheet.width, 2 + 3 * 22);
  EXPECT_EQ(sheet.height, 2 + 2 * 12);  // 5 frames in 3 columns: 2 rows of 10-pixel cells
  auto at = [&](int x, int y) { return int(sheet.pixels[(std::size_t(y) * sheet.width + x) * 3]); };
  EXPECT_EQ(at(2 + 5, 2 + 5), 0);                 // frame 0
  EXPECT_EQ(at(2 + 22 + 5, 2 + 5), 50);           // frame 1
  EXPECT_EQ(at(2 + 22 * 1 + 5, 2 + 12 + 5), 200); // frame 4: second row, second column
  EXPECT_EQ(at(2 + 44 + 5, 2 + 12 + 5), 40);      // empty cell keeps the gap colour
  const auto picks = platform::contactSheetPicks(100, 4);
  ASSERT_EQ(picks.size(), 4u);
  EXPECT_EQ(picks.front(), 0);
  EXPECT_EQ(picks.back(), 99);
}

}  // namespace
}  // namespace folio
