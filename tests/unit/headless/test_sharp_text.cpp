// Sharp text: at rest in the reading camera the rendered page matches its source image resampled
// to the page's size on screen. The source is a page of fine line pairs and glyph-like marks at
// the page's size on screen (view::pageOnScreen; at 640x480 also what folio-pack writes: the
// reading camera's page is the larger there); the reference is an area (box) average of it over
// each screen pixel's footprint, computed here on the CPU. A 640x480 display keeps it cheap.
//
// The page on screen is lit (point light, environment, paper tint), so the rendered page is first
// turned back into the image's values pixel by pixel: the same book with the recto all white and
// all black gives each pixel's lit white W and black B, and a value t shows as B + t (W - B) in
// linear light. A global gain and offset (least squares) then absorbs what is left of the tone
// curve (the shader's sRGB approximation) before PSNR is taken.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <random>

#include "unit/headless/book_scene.h"
#include "view/page_pixels.h"

namespace folio {
namespace sharp_text_test {  // its own: the test binary compiles its files together
namespace {

using test::BookOnScreen;

constexpr int kLeaves = 8, kOpen = 4, kImages = 2 * kLeaves, kRecto = 2 * kOpen;
constexpr float kPageW = 0.148f, kPageH = 0.210f;
constexpr double kBoundDb = 33.0;  // PSNR the rendered page must reach (see the test)

// The test page: white paper; bands of black line pairs (vertical and horizontal lines, 1 to 3
// pixels wide) and rows of random 3x5 glyphs with 1-pixel strokes (small text).
Image testPage(int w, int h) {
  Image img{w, h, 1, std::vector<std::uint8_t>(std::size_t(w) * h, 255)};
  auto ink = [&](int x, int y) {
    if (x >= 0 && y >= 0 && x < w && y < h) img.pixels[std::size_t(y) * w + x] = 0;
  };
  const int margin = w / 12, band = h / 10;
  int y0 = margin;
  for (int line : {1, 2, 3}) {  // vertical lines, then horizontal, `line` px on, `line` px off
    for (int y = y0; y < y0 + band; ++y)
      for (int x = margin; x < w - margin; ++x)
        if ((x / line) % 2 == 0) ink(x, y);
    y0 += band + margin / 2;
    for (int y = y0; y < y0 + band; ++y)
      if (((y - y0) / line) % 2 == 0)
        for (int x = margin; x < w - margin; ++x) ink(x, y);
    y0 += band + margin / 2;
  }
  std::mt19937 rng(11);
  for (int y = y0; y + 5 < h - margin; y += 8)  // text rows: 3x5 glyphs, 1 px apart, 3 px leading
    for (int x = margin; x + 3 < w - margin; x += 4) {
      const unsigned bits = rng() | 0x2001u;  // never empty
      for (int k = 0; k < 15; ++k)
        if (bits >> k & 1u) ink(x + k % 3, y + k / 3);
    }
  return img;
}

// Image numbering's recto on the right block: the test image, or flat white / black.
std::vector<render::PageSource> pages(const std::string& tag, const Image& recto) {
  const auto dir = std::filesystem::temp_directory_path() / ("folio_sharp_" + tag);
  std::filesystem::create_directories(dir);
  std::vector<render::PageSource> out;
  for (int i = 0; i < kImages; ++i) {
    Image img{8, 8, 1, std::vector<std::uint8_t>(64, 255)};
    if (i == kRecto) img = recto;
    const std::string path = (dir / ("page_" + std::to_string(i) + ".png")).string();
    writePng(path, img);
    out.push_back({path, false, img.width, img.height, img.channels});
  }
  return out;
}

// Screen position of the right block's top as an affine map of the image's uv (least squares
// over the part's vertices; the reading camera looks straight down at a flat page).
struct PageOnScreen {
  Eigen::Matrix<float, 2, 3> map;  // (x, y) pixels = map * (u, v, 1)
  float residual = 0;              // largest vertex error, pixels
};

PageOnScreen locatePage(const BookOnScreen& b) {
  const int w = b.display->width(), h = b.display->height();
  Eigen::MatrixXf a(0, 3), s(0, 2);
  std::vector<Eigen::Vector3f> uvs;
  std::vector<Eigen::Vector2f> xys;
  const std::uint16_t* idx = b.mesh->indices();
  for (const mesh::DrawRange& r : b.mesh->ranges()) {
    if (r.part != mesh::Part::RightTop) continue;
    for (int i = r.first_index; i < r.first_index + r.index_count; ++i) {
      const mesh::Vertex& v = b.mesh->vertices()[idx[i]];
      const Eigen::Vector2f p = b.camera.project({v.pos[0], v.pos[1], v.pos[2]});
      uvs.push_back({v.uv[0], v.uv[1], 1.0f});
      xys.push_back({p.x() * w, p.y() * h});
    }
  }
  a.resize(Eigen::Index(uvs.size()), 3);
  s.resize(Eigen::Index(uvs.size()), 2);
  for (std::size_t i = 0; i < uvs.size(); ++i) {
    a.row(Eigen::Index(i)) = uvs[i].transpose();
    s.row(Eigen::Index(i)) = xys[i].transpose();
  }
  PageOnScreen out;
  out.map = a.colPivHouseholderQr().solve(s).transpose();
  for (std::size_t i = 0; i < uvs.size(); ++i)
    out.residual = std::max(out.residual, (out.map * uvs[i] - xys[i]).norm());
  return out;
}

float toLinear(float srgb8) { return std::pow(srgb8 / 255.0f, 2.2f); }

struct Score {
  double psnr = 0, ssim = 0;
  long pixels = 0;
};

// Compares the rendered recto with the area average of `source` over each screen pixel inside
// the page (2 px in from its edges).
Score compare(const PageOnScreen& page, const Image& source, const std::vector<std::uint8_t>& frame,
              const std::vector<std::uint8_t>& white, const std::vector<std::uint8_t>& black, int w, int h) {
  // Screen pixel -> source pixel: the page map is axis-aligned (straight down), so a pixel's
  // footprint is a rectangle of the source.
  const float sx = page.map(0, 0) / float(source.width), ox = page.map(0, 2);
  const float sy = page.map(1, 1) / float(source.height), oy = page.map(1, 2);
  const int x0 = int(std::ceil(ox)) + 2, x1 = int(std::floor(ox + sx * source.width)) - 2;
  const int y0 = int(std::ceil(oy)) + 2, y1 = int(std::floor(oy + sy * source.height)) - 2;
  auto srcAt = [&](int x, int y) {
    x = std::clamp(x, 0, source.width - 1), y = std::clamp(y, 0, source.height - 1);
    return float(source.pixels[std::size_t(y) * source.width + x]);
  };
  std::vector<float> ref, est;
  for (int y = std::max(0, y0); y < std::min(h, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(w, x1); ++x) {
      // Reference: the source's average over [x, x+1) x [y, y+1) mapped back to the image.
      const float ax = (x - ox) / sx, bx = (x + 1 - ox) / sx, ay = (y - oy) / sy, by = (y + 1 - oy) / sy;
      double sum = 0, area = 0;
      for (int j = int(std::floor(ay)); j < int(std::ceil(by)); ++j)
        for (int i = int(std::floor(ax)); i < int(std::ceil(bx)); ++i) {
          const double cover = (std::min(bx, i + 1.0f) - std::max(ax, float(i))) *
                               (std::min(by, j + 1.0f) - std::max(ay, float(j)));
          sum += cover * srcAt(i, j);
          area += cover;
        }
      ref.push_back(float(sum / area));
      // Rendered: the image's value that lights to this pixel (channel G; the page is gray).
      const std::size_t k = (std::size_t(y) * w + x) * 4 + 1;
      const float lw = toLinear(white[k]), lb = toLinear(black[k]);
      const float t = lw > lb + 1e-4f ? std::clamp((toLinear(frame[k]) - lb) / (lw - lb), 0.0f, 1.0f) : 1.0f;
      est.push_back(255.0f * std::pow(t, 1.0f / 2.2f));
    }
  Score s;
  s.pixels = long(ref.size());
  if (ref.empty()) return s;
  // Gain and offset from est to ref.
  double me = 0, mr = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) me += est[i], mr += ref[i];
  me /= double(ref.size()), mr /= double(ref.size());
  double cov = 0, var = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) cov += (est[i] - me) * (ref[i] - mr), var += (est[i] - me) * (est[i] - me);
  const double gain = var > 0 ? cov / var : 1.0;
  double mse = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    est[i] = float(mr + gain * (est[i] - me));
    mse += (est[i] - ref[i]) * (est[i] - ref[i]);
  }
  mse /= double(ref.size());
  if (const char* dir = std::getenv("FOLIO_TEST_DUMP")) {  // for looking at a failure
    const int cw = std::min(w, x1) - std::max(0, x0), ch = int(ref.size()) / cw;
    Image a{cw, ch, 1, {}}, b{cw, ch, 1, {}};
    for (std::size_t i = 0; i < ref.size(); ++i) {
      a.pixels.push_back(std::uint8_t(std::clamp(ref[i], 0.0f, 255.0f) + 0.5f));
      b.pixels.push_back(std::uint8_t(std::clamp(est[i], 0.0f, 255.0f) + 0.5f));
    }
    static int calls = 0;
    const std::string n = std::to_string(calls++);
    writePng(std::string(dir) + "/sharp_reference" + n + ".png", a);
    writePng(std::string(dir) + "/sharp_rendered" + n + ".png", b);
  }
  s.psnr = 10.0 * std::log10(255.0 * 255.0 / std::max(mse, 1e-6));
  // SSIM over 8x8 tiles of the cropped region (the usual constants for 8-bit values).
  const int cw = std::min(w, x1) - std::max(0, x0);
  const double c1 = 6.5025, c2 = 58.5225;
  double total = 0;
  int tiles = 0;
  for (int ty = 0; ty + 8 <= int(ref.size()) / cw; ty += 8)
    for (int tx = 0; tx + 8 <= cw; tx += 8) {
      double ma = 0, mb = 0, va = 0, vb = 0, cab = 0;
      for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 8; ++i) ma += ref[std::size_t(ty + j) * cw + tx + i], mb += est[std::size_t(ty + j) * cw + tx + i];
      ma /= 64, mb /= 64;
      for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 8; ++i) {
          const double da = ref[std::size_t(ty + j) * cw + tx + i] - ma, db = est[std::size_t(ty + j) * cw + tx + i] - mb;
          va += da * da, vb += db * db, cab += da * db;
        }
      va /= 63, vb /= 63, cab /= 63;
      total += (2 * ma * mb + c1) * (2 * cab + c2) / ((ma * ma + mb * mb + c1) * (va + vb + c2));
      ++tiles;
    }
  s.ssim = tiles ? total / tiles : 0.0;
  return s;
}

Image flat(std::uint8_t v) { return Image{8, 8, 1, std::vector<std::uint8_t>(64, v)}; }

// The lit page, drawn twice (every texture in view resident), and where it is: through the
// reading camera (test::BookOnScreen's), or through `view` with textures sized as folio sizes them.
std::vector<std::uint8_t> restFrame(platform::HeadlessDisplay& d, const std::string& tag, const Image& recto,
                                    int texture_size, PageOnScreen* where, int* texture_h = nullptr,
                                    std::optional<view::CameraView> view = std::nullopt,
                                    render::RendererOptions base = {}) {
  base.page_texture_size = texture_size;
  BookOnScreen b = view ? BookOnScreen(d, test::bookScene(kLeaves, kOpen), pages(tag, recto), *view, base)
                        : BookOnScreen(d, test::bookScene(kLeaves, kOpen), pages(tag, recto), true, base);
  b.draw();
  b.draw();
  if (where) *where = locatePage(b);
  if (texture_h) *texture_h = b.renderer->pageTextureHeight();
  std::printf("  %s: page textures %dx%d\n", tag.c_str(), b.renderer->pageTextureWidth(), b.renderer->pageTextureHeight());
  return d.frame();
}

// The test page at rest, lit, and the all-white and all-black books it is normalised by; where
// the page is (it must lie flat and axis-aligned on screen) and its score against the area
// average. view: as restFrame (none: the reading camera). Tags are prefixed with `tag`.
struct AtRest {
  PageOnScreen page;
  int texture_h = 0;
  std::vector<std::uint8_t> white, black;
  Score score;
};
void measureAtRest(platform::HeadlessDisplay& d, const std::string& tag, std::optional<view::CameraView> view,
                   const view::PagePixels& on, const Image& source, AtRest& out) {
  out.white = restFrame(d, tag + "white", flat(255), 0, nullptr, nullptr, view);
  out.black = restFrame(d, tag + "black", flat(0), 0, nullptr, nullptr, view);
  const auto text = restFrame(d, tag + "text", source, 0, &out.page, &out.texture_h, view);
  ASSERT_LT(out.page.residual, 0.5f) << "the page at rest is not flat on screen";
  ASSERT_LT(std::abs(out.page.map(0, 1)) + std::abs(out.page.map(1, 0)), 0.5f) << "the page is not axis-aligned";
  out.score = compare(out.page, source, text, out.white, out.black, d.width(), d.height());
  std::printf("%s camera %dx%d: page %.1fx%.1f px on screen, source %dx%d, texture %d tall: "
              "PSNR %.2f dB, SSIM %.4f over %ld px\n",
              view ? view::viewName(*view) : "reading", d.width(), d.height(), on.width, on.height, source.width,
              source.height, out.texture_h, out.score.psnr, out.score.ssim, out.score.pixels);
}

TEST(SharpText, ReadingCameraAtRestMatchesTheAreaAverage) {
  constexpr int kW = 640, kH = 480;
  FOLIO_OPEN_DISPLAY_OR_SKIP(d, kW, kH);
  const view::PagePixels on = view::pageOnScreen(view::CameraView::Reading, kPageW, kPageH, kW, kH);
  const Image source = testPage(int(std::ceil(on.width)), int(std::ceil(on.height)));
  AtRest r;
  ASSERT_NO_FATAL_FAILURE(measureAtRest(*d, "", std::nullopt, on, source, r));
  const PageOnScreen& page = r.page;
  const auto &white = r.white, &black = r.black;
  const Score& s = r.score;
  const int tex_h = r.texture_h;
  EXPECT_GT(s.pixels, long(0.8 * on.width * on.height) - 4 * long(on.width + on.height));
  // The same page through textures half as large: the measure must tell them apart.
  const auto half = restFrame(*d, "half", source, tex_h / 2, nullptr);
  const Score h = compare(page, source, half, white, black, kW, kH);
  std::printf("  textures at half size: PSNR %.2f dB, SSIM %.4f\n", h.psnr, h.ssim);
  // Measured 36.8 dB / 0.9994 (llvmpipe, Mesa 22.3.6); the textures before this test (powers of
  // two, 256x512 here) gave 14.8 dB, anisotropic filtering at rest 13.8, half-size textures 11.0.
  EXPECT_GT(s.psnr, kBoundDb);
  EXPECT_GT(s.ssim, 0.99);
  EXPECT_LT(h.psnr, kBoundDb - 10.0);
  // Anisotropic filtering asked for (llvmpipe gets none by default): the page at rest keeps
  // trilinear filtering, so the same figure.
  float aniso = 1.0f;
  const auto tilted = [&] {
    render::RendererOptions base;
    base.anisotropy = 4.0f;
    BookOnScreen b(*d, test::bookScene(kLeaves, kOpen), pages("aniso", source), /*reading_camera=*/true, base);
    b.draw();
    b.draw();
    aniso = b.renderer->anisotropy();
    return d->frame();
  }();
  const Score a = compare(page, source, tilted, white, black, kW, kH);
  std::printf("  anisotropy %.0f for the page in hand: at rest PSNR %.2f dB, SSIM %.4f\n", double(aniso), a.psnr, a.ssim);
  EXPECT_GT(aniso, 1.0f) << "the driver has no EXT_texture_filter_anisotropic";
  EXPECT_GT(a.psnr, kBoundDb);
}

// The portrait reader's default view (the page camera: one page across the screen's width)
// magnifies the page most: textures sized for it (RendererOptions::camera_view, as folio sets
// it), gray here (the test page is one-channel, so GL_LUMINANCE), must keep the text as sharp.
TEST(SharpText, PageCameraOnAPortraitScreenAtRestMatchesTheAreaAverage) {
  constexpr int kW = 480, kH = 640;
  FOLIO_OPEN_DISPLAY_OR_SKIP(d, kW, kH);
  const view::CameraView kView = view::CameraView::Page;
  const view::PagePixels on = view::pageOnScreen(kView, kPageW, kPageH, kW, kH);
  const Image source = testPage(int(std::ceil(on.width)), int(std::ceil(on.height)));
  AtRest r;
  ASSERT_NO_FATAL_FAILURE(measureAtRest(*d, "p", kView, on, source, r));
  const PageOnScreen& page = r.page;
  const auto &white = r.white, &black = r.black;
  const Score& s = r.score;
  const int tex_h = r.texture_h;
  EXPECT_GE(tex_h, int(std::ceil(on.height)));
  EXPECT_GT(s.pixels, long(0.8 * on.width * on.height) - 4 * long(on.width + on.height));
  EXPECT_GT(s.psnr, kBoundDb);
  EXPECT_GT(s.ssim, 0.99);
  // Textures sized only for the spread and reading views (before the camera on screen counted):
  // magnified at rest, which the measure must tell apart.
  render::RendererOptions old;
  old.camera_view = view::CameraView::Reading;
  const auto magnified = restFrame(*d, "pmag", source, 0, nullptr, nullptr, kView, old);
  const Score m = compare(page, source, magnified, white, black, kW, kH);
  std::printf("  textures for the spread and reading views only: PSNR %.2f dB, SSIM %.4f\n", m.psnr, m.ssim);
  EXPECT_LT(m.psnr, kBoundDb - 10.0);
}

}  // namespace
}  // namespace sharp_text_test
}  // namespace folio
