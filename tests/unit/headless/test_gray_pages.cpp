// A gray book (every page image one-channel, as folio-pack writes a page without colour) gets
// one-channel GL_LUMINANCE page textures: a third of the texture memory and of the bytes each
// upload sends, and the same picture as the same pages in GL_RGB textures, at rest and with a
// page in hand (its show-through samples the other side's image too). Small (96x72): it runs
// under qemu.
#include <gtest/gtest.h>

#include "unit/headless/book_scene.h"

namespace folio::gray_pages_test {
namespace {

using test::BookOnScreen;

constexpr int kLeaves = 6, kOpen = 3, kImages = 2 * kLeaves;
constexpr int kW = 96, kH = 72;

// Page i: a gray level of its own with darker stripes whose spacing depends on i (so a page
// shown in another page's place, or a texture channel lost, changes the frame).
std::vector<render::PageSource> grayPages() {
  const auto dir = std::filesystem::temp_directory_path() / "folio_gray_pages";
  std::filesystem::create_directories(dir);
  std::vector<render::PageSource> pages;
  for (int i = 0; i < kImages; ++i) {
    Image img{64, 90, 1, std::vector<std::uint8_t>(64 * 90)};
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x)
        img.pixels[std::size_t(y) * img.width + x] =
            std::uint8_t((x / (2 + i % 4)) % 2 ? 250 - 12 * i : 60 + 8 * i);
    const std::string path = (dir / ("page_" + std::to_string(i) + ".png")).string();
    writePng(path, img);
    pages.push_back({path, false, img.width, img.height, img.channels});
  }
  return pages;
}

struct Frames {
  std::vector<std::uint8_t> rest, lifted;
  int texel_bytes = 0;
  long long texture_bytes = 0;
};

Frames drawBook(platform::HeadlessDisplay& d, bool gray_textures) {
  render::RendererOptions o;
  o.page_channels = gray_textures ? 0 : 3;  // 0: gray, from the page images
  BookOnScreen b(d, test::bookScene(kLeaves, kOpen), grayPages(), /*reading_camera=*/false, o);
  Frames f;
  f.texel_bytes = b.renderer->pageTexelBytes();
  f.texture_bytes = b.renderer->cache().bytes();
  b.draw();
  b.draw();
  f.rest = d.frame();
  b.turn(0.5, 20);  // lifted half way over, held
  b.draw();
  b.draw();
  f.lifted = d.frame();
  return f;
}

// Largest channel difference between two RGBA frames, over the colour channels.
int largestDifference(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  int d = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (i % 4 != 3) d = std::max(d, std::abs(int(a[i]) - int(b[i])));
  return d;
}

TEST(GrayPages, LuminanceTexturesShowTheSamePictureInAThirdOfTheMemory) {
  FOLIO_OPEN_DISPLAY_OR_SKIP(d, kW, kH);
  const Frames gray = drawBook(*d, true);
  const Frames rgb = drawBook(*d, false);
  EXPECT_EQ(gray.texel_bytes, 1);
  EXPECT_EQ(rgb.texel_bytes, 3);
  // The slots take a third (the two 16x16 fallbacks, blank paper and the placeholder, stay RGB).
  const long long fallbacks = 2 * render::mippedTextureBytes(16, 16, 3);
  EXPECT_EQ(3 * (gray.texture_bytes - fallbacks), rgb.texture_bytes - fallbacks);
  const int at_rest = largestDifference(gray.rest, rgb.rest);
  const int in_hand = largestDifference(gray.lifted, rgb.lifted);
  std::printf("gray against RGB textures: largest difference %d/255 at rest, %d/255 with a page in hand\n",
              at_rest, in_hand);
  EXPECT_LE(at_rest, 1);
  EXPECT_LE(in_hand, 1);
  // The page in hand changed the picture (else the second comparison proves nothing).
  EXPECT_GT(largestDifference(gray.rest, gray.lifted), 20);
}

// Colour page images: RGB textures unless asked for gray (folio asks on an e-ink display, whose
// every frame is gray).
TEST(GrayPages, ColourPagesAreRgbUnlessGrayIsAskedFor) {
  FOLIO_OPEN_DISPLAY_OR_SKIP(d, kW, kH);
  auto texelBytes = [&](int channels) {
    render::RendererOptions o;
    o.page_channels = channels;
    std::vector<render::PageSource> pages = test::makePages("gray_colour", kImages);
    for (render::PageSource& p : pages) p.width = 37, p.height = 52, p.channels = 3;
    BookOnScreen b(*d, test::bookScene(kLeaves, kOpen), std::move(pages), false, o);
    return b.renderer->pageTexelBytes();
  };
  EXPECT_EQ(texelBytes(0), 3);
  EXPECT_EQ(texelBytes(1), 1);
}

}  // namespace
}  // namespace folio::gray_pages_test
