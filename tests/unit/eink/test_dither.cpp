// Ordered dithering, CPU reference: the Bayer matrix, the output levels, exact levels staying put,
// monotonicity, and the mean gray preserved over every 8x8 tile.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "eink/eink.h"

namespace folio::test {
namespace {

using eink::Levels;

TEST(Dither, BayerIsAPermutationWithTheRecursiveStructure) {
  const auto& b = eink::bayer8x8();
  std::set<int> values(b.begin(), b.end());
  ASSERT_EQ(values.size(), 64u);
  EXPECT_EQ(*values.begin(), 0);
  EXPECT_EQ(*values.rbegin(), 63);
  // Dispersed: the four smallest values sit one in each 4x4 quadrant, and the coarsest bits follow
  // the finest position: b(x, y) / 16 is the 2x2 matrix [[0, 2], [3, 1]] at (x mod 2, y mod 2).
  const int m2[2][2] = {{0, 2}, {3, 1}};
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) EXPECT_EQ(b[y * 8 + x] / 16, m2[y % 2][x % 2]) << x << "," << y;
  std::set<int> quadrants;
  for (int i = 0; i < 64; ++i)
    if (b[i] < 4) quadrants.insert((i / 8 / 4) * 2 + (i % 8) / 4);
  EXPECT_EQ(quadrants.size(), 4u);
  // Half gray in 2 levels is a checkerboard.
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) EXPECT_EQ(b[y * 8 + x] >= 32, (x + y) % 2 == 1) << x << "," << y;
}

TEST(Dither, ThresholdTextureIsTheMatrixScaledIntoTheOpenUnitInterval) {
  const auto& b = eink::bayer8x8();
  const auto& t = eink::ditherThresholdTexture();
  for (int i = 0; i < 64; ++i) {
    EXPECT_EQ(t[i], 4 * b[i] + 2);
    EXPECT_GT(t[i], 0);
    EXPECT_LT(t[i], 255);
  }
}

TEST(Dither, OutputsOnlyThePanelsLevels) {
  for (Levels levels : {Levels::kMono, Levels::kGray16}) {
    const int n = static_cast<int>(levels) - 1;
    for (int g = 0; g <= 255; ++g)
      for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
          const int v = eink::ditherPixel(g / 255.0f, x, y, levels);
          ASSERT_EQ(v * n % 255, 0) << "gray " << g << " -> " << v;  // 17 k (16 levels), 0/255 (2)
        }
  }
  EXPECT_EQ(eink::ditherPixel(-0.5f, 3, 3, Levels::kGray16), 0);
  EXPECT_EQ(eink::ditherPixel(1.5f, 3, 3, Levels::kGray16), 255);
}

TEST(Dither, ExactLevelsAreLeftAlone) {
  for (int k = 0; k < 16; ++k)
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 8; ++x) EXPECT_EQ(eink::ditherPixel(k * 17 / 255.0f, x, y, Levels::kGray16), 17 * k);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      EXPECT_EQ(eink::ditherPixel(0.0f, x, y, Levels::kMono), 0);
      EXPECT_EQ(eink::ditherPixel(1.0f, x, y, Levels::kMono), 255);
    }
}

TEST(Dither, MonotoneInGrayAndPeriodicInPosition) {
  for (Levels levels : {Levels::kMono, Levels::kGray16})
    for (int y = -8; y < 16; ++y)
      for (int x = -8; x < 16; ++x) {
        int prev = 0;
        for (int g = 0; g <= 255; ++g) {
          const int v = eink::ditherPixel(g / 255.0f, x, y, levels);
          ASSERT_GE(v, prev);
          prev = v;
          ASSERT_EQ(v, eink::ditherPixel(g / 255.0f, x + 8, y - 16, levels));
        }
      }
}

// Over each 8x8 tile the dithered mean equals the input gray to within one threshold step
// (1/64 of a level), for every gray and both level counts.
TEST(Dither, MeanIsPreservedOverATile) {
  for (Levels levels : {Levels::kMono, Levels::kGray16}) {
    const double step = 255.0 / (static_cast<int>(levels) - 1);
    double worst = 0.0;
    for (int g = 0; g <= 255; ++g) {
      std::vector<std::uint8_t> in(16 * 16, static_cast<std::uint8_t>(g)), out(16 * 16);
      eink::ditherImage(in.data(), 16, 16, 16, levels, out.data(), 16);
      for (int ty = 0; ty < 2; ++ty)
        for (int tx = 0; tx < 2; ++tx) {
          double sum = 0.0;
          for (int y = 0; y < 8; ++y)
            for (int x = 0; x < 8; ++x) sum += out[(ty * 8 + y) * 16 + tx * 8 + x];
          worst = std::max(worst, std::abs(sum / 64.0 - g));
        }
    }
    EXPECT_LE(worst, step / 64.0 + 0.5) << "levels " << static_cast<int>(levels);
    EXPECT_GT(worst, 0.0) << "a tile average that is always exact would mean no quantisation at all";
  }
}

TEST(Dither, ImageWithStridesAndInPlace) {
  const int w = 13, h = 9, stride = 16;
  std::vector<std::uint8_t> img(stride * h, 0xEE), out(20 * h, 0xEE);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img[y * stride + x] = static_cast<std::uint8_t>((x * 19 + y * 7) % 256);
  eink::ditherImage(img.data(), w, h, stride, Levels::kGray16, out.data(), 20);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x)
      EXPECT_EQ(out[y * 20 + x], eink::ditherPixel(img[y * stride + x] / 255.0f, x, y, Levels::kGray16));
    for (int x = w; x < 20; ++x) EXPECT_EQ(out[y * 20 + x], 0xEE) << "outside the width is untouched";
  }
  eink::ditherImage(img.data(), w, h, stride, Levels::kGray16, img.data(), stride);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) EXPECT_EQ(img[y * stride + x], out[y * 20 + x]);
}

TEST(Dither, GlslSnippetUsesOnlyEs100Features) {
  const std::string s = eink::ditherGlsl();
  for (const char* needed : {"sampler2D u_folio_dither", "u_folio_levels", "float folio_dither(",
                             "float folio_luma(", "texture2D", "floor("})
    EXPECT_NE(s.find(needed), std::string::npos) << needed;
  // No integer arithmetic or bit operations (GLSL ES 1.00 has neither bit ops nor integer '%').
  for (const char* banned : {"int ", "ivec", "uint", "<<", ">>", "&", "|", "^", "%", "texture(", "#version"})
    EXPECT_EQ(s.find(banned), std::string::npos) << banned;
}

}  // namespace
}  // namespace folio::test
