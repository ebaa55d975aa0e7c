// folio-frame-bench: the frame-time distribution of the page-turn tour (assets/sample/tour.gesture)
// on a 400-page book, headless (llvmpipe), page images decoded in the frame that needs them (the
// old path) and on the decode worker. Each mode opens a fresh book (cold: only the opening's pages
// resident), replays the tour, lets the book rest and prefetch as the live loop does, and replays
// it again (warm). A frame's time is the wall time of reader::FrameLoop::frame(): input, step,
// mesh, draw, present (the headless present reads the frame back). Also counts heap allocations
// per frame with folio-bench's counter (tests/support/alloc_counter*.cpp: operator new and
// malloc/calloc/realloc wrapped at link time, on every thread: the worker's decodes included).
//
// The first mode in a process also builds the GL driver's state (llvmpipe's shader variants), so
// `--only frame` and `--only worker`, each in its own process, give the fair cold figures.
//
// The book (200 leaves of synthetic text pages, 990x1404 gray PNG, the sample book's size) is made
// once in --dir. Not a test: it prints figures.
//   cmake --build build/host --target folio-frame-bench && build/host/folio-frame-bench
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "book/book_folder.h"
#include "image/image.h"
#include "input/gesture_driver.h"
#include "input/gesture_script.h"
#include "input/touch_source.h"
#include "mesh/book_mesh.h"
#include "platform/headless/headless_display.h"
#include "reader/frame_loop.h"
#include "reader/reader.h"
#include "render/renderer.h"
#include "sim/simulation.h"
#include "support/alloc_counter.h"
#include "tools/tool_main.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using folio::tools::percentile;

constexpr int kLeaves = 200, kPageW = 990, kPageH = 1404;

// A page of "text": lines of dark words of random widths on white, margins, a page number bar.
folio::Image textPage(int index) {
  folio::Image img{kPageW, kPageH, 1, std::vector<std::uint8_t>(std::size_t(kPageW) * kPageH, 250)};
  std::uint32_t seed = 2654435761u * std::uint32_t(index + 1);
  auto next = [&] { return (seed = seed * 1664525u + 1013904223u) >> 8; };
  for (int top = 110; top + 18 < kPageH - 110; top += 30) {
    int x = 90;
    const int end = kPageW - 90 - int(next() % 200 == 0 ? 400 : 0);
    while (x < end) {
      const int wlen = 18 + int(next() % 110);
      const int stop = std::min(end, x + wlen);
      for (int y = top; y < top + 18; ++y)
        for (int u = x; u < stop; ++u)
          img.pixels[std::size_t(y) * kPageW + u] = std::uint8_t(20 + next() % 60);
      x = stop + 14;
    }
  }
  return img;
}

// The book folder, made once (book.ini is written last: its presence means complete).
void ensureBook(const std::string& dir) {
  if (fs::exists(fs::path(dir) / "book.ini")) return;
  fs::create_directories(fs::path(dir) / "pages");
  std::fprintf(stderr, "folio-frame-bench: writing %d pages into %s ...\n", 2 * kLeaves, dir.c_str());
  for (int i = 0; i < 2 * kLeaves; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "pages/%03d.png", i + 1);
    folio::writePng((fs::path(dir) / name).string(), textPage(i));
  }
  std::ofstream(fs::path(dir) / "book.ini")
      << "# folio-frame-bench's synthetic book: 400 pages of text-like blocks\n[book]\nleaves = "
      << kLeaves << "\nwidth_mm = 148\nheight_mm = 210\nopen_at_leaf = " << kLeaves / 2
      << "\npaper = book\n[cover]\ntype = soft\n[pages]\npattern = pages/%03d.png\n";
}

struct Run {
  std::vector<double> ms;         // every frame's wall time
  long uploads_in_frames = 0;     // page textures uploaded by frames (decoded there, or finished by the worker)
  long frames_with_uploads = 0;
  double upload_frame_max = 0.0;  // the slowest frame that uploaded a page
  long allocations = 0, alloc_frames_max = 0;
};

struct Mode {
  const char* name;
  bool thread;
};

Run tour(folio::reader::FrameLoop& loop, folio::render::Renderer& renderer,
         const std::vector<folio::input::TouchEvent>& script, double start_ms, double dt_ms) {
  std::vector<folio::input::TouchEvent> events = script;
  for (auto& e : events) e.t_ms += start_ms;
  folio::input::ReplayTouchSource source(std::move(events));
  Run r;
  r.ms.reserve(4096);
  const double last = source.lastEventMs();
  for (long f = 0; f < 4000; ++f) {
    const double now = start_ms + double(f) * dt_ms;
    const long up0 = renderer.cache().uploads();
    const long a0 = folio::test::allocationCount();
    const auto t0 = Clock::now();
    loop.frame(now, source);
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    const long allocs = folio::test::allocationCount() - a0;
    r.ms.push_back(ms);
    const long up = renderer.cache().uploads() - up0;
    r.uploads_in_frames += up;
    r.frames_with_uploads += up > 0;
    if (up > 0) r.upload_frame_max = std::max(r.upload_frame_max, ms);
    r.allocations += allocs;
    r.alloc_frames_max = std::max(r.alloc_frames_max, allocs);
    if (source.finished() && now >= last && !loop.busy()) break;
  }
  return r;
}

void print(const char* mode, const char* run, const Run& r) {
  std::printf("| %-22s | %-4s | %6zu | %7.2f | %7.2f | %7.2f | %ld in %ld frames | %7.2f | %ld |\n", mode,
              run, r.ms.size(), percentile(r.ms, 0.5), percentile(r.ms, 0.99),
              *std::max_element(r.ms.begin(), r.ms.end()), r.uploads_in_frames, r.frames_with_uploads,
              r.upload_frame_max, r.allocations);
}

int run(int argc, char** argv) {
  std::string dir = "/tmp/folio-frame-bench-book", gesture = std::string(FOLIO_SOURCE_DIR) + "/assets/sample/tour.gesture";
  int w = 936, h = 702;
  std::string only;  // "frame" or "worker": one mode (each in a fresh process is the fair cold)
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--dir" && i + 1 < argc) dir = argv[++i];
    else if (a == "--gesture" && i + 1 < argc) gesture = argv[++i];
    else if (a == "--only" && i + 1 < argc) only = argv[++i];
    else if (a == "--size" && i + 1 < argc && std::sscanf(argv[++i], "%dx%d", &w, &h) == 2) {
    } else {
      std::fprintf(stderr, "usage: folio-frame-bench [--dir DIR] [--gesture FILE] [--size WxH] [--only frame|worker]\n");
      return 2;
    }
  }
  ensureBook(dir);
  const folio::book::BookFolder folder = folio::book::loadBookFolder(dir);
  const auto script = folio::input::loadGestureFile(gesture);
  auto display = folio::platform::HeadlessDisplay::open(w, h);
  std::printf("folio-frame-bench: the tour (%s) on a %zu-page book (%dx%d px pages), %dx%d, %s\n\n",
              fs::path(gesture).filename().c_str(), folder.pages.size(), folder.page_width_px,
              folder.page_height_px, w, h, display->rendererName().c_str());
  std::printf("| page decode            | run  | frames | median ms | p99 ms | max ms | page uploads | slowest frame with an upload, ms | allocations |\n"
              "|---|---|---|---|---|---|---|---|---|\n");
  for (const Mode mode : {Mode{"in the frame (before)", false}, Mode{"decode worker", true}}) {
    if ((only == "frame" && mode.thread) || (only == "worker" && !mode.thread)) continue;
    auto sim = folio::sim::createSimulation(folder.scene);
    const auto& book = *folder.scene.book;
    const float page_w = float(book.width_mm * 1e-3), page_h = float(book.height_mm * 1e-3);
    const auto camera = folio::input::GestureDriver::flatSpreadCamera(*sim, float(w) / float(h));
    folio::mesh::BookMesh mesh(*sim);
    folio::render::RendererOptions ro;
    ro.width = w;
    ro.height = h;
    ro.page_width = page_w;
    ro.page_height = page_h;
    ro.opacity = folder.scene.paper.opacity;
    for (const auto& p : folder.pages) ro.pages.push_back({p.path, false, p.width, p.height, p.channels});
    ro.shadow_size = 0;
    ro.soft_cover = true;
    ro.decode_thread = mode.thread;
    display->beginFrame();
    folio::render::Renderer renderer(ro, mesh);
    folio::reader::ReaderOptions rdo;
    rdo.gestures.screen_width_px = w;
    rdo.gestures.screen_height_px = h;
    rdo.gestures.dpi = 300.0f * float(w) / 1872.0f;  // a 1872-px 300-dpi panel, scaled
    folio::reader::Reader reader(*sim, camera, rdo);
    folio::reader::FrameLoopOptions fo;
    fo.step_ms = folder.scene.sim.dt * 1e3;
    folio::reader::FrameLoop loop(reader, *sim, mesh, renderer, *display, camera, fo);
    const double dt = fo.step_ms;
    const Run cold = tour(loop, renderer, script, 0.0, dt);
    while (loop.prefetch()) {
    }  // at rest: the live loop's prefetch
    const double start = double(cold.ms.size() + 60) * dt;
    const Run warm = tour(loop, renderer, script, start, dt);
    print(mode.name, "cold", cold);
    print(mode.name, "warm", warm);
    std::fflush(stdout);
  }
  std::printf("\nframe = reader::FrameLoop::frame() wall time (input, step, mesh, draw, present + read-back);\n"
              "page uploads = textures uploaded inside frames (before: each one decoded there too);\n"
              "allocations = operator new + wrapped malloc/calloc/realloc, all threads, summed over the run.\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return folio::tools::runTool("folio-frame-bench", [&] { return run(argc, argv); });
}
