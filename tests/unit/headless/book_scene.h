#pragma once
// A test book on the headless display: a small book whose page images are generated here (each
// image one flat, distinct colour), its simulation, mesh and renderer, and the independent
// checks the screenshot tests use (a CPU rasterisation of the mesh through the same camera,
// colour identification of a pixel).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "book/book_file.h"
#include "image/image.h"
#include "mesh/book_mesh.h"
#include "platform/headless/headless_display.h"
#include "reader/turn_lifecycle.h"
#include "render/renderer.h"
#include "sim/simulation.h"
#include "support/scenes.h"
#include "view/camera.h"

namespace folio::test {

// Opens the headless display or skips the test (the only reason to skip: no EGL surfaceless).
#define FOLIO_OPEN_DISPLAY_OR_SKIP(var, w, h)                                   \
  std::unique_ptr<platform::HeadlessDisplay> var;                               \
  try {                                                                         \
    var = platform::HeadlessDisplay::open(w, h);                                \
  } catch (const platform::NoDisplayError& e) {                                 \
    GTEST_SKIP() << "EGL surfaceless is unavailable: " << e.what();             \
  }

// The colour of image i: hues spread around the circle, saturated, bright.
inline Eigen::Vector3f pageColor(int i, int count) {
  const float h = 6.0f * float(i) / float(count);
  const int k = int(h) % 6;
  const float f = h - std::floor(h);
  const float hi = 1.0f, lo = 0.25f, up = lo + (hi - lo) * f, down = hi - (hi - lo) * f;
  switch (k) {
    case 0: return {hi, up, lo};
    case 1: return {down, hi, lo};
    case 2: return {lo, hi, up};
    case 3: return {lo, down, hi};
    case 4: return {up, lo, hi};
    default: return {hi, lo, down};
  }
}

// Writes `count` flat-coloured PNGs (small: the renderer resizes them) into a fresh folder;
// `paint`, when given, colours pixel (u, v) of image i instead (u, v in [0, 1), top-left origin).
inline std::vector<render::PageSource> makePages(
    const std::string& tag, int count, std::vector<Eigen::Vector3f>* colors = nullptr,
    std::function<Eigen::Vector3f(int, float, float)> paint = {}) {
  const auto dir = std::filesystem::temp_directory_path() / ("folio_render_" + tag);
  std::filesystem::create_directories(dir);
  std::vector<render::PageSource> pages;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3f c = colors && int(colors->size()) > i ? (*colors)[std::size_t(i)] : pageColor(i, count);
    Image img;
    img.width = paint ? 96 : 37;
    img.height = paint ? 136 : 52;
    img.channels = 3;
    img.pixels.resize(std::size_t(img.width) * img.height * 3);
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const Eigen::Vector3f px =
            paint ? paint(i, (x + 0.5f) / float(img.width), (y + 0.5f) / float(img.height)) : c;
        for (int k = 0; k < 3; ++k)
          img.pixels[(std::size_t(y) * img.width + x) * 3 + std::size_t(k)] = std::uint8_t(px[k] * 255.0f + 0.5f);
      }
    const std::string path = (dir / ("page_" + std::to_string(i) + ".png")).string();
    writePng(path, img);
    pages.push_back({path, false});
  }
  return pages;
}

inline book::SceneSpec bookScene(int leaves, int open_at, const std::string& cover = "soft") {
  return book::parseSceneText("[book]\nleaves = " + std::to_string(leaves) +
                                  "\nwidth_mm = 148\nheight_mm = 210\nopen_at_leaf = " +
                                  std::to_string(open_at) + "\npaper = book\n[cover]\ntype = " + cover +
                                  "\n",
                              "test-book.ini");
}

// Simulation + mesh + renderer of one test book on one display.
struct BookOnScreen {
  book::SceneSpec scene;
  std::unique_ptr<sim::Simulation> sim;
  std::unique_ptr<mesh::BookMesh> mesh;
  std::unique_ptr<render::Renderer> renderer;
  reader::TurnLifecycle turns;  // merges released pages as the reader does
  view::Camera camera;
  platform::HeadlessDisplay* display = nullptr;

  BookOnScreen(platform::HeadlessDisplay& d, const book::SceneSpec& s,
               std::vector<render::PageSource> pages, bool reading_camera = false,
               render::RendererOptions base = {})
      : scene(s), display(&d) {
    const float w = float(scene.book->width_mm * 1e-3), h = float(scene.book->height_mm * 1e-3);
    const float aspect = float(d.width()) / float(d.height());
    open(reading_camera ? view::Camera::readingForBook(w, h, aspect)
                        : view::Camera::fitBook(w, h, aspect, view::Camera::kDefaultElevationDeg),
         std::move(pages), std::move(base));
  }
  // Through one of the reader's cameras (view::Camera::forBook), its page textures sized for it
  // as folio sizes them (RendererOptions::camera_view), unless base says otherwise.
  BookOnScreen(platform::HeadlessDisplay& d, const book::SceneSpec& s,
               std::vector<render::PageSource> pages, view::CameraView view,
               render::RendererOptions base = {})
      : scene(s), display(&d) {
    const float w = float(scene.book->width_mm * 1e-3), h = float(scene.book->height_mm * 1e-3);
    if (!base.camera_view) base.camera_view = view;
    open(view::Camera::forBook(view, w, h, float(d.width()) / float(d.height())), std::move(pages),
         std::move(base));
  }

  void open(const view::Camera& cam, std::vector<render::PageSource> pages, render::RendererOptions base) {
    platform::HeadlessDisplay& d = *display;
    sim = sim::createSimulation(scene);
    for (int f = 0; f < 1200; ++f)
      if (sim->step().at_rest) break;
    mesh = std::make_unique<mesh::BookMesh>(*sim);
    const float w = float(scene.book->width_mm * 1e-3), h = float(scene.book->height_mm * 1e-3);
    camera = cam;
    base.width = d.width();
    base.height = d.height();
    base.page_width = w;
    base.page_height = h;
    base.opacity = scene.paper.opacity;
    base.pages = std::move(pages);
    base.soft_cover = scene.cover.type == book::CoverType::Soft;
    d.beginFrame();
    renderer = std::make_unique<render::Renderer>(base, *mesh);
  }

  // Advances the simulation one frame and updates the mesh (and the GPU copy).
  sim::StepInfo step() {
    const sim::StepInfo info = turns.step(*sim);
    if (mesh->update(*sim)) {
      display->beginFrame();
      renderer->upload(*mesh);
    }
    return info;
  }
  void settle(int max_frames = 1200) {
    for (int f = 0; f < max_frames; ++f)
      if (step().at_rest) return;
  }
  render::FrameStats draw(render::Output out = render::Output::Color) {
    display->beginFrame();
    const render::FrameStats st = renderer->draw(*mesh, camera, nullptr, out);
    display->present(nullptr);
    return st;
  }
  // The test hand (tests/support/scenes.h): s in [0, 1] of a right-to-left turn.
  void hold(double s) {
    const sim::SimParams& p = sim->params();
    const int node = p.grid_x * (p.grid_y + 1) + p.grid_y / 2;
    sim->setGrab(0, node, turnArc(p, s, 0.5 * p.height));
  }
  void turn(double upto, int frames = 45) {
    if (!sim->hasActivePage()) {
      ASSERT_TRUE(sim->beginActivePage(sim::Side::Right));
    }
    for (int f = 0; f <= frames; ++f) {
      hold(upto * f / frames);
      step();
    }
  }
  void release() { sim->releaseGrab(0); }

  // With FOLIO_TEST_DUMP=DIR set, writes the last frame to DIR/name.png (for looking at failures).
  void dump(const std::string& name) const {
    const char* dir = std::getenv("FOLIO_TEST_DUMP");
    if (!dir) return;
    Image img;
    img.width = display->width();
    img.height = display->height();
    img.channels = 4;
    img.pixels = display->frame();
    writePng(std::string(dir) + "/" + name + ".png", img);
  }

  Eigen::Vector3f pixel(int x, int y) const {
    const auto& f = display->frame();
    const std::size_t i = (std::size_t(y) * display->width() + x) * 4;
    return {f[i] / 255.0f, f[i + 1] / 255.0f, f[i + 2] / 255.0f};
  }
  // Pixel of a world point, (-1, -1) when off screen.
  Eigen::Vector2i screenOf(const Eigen::Vector3f& p) const {
    const Eigen::Vector2f s = camera.project(p);
    const int x = int(s.x() * display->width()), y = int(s.y() * display->height());
    if (!(x >= 0 && y >= 0 && x < display->width() && y < display->height())) return {-1, -1};
    return {x, y};
  }
};

// Background: the renderer's clear colour, sRGB bytes.
inline bool isBackground(const Eigen::Vector3f& c, const render::RendererOptions& o) {
  return (c - o.clear_color).cwiseAbs().maxCoeff() < 3.0f / 255.0f;
}

// CPU rasterisation of the given parts' triangles through the camera: 1 where a triangle covers
// the pixel centre (y down, as the frame).
inline std::vector<std::uint8_t> meshMask(const mesh::BookMesh& m, const view::Camera& cam, int w, int h,
                                          std::initializer_list<mesh::Part> parts = {}) {
  std::vector<std::uint8_t> mask(std::size_t(w) * h, 0);
  const std::uint16_t* idx = m.indices();
  for (const mesh::DrawRange& r : m.ranges()) {
    if (r.index_count <= 0) continue;
    if (parts.size() && std::find(parts.begin(), parts.end(), r.part) == parts.end()) continue;
    for (int t = r.first_index; t < r.first_index + r.index_count; t += 3) {
      Eigen::Vector2f s[3];
      bool ok = true;
      for (int k = 0; k < 3; ++k) {
        const mesh::Vertex& v = m.vertices()[idx[t + k]];
        const Eigen::Vector2f p = cam.project({v.pos[0], v.pos[1], v.pos[2]});
        if (!p.allFinite()) ok = false;
        s[k] = {p.x() * w, p.y() * h};
      }
      if (!ok) continue;
      const float area = (s[1] - s[0]).x() * (s[2] - s[0]).y() - (s[1] - s[0]).y() * (s[2] - s[0]).x();
      if (std::abs(area) < 1e-9f) continue;
      const int x0 = std::max(0, int(std::floor(std::min({s[0].x(), s[1].x(), s[2].x()}))));
      const int x1 = std::min(w - 1, int(std::ceil(std::max({s[0].x(), s[1].x(), s[2].x()}))));
      const int y0 = std::max(0, int(std::floor(std::min({s[0].y(), s[1].y(), s[2].y()}))));
      const int y1 = std::min(h - 1, int(std::ceil(std::max({s[0].y(), s[1].y(), s[2].y()}))));
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const Eigen::Vector2f p(x + 0.5f, y + 0.5f);
          float e[3];
          for (int k = 0; k < 3; ++k) {
            const Eigen::Vector2f a = s[k], b = s[(k + 1) % 3];
            e[k] = ((b - a).x() * (p - a).y() - (b - a).y() * (p - a).x()) / area;
          }
          if (e[0] >= 0 && e[1] >= 0 && e[2] >= 0) mask[std::size_t(y) * w + x] = 1;
        }
    }
  }
  return mask;
}

// Per pixel, what the nearest triangle is (CPU rasterisation with a depth test, pixel centres):
// its part (or -1 for none) and the cosine between its normal, turned towards the camera, and
// the direction to `light` (< 0: the side seen faces away from the light).
struct PixelClass {
  int part = -1;
  float depth = 1e30f;
  float light_cos = 0.0f;
  Eigen::Vector2f uv = Eigen::Vector2f::Zero();  // interpolated (screen-space barycentrics)
};
inline std::vector<PixelClass> classifyPixels(const mesh::BookMesh& m, const view::Camera& cam, int w, int h,
                                              const Eigen::Vector3f& light) {
  std::vector<PixelClass> out(std::size_t(w) * h);
  const std::uint16_t* idx = m.indices();
  for (const mesh::DrawRange& r : m.ranges()) {
    for (int t = r.first_index; t < r.first_index + r.index_count; t += 3) {
      Eigen::Vector2f s[3];
      Eigen::Vector3f p[3], n = Eigen::Vector3f::Zero();
      Eigen::Vector2f uv[3];
      float z[3];
      bool ok = true;
      for (int k = 0; k < 3; ++k) {
        const mesh::Vertex& v = m.vertices()[idx[t + k]];
        p[k] = Eigen::Vector3f(v.pos[0], v.pos[1], v.pos[2]);
        n += Eigen::Vector3f(v.normal[0], v.normal[1], v.normal[2]);
        uv[k] = Eigen::Vector2f(v.uv[0], v.uv[1]);
        const Eigen::Vector2f q = cam.project(p[k]);
        ok = ok && q.allFinite();
        s[k] = {q.x() * w, q.y() * h};
        z[k] = cam.depth(p[k]);
      }
      if (!ok) continue;
      const Eigen::Vector3f c = (p[0] + p[1] + p[2]) / 3.0f;
      n.normalize();
      if (n.dot(cam.eye() - c) < 0.0f) n = -n;
      const float lc = n.dot((light - c).normalized());
      const float area = (s[1] - s[0]).x() * (s[2] - s[0]).y() - (s[1] - s[0]).y() * (s[2] - s[0]).x();
      if (std::abs(area) < 1e-9f) continue;
      const int x0 = std::max(0, int(std::floor(std::min({s[0].x(), s[1].x(), s[2].x()}))));
      const int x1 = std::min(w - 1, int(std::ceil(std::max({s[0].x(), s[1].x(), s[2].x()}))));
      const int y0 = std::max(0, int(std::floor(std::min({s[0].y(), s[1].y(), s[2].y()}))));
      const int y1 = std::min(h - 1, int(std::ceil(std::max({s[0].y(), s[1].y(), s[2].y()}))));
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const Eigen::Vector2f q(x + 0.5f, y + 0.5f);
          float e[3];
          for (int k = 0; k < 3; ++k) {
            const Eigen::Vector2f a = s[(k + 1) % 3], b = s[(k + 2) % 3];
            e[k] = ((b - a).x() * (q - a).y() - (b - a).y() * (q - a).x()) / area;
          }
          if (e[0] < 0 || e[1] < 0 || e[2] < 0) continue;
          const float d = e[0] * z[0] + e[1] * z[1] + e[2] * z[2];
          PixelClass& pc = out[std::size_t(y) * w + x];
          if (d < pc.depth) pc = {int(r.part), d, lc, e[0] * uv[0] + e[1] * uv[1] + e[2] * uv[2]};
        }
    }
  }
  return out;
}

// Chromaticity (r, g, b) / (r + g + b): independent of how brightly a page is lit.
inline Eigen::Vector3f chroma(const Eigen::Vector3f& c) { return c / std::max(1e-4f, c.sum()); }

// Index of the page colour closest in chromaticity to the sRGB pixel c (colours are linear
// image values, c the rendered sRGB pixel; both compared as chromaticity of linear light).
inline int closestPage(const Eigen::Vector3f& c, int count) {
  const Eigen::Vector3f lin = c.array().pow(2.2f).matrix();
  int best = -1;
  float best_d = 1e9f;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3f pc = pageColor(i, count).array().pow(2.2f).matrix();
    const float d = (chroma(lin) - chroma(pc)).norm();
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

}  // namespace folio::test
