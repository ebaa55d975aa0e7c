// Render bench (not a test): the headless renderer on the sample book during one page turn
// (assets/sample/turn.gesture through the default camera), at 1404x1872 and 1872x1404, with
// llvmpipe on one thread (LP_NUM_THREADS=1 unless already set). Prints medians over the frames
// of the turn: full-frame time, e-ink partial-frame time, draw calls, texture memory and the
// e-ink partial-update area per frame (eink::UpdatePolicy, gray16 at rest).
// FOLIO_BENCH_NO_SHADOWS=1 turns the shadow map off (to see what it costs); FOLIO_BENCH_ANISOTROPY=N
// sets the page in hand's anisotropic filtering (1: none), FOLIO_BENCH_POT_TEXTURES=1 the
// power-of-two page textures of a driver without OES_texture_npot, FOLIO_BENCH_RGB_TEXTURES=1 RGB
// page textures for the (gray) sample book.
//   cmake --build build/host --target bench_render && build/host/tests/unit/headless/bench_render
#include <GLES2/gl2.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "book/book_folder.h"
#include "eink/eink.h"
#include "input/gesture_driver.h"
#include "input/gesture_script.h"
#include "mesh/book_mesh.h"
#include "platform/headless/headless_display.h"
#include "reader/turn_lifecycle.h"
#include "render/renderer.h"
#include "sim/simulation.h"

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

using Clock = std::chrono::steady_clock;
// CPU time of the whole process (llvmpipe's threads included): robust to other jobs on the machine.
double cpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}
double ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

void bench(const folio::book::BookFolder& folder, const std::vector<folio::input::TouchEvent>& events,
           int w, int h, bool eink) {
  auto display = folio::platform::HeadlessDisplay::open(w, h);
  auto sim = folio::sim::createSimulation(folder.scene);
  const float aspect = float(w) / float(h);
  const auto camera = folio::input::GestureDriver::flatSpreadCamera(*sim, aspect);
  folio::input::GestureDriver driver(*sim, camera);
  folio::mesh::BookMesh mesh(*sim);
  folio::render::RendererOptions o;
  o.width = w;
  o.height = h;
  o.page_width = folder.scene.book->width_mm * 1e-3;
  o.page_height = folder.scene.book->height_mm * 1e-3;
  o.opacity = folder.scene.paper.opacity;
  for (const auto& p : folder.pages)
    o.pages.push_back({p.path,
                       p.state != folio::book::PageImage::State::Ok && p.state != folio::book::PageImage::State::Blank,
                       p.width, p.height, p.channels});
  o.camera_view = folio::view::defaultView(aspect);  // textures sized as folio sizes them
  if (std::getenv("FOLIO_BENCH_RGB_TEXTURES")) o.page_channels = 3;
  o.eink = eink;
  o.soft_cover = folder.scene.cover.type == folio::book::CoverType::Soft;
  o.shadows = !std::getenv("FOLIO_BENCH_NO_SHADOWS");
  if (const char* s = std::getenv("FOLIO_BENCH_SHADOW_SIZE")) o.shadow_size = std::atoi(s);
  if (const char* s = std::getenv("FOLIO_BENCH_ANISOTROPY")) o.anisotropy = float(std::atof(s));
  o.force_pot_textures = std::getenv("FOLIO_BENCH_POT_TEXTURES") != nullptr;
  display->beginFrame();
  folio::render::Renderer renderer(o, mesh);
  folio::eink::UpdatePolicy policy({w, h});

  std::vector<double> frame_ms, cpu_ms, area_pct;
  std::vector<int> calls;
  std::size_t next = 0;
  const double dt = folder.scene.sim.dt;
  bool first = true;
  folio::reader::TurnLifecycle turns;
  for (long f = 0; f < 2000; ++f) {
    const double t_ms = double(f) * dt * 1e3;
    while (next < events.size() && events[next].t_ms <= t_ms) driver.apply(events[next++]);
    driver.follow();
    const folio::sim::StepInfo info = turns.step(*sim);
    const bool changed = mesh.update(*sim);
    display->beginFrame();
    if (changed) renderer.upload(mesh);
    folio::Rect region{0, 0, w, h};
    folio::render::Output out = folio::render::Output::Color;
    bool draw = true;
    if (eink) {
      const folio::Rect damage = first ? region : renderer.damage(mesh, camera);
      const folio::eink::Update u = policy.next({changed, damage, info.merged, false});
      draw = u.draw;
      region = u.region;
      out = u.levels == folio::eink::Levels::kMono ? folio::render::Output::Mono : folio::render::Output::Gray16;
      if (!first && (changed || u.draw)) area_pct.push_back(100.0 * double(u.region.area()) / (double(w) * h));
    }
    if (draw) {
      const auto t0 = Clock::now();
      const double c0 = cpuMs();
      const folio::render::FrameStats st = renderer.draw(mesh, camera, &region, out);
      glFinish();
      const double c1 = cpuMs();
      const auto t1 = Clock::now();
      if (!first && (changed || eink)) {
        frame_ms.push_back(ms(t0, t1));
        cpu_ms.push_back(c1 - c0);
        calls.push_back(st.draw_calls);
      }
    }
    first = false;
    if (next >= events.size() && info.at_rest && !changed) break;
  }
  std::vector<double> calls_d(calls.begin(), calls.end());
  std::printf("%4dx%-4d %-6s frames %3zu  frame median %7.2f ms wall, %7.2f ms CPU  draw calls median %2.0f  "
              "texture memory %5.1f MiB (pages %dx%d, anisotropy %.0f)",
              w, h, eink ? "e-ink" : "colour", frame_ms.size(), median(frame_ms), median(cpu_ms), median(calls_d),
              double(renderer.textureBytes()) / 1048576.0, renderer.pageTextureWidth(),
              renderer.pageTextureHeight(), double(renderer.anisotropy()));
  if (eink) {
    double mean = 0;
    for (double a : area_pct) mean += a;
    std::printf("  update area median %5.1f%% mean %5.1f%% max %5.1f%% of the display",
                median(area_pct), area_pct.empty() ? 0.0 : mean / double(area_pct.size()),
                area_pct.empty() ? 0.0 : *std::max_element(area_pct.begin(), area_pct.end()));
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  setenv("LP_NUM_THREADS", "1", 0);
  const std::string root = FOLIO_SOURCE_DIR;
  const std::string book = argc > 1 ? argv[1] : root + "/assets/sample";
  const std::string gesture = argc > 2 ? argv[2] : root + "/assets/sample/turn.gesture";
  try {
    const auto folder = folio::book::loadBookFolder(book);
    const auto events = folio::input::loadGestureFile(gesture);
    std::printf("bench_render: %s, %s, LP_NUM_THREADS=%s\n", book.c_str(), gesture.c_str(),
                std::getenv("LP_NUM_THREADS"));
    const bool quick = argc > 3 && std::string(argv[3]) == "quick";  // one size, colour only
    for (const auto& [w, h] : {std::pair{1404, 1872}, std::pair{1872, 1404}})
      for (bool eink : {false, true})
        if (!quick || (w == 1404 && !eink)) bench(folder, events, w, h, eink);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_render: %s\n", e.what());
    return 2;
  }
  return 0;
}
