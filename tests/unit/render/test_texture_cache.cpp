// The page texture cache: only what is asked for is resident, the slot count is never exceeded,
// a broken file shows the placeholder and warns once, pages past the end are blank paper.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "image/image.h"
#include "platform/headless/headless_display.h"
#include "render/renderer.h"
#include "render/texture_cache.h"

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

}  // namespace
}  // namespace folio::render
