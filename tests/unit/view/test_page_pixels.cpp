// The page's size on screen at rest (view/page_pixels.h), which sizes page images and textures.
#include "view/page_pixels.h"

#include <gtest/gtest.h>

namespace folio::view {
namespace {

constexpr float kA5W = 0.148f, kA5H = 0.210f;

// The page view on a portrait e-reader: the figure the README quotes (80 % of the width).
TEST(PagePixels, PageViewOnAPortraitReader) {
  const PagePixels p = pageOnScreen(CameraView::Page, kA5W, kA5H, 1404, 1872);
  EXPECT_NEAR(p.width / 1404.0f, 0.80f, 0.02f);
  EXPECT_NEAR(p.height / p.width, kA5H / kA5W, 0.01f * kA5H / kA5W);  // nearly orthographic
}

// Straight down: the page keeps its proportions; the whole spread fits inside the margins.
TEST(PagePixels, ReadingViewKeepsTheProportions) {
  for (const auto& [w, h] : {std::pair{640, 480}, std::pair{1404, 1872}, std::pair{1872, 1404}}) {
    const PagePixels p = pageOnScreen(CameraView::Reading, kA5W, kA5H, w, h);
    EXPECT_NEAR(p.height / p.width, kA5H / kA5W, 0.005f) << w << "x" << h;
    EXPECT_LE(2.0f * p.width, 0.91f * float(w)) << w << "x" << h;
    EXPECT_LE(p.height, 0.91f * float(h)) << w << "x" << h;
  }
}

// The textures' page is the larger of the spread's and the reading view's, each side on its own,
// and scales with the screen.
TEST(PagePixels, TexturePageIsTheLargestOfItsViews) {
  const PagePixels t = texturePageOnScreen(kA5W, kA5H, 1872, 1404);
  for (const CameraView v : kTextureViews) {
    const PagePixels p = pageOnScreen(v, kA5W, kA5H, 1872, 1404);
    EXPECT_GE(t.width, p.width);
    EXPECT_GE(t.height, p.height);
  }
  const PagePixels half = texturePageOnScreen(kA5W, kA5H, 936, 702);
  EXPECT_NEAR(half.width * 2.0f, t.width, 1.0f);
  EXPECT_NEAR(half.height * 2.0f, t.height, 1.0f);
}

}  // namespace
}  // namespace folio::view
