// Show-through (render/show_through.h) measured on screen, and the same picture for the same book
// state whatever happened before. Strength is measured as the seed's diffuse part alone: the
// darkening of a white page, (L_white - L) / (L_white - L_black front), in linear luminance, where
// "black front" renders the page's own image black (what is left is its specular reflection).
#include <gtest/gtest.h>

#include <cmath>

#include "unit/headless/book_scene.h"

namespace folio {
namespace show_through_test {  // its own: the test binary compiles its files together
namespace {

using mesh::Part;
using test::BookOnScreen;

float luminance(const Eigen::Vector3f& srgb) {
  const Eigen::Vector3f lin = srgb.array().pow(2.2f).matrix();
  return 0.2126f * lin.x() + 0.7152f * lin.y() + 0.0722f * lin.z();
}

// Flat pages, white unless listed as black.
std::vector<render::PageSource> pages(const std::string& tag, int count, std::initializer_list<int> black) {
  std::vector<Eigen::Vector3f> colors(std::size_t(count), Eigen::Vector3f::Ones());
  for (int i : black) colors[std::size_t(i)] = Eigen::Vector3f::Zero();
  return test::makePages(tag, count, &colors);
}

book::SceneSpec scene(int leaves, int open, const std::string& paper_extra = "", double w = 148, double h = 210,
                      const std::string& cover = "soft") {
  return book::parseSceneText("[book]\nleaves = " + std::to_string(leaves) + "\nwidth_mm = " + std::to_string(w) +
                                  "\nheight_mm = " + std::to_string(h) + "\nopen_at_leaf = " +
                                  std::to_string(open) + "\npaper = book\n[cover]\ntype = " + cover + "\n" +
                                  paper_extra,
                              "show-through.ini");
}

// Pixels well inside a part (its 5x5 neighbourhood is all that part, by the CPU rasterisation).
std::vector<int> interior(const BookOnScreen& b, Part part) {
  const int w = b.display->width(), h = b.display->height();
  const auto cls = test::classifyPixels(*b.mesh, b.camera, w, h, b.renderer->lightPosition());
  std::vector<int> out;
  for (int y = 2; y < h - 2; ++y)
    for (int x = 2; x < w - 2; ++x) {
      bool inside = true;
      for (int dy = -2; dy <= 2 && inside; ++dy)
        for (int dx = -2; dx <= 2; ++dx) inside = inside && cls[std::size_t(y + dy) * w + x + dx].part == int(part);
      if (inside) out.push_back(y * w + x);
    }
  return out;
}

// A frame of the book at rest, drawn twice so every texture in view is resident.
std::vector<std::uint8_t> restFrame(BookOnScreen& b) {
  b.draw();
  b.draw();
  return b.display->frame();
}

float lum(const std::vector<std::uint8_t>& f, int i) {
  return luminance(Eigen::Vector3f(f[std::size_t(i) * 4], f[std::size_t(i) * 4 + 1], f[std::size_t(i) * 4 + 2]) / 255.0f);
}

// Strength over the pixels: sum of the darkening / sum of the diffuse part.
double strength(const std::vector<int>& px, const std::vector<std::uint8_t>& white,
                const std::vector<std::uint8_t>& test, const std::vector<std::uint8_t>& black_front) {
  double num = 0, den = 0;
  for (int i : px) {
    num += lum(white, i) - lum(test, i);
    den += lum(white, i) - lum(black_front, i);
  }
  return den > 0 ? num / den : 0.0;
}

constexpr int kLeaves = 8, kOpen = 4, kImages = 2 * kLeaves;
constexpr int kRecto = 2 * kOpen, kVerso = 2 * kOpen + 1, kBelow = 2 * kOpen + 2;  // right block

// A white page over its own black verso shows it by 1 - opacity; over a black leaf below, by
// nothing (the model's bound for the leaf below: it is the pad, paper without print).
TEST(ShowThrough, WhitePageOverBlackMatchesThePaperOpacity) {
  FOLIO_OPEN_DISPLAY_OR_SKIP(d, 640, 480);
  struct Paper {
    const char* extra;
    double opacity;
  };
  for (const Paper& paper : {Paper{"", 0.90}, Paper{"[paper]\nopacity = 0.97\n", 0.97}}) {
    SCOPED_TRACE(paper.opacity);
    // The pixels measured are those of the first (white) scene; the others have the same mesh.
    std::vector<int> px;
    auto frame = [&](const std::string& tag, std::initializer_list<int> black) {
      BookOnScreen b(*d, scene(kLeaves, kOpen, paper.extra), pages(tag, kImages, black));
      if (px.empty()) px = interior(b, Part::RightTop);
      return restFrame(b);
    };
    const auto white = frame("st_white", {});
    ASSERT_GT(px.size(), 5000u);
    const auto verso = frame("st_verso", {kVerso});
    const auto below = frame("st_below", {kBelow});
    const auto black_front = frame("st_front", {kRecto});
    const double s_verso = strength(px, white, verso, black_front);
    const double s_below = strength(px, white, below, black_front);
    std::printf("opacity %.2f: show-through of the verso %.4f (model %.4f), of the leaf below %.4f\n",
                paper.opacity, s_verso, 1.0 - paper.opacity, s_below);
    EXPECT_NEAR(s_verso, 1.0 - paper.opacity, 0.015);
    EXPECT_LT(std::abs(s_below), 0.005);
  }
}

// The reproduction of the reading report: a thick letter-size book, a white page just taken in
// hand (still lying on its block) over a black next leaf. No part of the page may show the
// leaf below; its darkening stays within the model's bound (0) plus the measurement's noise.
TEST(ShowThrough, PageLyingOnAThickBlockHidesTheLeafBelow) {
  FOLIO_OPEN_DISPLAY_OR_SKIP(d, 640, 480);
  constexpr int leaves = 199, open = 99, below = 2 * open + 2;
  auto frame = [&](const std::string& tag, std::initializer_list<int> black, std::vector<int>* px) {
    BookOnScreen b(*d, scene(leaves, open, "", 216, 279.4, "hard"), pages(tag, 2 * leaves, black));
    EXPECT_TRUE(b.sim->beginActivePage(sim::Side::Right));
    b.hold(0.0);
    for (int f = 0; f < 3; ++f) b.step();
    // The page's footprint as the CPU draws it without depth: also where the block covers it.
    const int w = d->width(), h = d->height();
    const auto mask = test::meshMask(*b.mesh, b.camera, w, h, {Part::PageFront});
    if (px) {
      px->clear();
      for (int y = 2; y < h - 2; ++y)
        for (int x = 2; x < w - 2; ++x)
          if (mask[std::size_t(y) * w + x] && mask[std::size_t(y - 2) * w + x] && mask[std::size_t(y + 2) * w + x] &&
              mask[std::size_t(y) * w + x - 2] && mask[std::size_t(y) * w + x + 2])
            px->push_back(y * w + x);
    }
    return restFrame(b);
  };
  std::vector<int> px;
  const auto white = frame("thick_white", {}, &px);
  ASSERT_GT(px.size(), 5000u);
  const auto test = frame("thick_below", {below}, nullptr);
  long dark = 0;
  for (int i : px) dark += lum(white, i) - lum(test, i) > 0.05f * lum(white, i);
  std::printf("pixels of the page in hand darkened by the leaf below: %ld of %zu\n", dark, px.size());
  EXPECT_LE(double(dark), 0.002 * double(px.size()));
}

// The same book state reached three ways gives the same frame once its textures are resident:
// fresh open; a turn forward and back; a peek (lifted part way, let fall back).
TEST(ShowThrough, SameStateSameFrameWhateverTheHistory) {
  FOLIO_OPEN_DISPLAY_OR_SKIP(d, 640, 480);
  // Each image a distinct hue with a mark on its binding half, so a mirrored or foreign image
  // shows.
  auto paint = [](int i, float u, float v) {
    const Eigen::Vector3f c = test::pageColor(i, kImages);
    return (u < 0.4f && v > 0.2f && v < 0.5f) ? Eigen::Vector3f(c * 0.2f) : c;
  };
  auto book = [&] {
    return std::make_unique<BookOnScreen>(*d, test::bookScene(kLeaves, kOpen),
                                          test::makePages("history", kImages, nullptr, paint));
  };
  const auto fresh = restFrame(*book());

  auto b = book();
  b->draw();
  b->turn(1.0, 45);
  b->release();
  b->settle();
  ASSERT_EQ(b->sim->leftLeaves(), kOpen + 1);
  b->draw();
  ASSERT_TRUE(b->sim->beginActivePage(sim::Side::Left));
  const sim::SimParams& p = b->sim->params();
  const int node = p.grid_x * (p.grid_y + 1) + p.grid_y / 2;
  for (int f = 0; f <= 45; ++f) {
    b->sim->setGrab(0, node, test::turnArc(p, 1.0 - f / 45.0, 0.5 * p.height));
    b->step();
    if (f % 9 == 0) b->draw();
  }
  b->release();
  b->settle();
  ASSERT_EQ(b->sim->leftLeaves(), kOpen);
  const auto back = restFrame(*b);

  auto c = book();
  c->draw();
  c->turn(0.3, 30);
  c->draw();
  c->release();
  c->settle();
  ASSERT_EQ(c->sim->leftLeaves(), kOpen);
  ASSERT_FALSE(c->sim->hasActivePage());
  const auto peek = restFrame(*c);

  auto differing = [](const std::vector<std::uint8_t>& x, const std::vector<std::uint8_t>& y) {
    long n = 0;
    for (std::size_t i = 0; i < x.size(); ++i) n += x[i] != y[i];
    return n;
  };
  EXPECT_EQ(differing(fresh, back), 0);
  EXPECT_EQ(differing(fresh, peek), 0);
}

}  // namespace
}  // namespace show_through_test
}  // namespace folio
