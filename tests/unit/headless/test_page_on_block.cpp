// The page in hand lying on the block it was lifted from (the first frames of every turn): its
// underside is the block's top surface (the collisions and the mesh share sim::BlockSurface), so
// nothing of the block's new top leaf may show through it. The renderer's depth tie-breaker for
// the page in hand is only 20 um (it was 0.4 mm, which hid a block top that rose above the page
// near the binding): a page drawn sunk into the block by more than that shows here.
#include <gtest/gtest.h>

#include "unit/headless/book_scene.h"

namespace folio::page_on_block_test {
namespace {

using test::BookOnScreen;

constexpr int kLeaves = 8, kOpen = 4, kImages = 2 * kLeaves, kRecto = 2 * kOpen;

bool green(const Eigen::Vector3f& c) { return c.y() > c.x() + 0.2f && c.y() > c.z() + 0.2f; }
bool red(const Eigen::Vector3f& c) { return c.x() > c.y() + 0.2f && c.x() > c.z() + 0.2f; }

TEST(PageInHand, LyingOnItsBlockShowsOnlyItself) {
  FOLIO_OPEN_DISPLAY_OR_SKIP(d, 320, 240);
  // The page in hand red on both sides, the leaf under it (the block's next top) green, the rest
  // neutral gray.
  std::vector<Eigen::Vector3f> colors(kImages, Eigen::Vector3f(0.6f, 0.6f, 0.6f));
  colors[kRecto] = colors[kRecto + 1] = {1.0f, 0.25f, 0.25f};
  colors[kRecto + 2] = {0.25f, 1.0f, 0.25f};
  BookOnScreen b(*d, test::bookScene(kLeaves, kOpen), test::makePages("on_block", kImages, &colors));
  ASSERT_TRUE(b.sim->beginActivePage(sim::Side::Right));
  int worst = 0, least_red = 1 << 30;
  for (int f = 0; f <= 40; ++f) {
    if (f > 0) b.step();
    if (f % 4) continue;
    b.draw();
    // Green inside the page: with the page red within 3 px above and below it. (The page's
    // silhouette is left out: along its tail edge, seen from the front, the block top's edge
    // and the page's rim rasterize a pixel row apart where their triangles meet, a sliver of
    // the next leaf's edge that no depth offset changes; measured 24 px with 0.4 mm or 20 um.)
    auto redAt = [&](int x, int y) { return y >= 0 && y < d->height() && red(b.pixel(x, y)); };
    int g = 0, r = 0;
    for (int y = 0; y < d->height(); ++y)
      for (int x = 0; x < d->width(); ++x) {
        const Eigen::Vector3f c = b.pixel(x, y);
        r += red(c);
        if (!green(c)) continue;
        bool above = false, below = false;
        for (int k = 1; k <= 3; ++k) above |= redAt(x, y - k), below |= redAt(x, y + k);
        g += above && below;
      }
    if (g > worst) b.dump("page_on_block");
    worst = std::max(worst, g);
    least_red = std::min(least_red, r);
  }
  std::printf("block's next leaf showing through the page in hand: at most %d px; page in hand at least %d px\n",
              worst, least_red);
  EXPECT_EQ(worst, 0);
  EXPECT_GT(least_red, 320 * 240 / 8);  // the page in hand is on screen (else nothing was tested)
}

}  // namespace
}  // namespace folio::page_on_block_test
