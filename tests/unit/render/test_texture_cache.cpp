// The page texture cache: only what is asked for is resident, the slot count is never exceeded,
// a broken file shows the placeholder and warns once, pages past the end are blank paper.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "image/image.h"
#include "platform/headless/headless_display.h"
#include "render/renderer.h"
#include "render/texture_cache.h"
#include "view/page_pixels.h"

namespace folio::render {
namespace {

std::vector<PageSource> pagesInTemp(int count, int broken) {
  const auto dir = std::filesystem::temp_directory_path() / "folio_texture_cache";
  std::filesystem::create_directories(dir);
  std::vector<PageSource> pages;
  for (int i = 0; i < count; ++i) {
    const std::string path = (dir / ("p" + std::to_string(i) + ".png")).string();
    if (i == broken) {
      std::ofstream(path) << "not a png";
    } else {
      Image img{8, 8, 3, std::vector<std::uint8_t>(8 * 8 * 3, std::uint8_t(10 * i))};
      writePng(path, img);
    }
    pages.push_back({path, false});
  }
  return pages;
}

TextureCacheOptions slotsOf(int slots, int w, int h) {
  TextureCacheOptions o;
  o.slots = slots;
  o.width = w;
  o.height = h;
  return o;
}

TEST(TextureCache, HoldsWhatIsAskedForAndWarnsOnce) {
  std::unique_ptr<platform::HeadlessDisplay> d;
  try {
    d = platform::HeadlessDisplay::open(32, 32);
  } catch (const platform::NoDisplayError& e) {
    GTEST_SKIP() << "EGL surfaceless is unavailable: " << e.what();
  }
  d->beginFrame();
  std::vector<std::string> warnings;
  TextureCache cache(pagesInTemp(12, 5), slotsOf(4, 64, 64), [&](const std::string& w) { warnings.push_back(w); });
  EXPECT_EQ(cache.slots(), 4);
  const int visible[] = {2, 3}, ahead[] = {4, 5, 6};
  EXPECT_EQ(cache.prepare(visible, ahead, 1), 3);  // 2 visible + 1 prefetch
  EXPECT_TRUE(cache.resident(2));
  EXPECT_TRUE(cache.resident(3));
  EXPECT_TRUE(cache.resident(4));
  EXPECT_FALSE(cache.resident(6));
  // Page 5 is broken: the placeholder, one warning naming the file, however often it is asked for.
  for (int k = 0; k < 5; ++k) cache.prepare(std::vector<int>{5}, {}, 0);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("p5.png"), std::string::npos) << warnings[0];
  EXPECT_EQ(cache.warnings(), 1);
  EXPECT_NE(cache.texture(5), 0u);
  EXPECT_NE(cache.texture(5), cache.texture(99));  // placeholder != blank paper
  EXPECT_EQ(cache.texture(-1), cache.texture(99)); // before the first / past the last: blank
  // New visible pages evict the oldest ones that are neither visible nor ahead; never more than
  // the slots are resident.
  const int later[] = {8, 9, 10, 11};
  cache.prepare(later, {}, 0);
  int resident = 0;
  for (int p = 0; p < 12; ++p) resident += cache.resident(p);
  EXPECT_EQ(resident, 4);
  for (int p : later) EXPECT_TRUE(cache.resident(p));
  EXPECT_FALSE(cache.resident(2));
  // A page already known to be missing (the book folder warned) shows the placeholder silently.
  auto pages = pagesInTemp(3, -1);
  pages[1].failed = true;
  std::vector<std::string> quiet;
  TextureCache cache2(pages, slotsOf(4, 64, 64), [&](const std::string& w) { quiet.push_back(w); });
  cache2.prepare(std::vector<int>{0, 1, 2}, {}, 0);
  EXPECT_TRUE(quiet.empty());
  EXPECT_FALSE(cache2.resident(1));
  EXPECT_EQ(cache2.texture(1), cache2.texture(1));
  EXPECT_GT(cache2.bytes(), 4LL * 64 * 64 * 3);
}

TEST(PageTextureSize, FollowsTheDisplay) {
  const int small = pageTextureSize(468, 351, 0.148, 0.210);
  const int big = pageTextureSize(1872, 1404, 0.148, 0.210);
  for (int s : {small, big}) {
    EXPECT_EQ(s & (s - 1), 0) << s;  // a power of two
    EXPECT_GE(s, 256);
    EXPECT_LE(s, 2048);
  }
  EXPECT_GT(big, small);
}

// Any size (OES_texture_npot): never smaller than the page on screen through the spread or the
// reading camera. Powers of two otherwise, as pageTextureSize.
TEST(PageTextureExtent, CoversThePageOnScreen) {
  for (const auto& [w, h] : {std::pair{640, 480}, std::pair{1404, 1872}, std::pair{1872, 1404}}) {
    const TextureExtent e = pageTextureExtent(w, h, 0.148, 0.210, true, 0, 4096);
    const view::PagePixels p = view::texturePageOnScreen(0.148f, 0.210f, w, h);
    EXPECT_GE(e.width, p.width) << w << "x" << h;
    EXPECT_GE(e.height, p.height) << w << "x" << h;
    EXPECT_LT(e.width, p.width + 1.0f) << w << "x" << h;
    EXPECT_LT(e.height, p.height + 1.0f) << w << "x" << h;
    const TextureExtent pot = pageTextureExtent(w, h, 0.148, 0.210, false, 0, 4096);
    EXPECT_EQ(pot.height, pageTextureSize(w, h, 0.148, 0.210));
    EXPECT_EQ(pot.width & (pot.width - 1), 0) << pot.width;
    EXPECT_LE(pot.width, pot.height);
  }
  const TextureExtent capped = pageTextureExtent(1872, 1404, 0.148, 0.210, true, 0, 512);
  EXPECT_EQ(capped.height, 512);
}

// The camera on screen counts too: the portrait page view's page (the largest) is covered.
TEST(PageTextureExtent, CoversTheCameraOnScreen) {
  const view::PagePixels page = view::pageOnScreen(view::CameraView::Page, 0.148f, 0.210f, 1404, 1872);
  const TextureExtent plain = pageTextureExtent(1404, 1872, 0.148, 0.210, true, 0, 4096);
  const TextureExtent e = pageTextureExtent(1404, 1872, 0.148, 0.210, true, 0, 4096, view::CameraView::Page);
  EXPECT_LT(plain.height, page.height);  // else this test proves nothing
  EXPECT_GE(e.width, page.width);
  EXPECT_GE(e.height, page.height);
  const TextureExtent pot = pageTextureExtent(1404, 1872, 0.148, 0.210, false, 0, 4096, view::CameraView::Page);
  EXPECT_GE(pot.height, 1024);  // 1579 px tall: the nearer power of two
}

TEST(TextureBudget, ScalesDownToFitKeepingTheAspect) {
  const TextureExtent e{1220, 1579};
  const long long rgb = 10 * mippedTextureBytes(e.width, e.height, 3);
  EXPECT_EQ(mippedTextureBytes(4, 2, 1), 8 + 2 + 1);
  // Within the budget: unchanged.
  const TextureExtent same = fitTextureBudget(e, 10, 3, rgb, true);
  EXPECT_EQ(same.width, e.width);
  EXPECT_EQ(same.height, e.height);
  // A third of it: as large as fits, the aspect kept within a texel.
  const TextureExtent f = fitTextureBudget(e, 10, 3, rgb / 3, true);
  EXPECT_LE(10 * mippedTextureBytes(f.width, f.height, 3), rgb / 3);
  EXPECT_GT(10 * mippedTextureBytes(f.width, f.height + 2, 3), rgb / 3);
  EXPECT_NEAR(double(f.width) / f.height, double(e.width) / e.height, 1.0 / f.height);
  // Gray texels take a third: the same budget keeps the whole size.
  const TextureExtent g = fitTextureBudget(e, 10, 1, rgb / 3 + 1, true);
  EXPECT_EQ(g.height, e.height);
  // Powers of two stay powers of two.
  const TextureExtent p = fitTextureBudget({1024, 2048}, 10, 3, 40ll << 20, false);
  EXPECT_EQ(p.width & (p.width - 1), 0);
  EXPECT_EQ(p.height & (p.height - 1), 0);
  EXPECT_LE(10 * mippedTextureBytes(p.width, p.height, 3), 40ll << 20);
  EXPECT_EQ(p.height, 1024);
}

TEST(PageTexels, GrayOnlyWhenEveryPageImageIsOneChannel) {
  using P = PageSource;
  EXPECT_EQ(pageImageTexelBytes({P{"a", false, 8, 8, 1}, P{"b", false, 8, 8, 1}}), 1);
  EXPECT_EQ(pageImageTexelBytes({P{"a", false, 8, 8, 1}, P{"b", false, 8, 8, 3}}), 3);
  EXPECT_EQ(pageImageTexelBytes({P{"a", false, 8, 8, 1}, P{"b", false, 0, 0, 0}}), 3);  // unknown
  // Blank paper by design and failed files show fixed textures: they do not count.
  EXPECT_EQ(pageImageTexelBytes({P{"a", false, 8, 8, 1}, P{"", false}, P{"c", true, 8, 8, 3}}), 1);
  EXPECT_EQ(pageImageTexelBytes({P{"", false}}), 3);
}

}  // namespace
}  // namespace folio::render
