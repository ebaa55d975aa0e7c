// A right-to-left book on screen (view/camera.h: a mirrored camera): the frame is the mirror image
// of the left-to-right frame of the same book state, except that the page images read unmirrored.
// Checked exactly that way: the rtl frame of a book equals, mirrored, the ltr frame of the same
// book whose page images are flipped left to right. Small (64x48): it runs under qemu.
#include <gtest/gtest.h>

#include "unit/headless/book_scene.h"

namespace folio::rtl_render {
namespace {

using test::BookOnScreen;

constexpr int kLeaves = 6, kOpen = 3, kImages = 2 * kLeaves;
constexpr int kW = 64, kH = 48;

// Page image i: its colour, with a white bar down the image's left fifth (what tells a mirrored
// image from a true one). flipped: the same image mirrored left to right.
std::vector<render::PageSource> markerPages(const std::string& tag, bool flipped) {
  return test::makePages(tag, kImages, nullptr, [flipped](int i, float u, float) -> Eigen::Vector3f {
    const float x = flipped ? 1.0f - u : u;
    return x < 0.2f ? Eigen::Vector3f(1.0f, 1.0f, 1.0f) : test::pageColor(i, kImages);
  });
}

struct Frame {
  std::vector<std::uint8_t> rgba;
  int at(int x, int y, int c) const { return rgba[(std::size_t(y) * kW + x) * 4 + std::size_t(c)]; }
};

Frame drawWith(BookOnScreen& b, bool mirrored) {
  b.camera.setMirrored(mirrored);
  b.draw();
  return {b.display->frame()};
}

// Pixels whose largest channel difference from the other frame mirrored (x -> kW - 1 - x) is
// above 2/255 (rasterisation and filtering at mirrored positions may round differently: on
// llvmpipe 0 and 1 of 3072 pixels differ at all, by 1/255).
int mirrorMismatches(const Frame& a, const Frame& b) {
  int bad = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      int d = 0;
      for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(a.at(x, y, c) - b.at(kW - 1 - x, y, c)));
      bad += d > 2;
    }
  return bad;
}

// Bar pixels in columns [x0, x1): white paper lit (every page colour has a channel at 0.25, the
// background is dark gray).
int barPixels(const Frame& f, int x0, int x1) {
  int n = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = x0; x < x1; ++x) n += f.at(x, y, 0) > 140 && f.at(x, y, 1) > 140 && f.at(x, y, 2) > 140;
  return n;
}

// At rest, read from the screen: the rtl spread's left page is the first unread one (the
// simulation's right block: recto 2k), its right page the last read (verso 2k - 1); ltr the other
// way round. Print reads unmirrored on both: each image's left edge (its bar) is on the page's
// left, the left page's outer edge and the right page's inner one.
void expectPagesInReadingOrder(const Frame& f, bool rtl) {
  auto imageAt = [&](float sx) {
    const int x = int(sx * kW), y = kH / 2;
    return test::closestPage(Eigen::Vector3f(f.at(x, y, 0), f.at(x, y, 1), f.at(x, y, 2)) / 255.0f, kImages);
  };
  EXPECT_EQ(imageAt(0.3f), rtl ? 2 * kOpen : 2 * kOpen - 1);
  EXPECT_EQ(imageAt(0.7f), rtl ? 2 * kOpen - 1 : 2 * kOpen);
  const int q = kW / 4;
  EXPECT_GT(barPixels(f, 0, q), 4 * barPixels(f, q, 2 * q) + 8);
  EXPECT_GT(barPixels(f, 2 * q, 3 * q), 4 * barPixels(f, 3 * q, kW) + 8);
}

TEST(RightToLeft, FrameIsTheMirrorImageWithPrintUnmirrored) {
  FOLIO_OPEN_DISPLAY_OR_SKIP(d, kW, kH);
  BookOnScreen book(*d, test::bookScene(kLeaves, kOpen), markerPages("rtl", false), true);
  BookOnScreen flipped(*d, test::bookScene(kLeaves, kOpen), markerPages("rtl_flipped", true), true);
  const int total = kW * kH;
  for (const bool mid_turn : {false, true}) {
    SCOPED_TRACE(mid_turn ? "mid-turn" : "at rest");
    if (mid_turn) {  // the same turn in both: the page in hand half over
      book.turn(0.5, 30);
      flipped.turn(0.5, 30);
    }
    const Frame rtl = drawWith(book, true);
    book.dump(mid_turn ? "rtl_mid" : "rtl_rest");
    const Frame ltr = drawWith(book, false);
    const Frame ltr_flipped = drawWith(flipped, false);
    // The mirror image of the flipped book's ltr frame, within rounding.
    EXPECT_LE(mirrorMismatches(rtl, ltr_flipped), total / 500);
    // ... and not the plain mirror image: the print is not mirrored (the bars are elsewhere).
    EXPECT_GT(mirrorMismatches(rtl, ltr), total / 10);
    if (!mid_turn) {
      expectPagesInReadingOrder(rtl, true);
      expectPagesInReadingOrder(ltr, false);
    }
  }
}

}  // namespace
}  // namespace folio::rtl_render
