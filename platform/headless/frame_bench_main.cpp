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
//
// --cpu-marks: the CPU work of each tour frame bracketed by markers, for
// scripts/device-cost/render_cpu.sh (under qemu-user with the instruction-count plugin).
//
// --cost: the render cost of the tour instead (renderer's counting pass, FrameStats::cost) at
// 1404x1872 and 1872x1404 (or --size), single-threaded llvmpipe (LP_NUM_THREADS=1), with the
// fragment rate of llvmpipe on this machine and an estimate for a Cortex-A53 from counts made
// under qemu-aarch64 (A53Rates; --json: one JSON object a size on stdout as well).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <sys/syscall.h>
#include <unistd.h>

#include "book/book_folder.h"
#include "image/image.h"
#include "input/gesture_driver.h"
#include "input/gesture_script.h"
#include "input/touch_source.h"
#include "mesh/book_mesh.h"
#include "platform/headless/headless_display.h"
#include "reader/frame_loop.h"
#include "reader/reader.h"
#include "render/gl.h"
#include "render/renderer.h"
#include "sim/simulation.h"
#include "support/alloc_counter.h"
#include "support/gl_fragment_count.h"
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

// --- --cost ---------------------------------------------------------------------------------

// llvmpipe on a Cortex-A53 at 1.2 GHz, one core: nanoseconds per rasterized fragment of each
// pass, from counts (scripts/device-cost/render_cpu.sh, 2026-12-18: aarch64 instructions per
// fragment under qemu-aarch64 -cpu cortex-a53, the whole view at rest minus an 8x8 region, x
// llvm-mca's A53 CPI of the blocks that ran, llvmpipe's JIT code included, / 1.2 GHz): shadow
// pass 44.9 x 1.43, book pass 167.3 x 1.88. --a53-ns SHADOW,BOOK sets others.
struct A53Rates {
  double shadow_ns = 53.5, book_ns = 262.3;
};
// The full-screen pass (e-ink dither or copy; none in this bench's colour frames) is not counted
// there: this machine's textured fill rate divided by 38.2 (the step's A53/x86 time ratio, 19.1,
// x 2 for llvmpipe's 8-wide AVX2 against 4-wide NEON), the estimate the counts replaced.
constexpr double kA53PostFactor = 19.1 * 2.0;

struct Series {
  const char* name;
  std::vector<double> v;
};

double median(const std::vector<double>& v) { return percentile(v, 0.5); }

// Fragments per second of a full-screen triangle: flat colour (fill) and one bilinear texture
// fetch (the copy pass), each drawn `reps` times and waited for with glFinish.
struct FillRate {
  double flat = 0.0, textured = 0.0;  // fragments / s
};

FillRate measureFill(int w, int h) {
  static const char* const kAttr[] = {"a_pos", nullptr};
  const char* vs = "attribute vec2 a_pos; varying vec2 v_uv;\n"
                   "void main() { v_uv = a_pos * 0.5 + 0.5; gl_Position = vec4(a_pos, 0.0, 1.0); }\n";
  const char* fs_flat = "precision mediump float; varying vec2 v_uv;\n"
                        "void main() { gl_FragColor = vec4(v_uv, 0.5, 1.0); }\n";
  const char* fs_tex = "precision mediump float; varying vec2 v_uv; uniform sampler2D u_t;\n"
                       "void main() { gl_FragColor = texture2D(u_t, v_uv * 3.0); }\n";
  const GLuint flat = folio::render::buildProgram("fill-flat", vs, fs_flat, kAttr);
  const GLuint tex = folio::render::buildProgram("fill-tex", vs, fs_tex, kAttr);
  std::vector<std::uint8_t> texels(256 * 256 * 4);
  for (std::size_t i = 0; i < texels.size(); ++i) texels[i] = std::uint8_t(i * 2654435761u >> 24);
  GLuint t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, 256, 256, 0, GL_RGBA, GL_UNSIGNED_BYTE, texels.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
  const float tri[] = {-1.0f, -1.0f, 3.0f, -1.0f, -1.0f, 3.0f};
  GLuint vbo = 0;
  glGenBuffers(1, &vbo);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, sizeof(tri), tri, GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
  glDisableVertexAttribArray(1);
  glDisableVertexAttribArray(2);
  glViewport(0, 0, w, h);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_BLEND);
  auto rate = [&](GLuint prog) {
    glUseProgram(prog);
    if (prog == tex) glUniform1i(glGetUniformLocation(prog, "u_t"), 0);
    glDrawArrays(GL_TRIANGLES, 0, 3);  // builds the shader variant
    glFinish();
    // The fastest of 5 rounds of 4 draws: the machine is shared, a slower round is someone else's.
    double best = 0.0;
    for (int round = 0; round < 5; ++round) {
      const auto t0 = Clock::now();
      for (int i = 0; i < 4; ++i) glDrawArrays(GL_TRIANGLES, 0, 3);
      glFinish();
      best = std::max(best, 4.0 * w * h / std::chrono::duration<double>(Clock::now() - t0).count());
    }
    return best;
  };
  FillRate r;
  r.flat = rate(flat);
  r.textured = rate(tex);
  glDeleteBuffers(1, &vbo);
  glDeleteTextures(1, &t);
  glDeleteProgram(flat);
  glDeleteProgram(tex);
  return r;
}

// The renderer and reader of the --cost and --cpu-marks runs (counting pass on).
folio::render::RendererOptions costRendererOptions(const folio::book::BookFolder& folder, int w, int h) {
  const auto& book = *folder.scene.book;
  folio::render::RendererOptions ro;
  ro.width = w;
  ro.height = h;
  ro.page_width = float(book.width_mm * 1e-3);
  ro.page_height = float(book.height_mm * 1e-3);
  ro.opacity = folder.scene.paper.opacity;
  for (const auto& p : folder.pages) ro.pages.push_back({p.path, false, p.width, p.height, p.channels});
  ro.shadow_size = 0;
  ro.soft_cover = true;
  ro.count_fragments = true;
  ro.camera_view = folio::view::defaultView(float(w) / float(h));  // as folio's textures
  return ro;
}

folio::reader::ReaderOptions costReaderOptions(int w, int h) {
  folio::reader::ReaderOptions rdo;
  rdo.gestures.screen_width_px = w;
  rdo.gestures.screen_height_px = h;
  rdo.gestures.dpi = 300.0f * float(std::max(w, h)) / 1872.0f;
  return rdo;
}

int runCost(const folio::book::BookFolder& folder, const std::vector<folio::input::TouchEvent>& script,
            const std::vector<std::pair<int, int>>& sizes, bool json, const A53Rates& a53) {
  std::printf("folio-frame-bench --cost: the tour on a %zu-page book, LP_NUM_THREADS=%s; per drawn frame\n"
              "(fragments: projected area of every triangle drawn, the renderer's count_fragments)\n\n",
              folder.pages.size(), std::getenv("LP_NUM_THREADS"));
  for (const auto& [w, h] : sizes) {
    auto display = folio::platform::HeadlessDisplay::open(w, h);
    auto sim = folio::sim::createSimulation(folder.scene);
    const auto camera = folio::input::GestureDriver::defaultCamera(*sim, float(w) / float(h));
    folio::mesh::BookMesh mesh(*sim);
    display->beginFrame();
    folio::render::Renderer renderer(costRendererOptions(folder, w, h), mesh);
    folio::reader::Reader reader(*sim, camera, costReaderOptions(w, h));
    folio::reader::FrameLoopOptions fo;
    fo.step_ms = folder.scene.sim.dt * 1e3;
    folio::reader::FrameLoop loop(reader, *sim, mesh, renderer, *display, camera, fo);
    folio::input::ReplayTouchSource source(script);
    const double last = source.lastEventMs();
    Series calls{"draw calls", {}}, verts{"vertices", {}}, tris{"triangles", {}},
        tex{"texture bytes uploaded", {}}, vbytes{"vertex bytes uploaded", {}},
        shadow{"fragments, shadow pass", {}}, scene{"fragments, book pass", {}},
        post{"fragments, full-screen pass", {}}, total{"fragments, all passes", {}},
        over{"overdraw (book + full-screen / screen px)", {}}, region{"region redrawn, px", {}},
        sampled{"texture bytes sampled (page images)", {}};
    long frames = 0;
    for (long f = 0; f < 4000; ++f, ++frames) {
      const double now = double(f) * fo.step_ms;
      const folio::reader::FrameResult r = loop.frame(now, source);
      if (r.drawn) {
        const folio::render::FrameCost& c = r.cost;
        auto sum = [](const folio::render::FrameCost& k, auto field) {
          return double(k.shadow.*field + k.scene.*field + k.post.*field);
        };
        calls.v.push_back(double(r.draw_calls));
        verts.v.push_back(sum(c, &folio::render::PassCost::vertices));
        tris.v.push_back(sum(c, &folio::render::PassCost::triangles));
        tex.v.push_back(double(c.texture_bytes_uploaded));
        vbytes.v.push_back(double(c.vertex_bytes_uploaded));
        shadow.v.push_back(c.shadow.fragments);
        scene.v.push_back(c.scene.fragments);
        post.v.push_back(c.post.fragments);
        total.v.push_back(c.fragments());
        over.v.push_back(c.overdraw());
        sampled.v.push_back(c.textureBytesSampled());
        region.v.push_back(double(c.scene.pixels));
      }
      if (source.finished() && now >= last && !loop.busy()) break;
    }
    // A whole view redrawn (the book at rest after the tour): llvmpipe's time for the scene's own
    // shaders, glFinish'd, against its counted fragments.
    display->beginFrame();
    folio::render::FrameStats full = renderer.draw(mesh, camera, nullptr);
    glFinish();
    double full_ms = 1e30;  // the fastest of 5 (as measureFill)
    for (int i = 0; i < 5; ++i) {
      const auto t0 = Clock::now();
      full = renderer.draw(mesh, camera, nullptr);
      glFinish();
      full_ms = std::min(full_ms, std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
    const double full_frags = full.cost.scene.fragments;
    const double scene_rate = full_frags / (full_ms * 1e-3);
    // The GL's own counts of that view (read back): the estimate's check, and the share that
    // passes the depth test in draw order (what early depth testing would shade).
    const double gl_raster = folio::test::glFragments(*display, mesh, camera.viewProjection(), false);
    const double gl_passed = folio::test::glFragments(*display, mesh, camera.viewProjection(), true);
    const FillRate fill = measureFill(w, h);

    std::printf("## %dx%d (%s): %ld frames, %zu drawn\n\n| per drawn frame | median | p99 | max |\n|---|---|---|---|\n",
                w, h, display->rendererName().c_str(), frames, calls.v.size());
    for (const Series* s : {&calls, &verts, &tris, &tex, &vbytes, &region, &shadow, &scene, &post, &total, &over, &sampled})
      std::printf("| %s | %.6g | %.6g | %.6g |\n", s->name, median(s->v), percentile(s->v, 0.99),
                  *std::max_element(s->v.begin(), s->v.end()));
    // Each pass at the rate of the workload closest to its shader: the shadow pass writes depth
    // only (the flat fill), the book pass its own measured rate, the full-screen pass one fetch.
    std::vector<double> a53_ms;
    for (std::size_t i = 0; i < total.v.size(); ++i)
      a53_ms.push_back(1e-6 * (shadow.v[i] * a53.shadow_ns + scene.v[i] * a53.book_ns) +
                       kA53PostFactor * 1e3 * post.v[i] / fill.textured);
    const double a53_max = *std::max_element(a53_ms.begin(), a53_ms.end());
    std::printf("\nthe whole view at rest, book pass: estimate %.4g fragments, GL rasterized %.4g (read back), %.4g\n"
                "(%.0f %%) of them pass the depth test in draw order.\n",
                full_frags, gl_raster, gl_passed, 100.0 * gl_passed / gl_raster);
    std::printf("page uploads during the tour: %lld (the renderer's texture cache, all frames)\n"
                "llvmpipe here, 1 thread: full-screen triangle %.1f Mfragments/s flat, %.1f textured; the book's\n"
                "whole view (no shadow pass) %.2f ms for %.3g fragments: %.1f Mfragments/s with its shaders.\n"
                "Cortex-A53 @ 1.2 GHz, llvmpipe, estimate from counts (shadow pass %.1f ns, book pass %.1f ns a\n"
                "fragment: scripts/device-cost/render_cpu.sh; full-screen pass at the textured rate / %.1f): a drawn\n"
                "tour frame's fragments median %.1f ms, p99 %.1f ms, max %.1f ms on one core (at best /4 on four).\n\n",
                renderer.cache().uploads(), fill.flat * 1e-6, fill.textured * 1e-6, full_ms, full_frags,
                scene_rate * 1e-6, a53.shadow_ns, a53.book_ns, kA53PostFactor, median(a53_ms),
                percentile(a53_ms, 0.99), a53_max);
    if (json) {
      std::printf("{\"size\": \"%dx%d\", \"frames\": %ld, \"drawn\": %zu", w, h, frames, calls.v.size());
      for (const Series* s : {&calls, &verts, &tris, &tex, &vbytes, &region, &shadow, &scene, &post, &total, &over, &sampled})
        std::printf(", \"%s\": [%.6g, %.6g, %.6g]", s->name, median(s->v), percentile(s->v, 0.99),
                    *std::max_element(s->v.begin(), s->v.end()));
      std::printf(", \"rest_view_fragments\": [%.6g, %.6g, %.6g]", full_frags, gl_raster, gl_passed);
      std::printf(", \"fill_flat_per_s\": %.4g, \"fill_textured_per_s\": %.4g, \"scene_fragments_per_s\": %.4g, "
                  "\"a53_ns_per_fragment\": [%.4g, %.4g], \"a53_frame_ms\": [%.4g, %.4g, %.4g]}\n\n",
                  fill.flat, fill.textured, scene_rate, a53.shadow_ns, a53.book_ns, median(a53_ms),
                  percentile(a53_ms, 0.99), a53_max);
    }
    std::fflush(stdout);
  }
  return 0;
}

// --- --cpu-marks ---------------------------------------------------------------------------

// Brackets work for scripts/device-cost/render_cpu.sh, which runs this under qemu-user with
// insn_count.so,mark=0x4f00 (the number its plugin test uses): a system call no Linux has
// (ENOSYS, nothing else) whose two arguments the plugin logs with the instruction count.
constexpr long kMarkSyscall = 0x4f00;
void mark(long code, long value = 0) { syscall(kMarkSyscall, code, value); }
// Codes: 10 p begins phase p (value: the frame), 10 p + 1 ends it (kPrefetch, kPageUpload:
// value = pages uploaded); kFrameEnd closes a tour frame (value: 1 if it would be drawn).
enum Phase { kCalibrate = 0, kMeshUpdate = 1, kUpload = 2, kDamage = 3, kPrefetch = 4,
             kDrawShadowTiny = 5, kDrawTiny = 6, kDrawFull = 7, kShadowWarmUp = 8, kPageUpload = 9 };
constexpr long kFrameEnd = 1000;

// Before the tour, page uploads (renderers made with and without pages). Then the tour
// as reader::FrameLoop::frame() runs it (one step a frame, colour, pages decoded in the frame),
// each frame's mesh update, vertex upload, damage and (in frames with nothing to
// draw) page prefetch between markers, but no draw: what a frame costs the CPU before the GPU
// (or llvmpipe) gets it. llvmpipe's own work, each draw glFinish'd inside its markers (run with
// LP_NUM_THREADS=0: rasterized on this thread): an 8x8-pixel region with the shadow pass in the
// first four moving frames, and at rest the same region without it and the whole view, twice.
// Prints the frames and those draws' counted fragments as one JSON line.
int runMarks(const folio::book::BookFolder& folder, const std::vector<folio::input::TouchEvent>& script,
             int w, int h) {
  auto display = folio::platform::HeadlessDisplay::open(w, h);
  auto sim = folio::sim::createSimulation(folder.scene);
  const auto camera = folio::input::GestureDriver::defaultCamera(*sim, float(w) / float(h));
  folio::mesh::BookMesh mesh(*sim);
  display->beginFrame();
  mark(10 * kCalibrate);
  mark(10 * kCalibrate + 1);
  // Page uploads: a renderer's construction with the book's pages (it decodes and uploads those
  // in view and ahead) and without any, each between markers (value: pages uploaded); the
  // difference per page is one page's decode (PNG) + glTexImage2D + mipmaps. With pages twice:
  // the first builds what llvmpipe makes on first use (mipmap generation's shaders).
  for (const bool pages : {true, true, false}) {
    folio::render::RendererOptions ro = costRendererOptions(folder, w, h);
    if (!pages) ro.pages.clear();
    mark(10 * kPageUpload);
    const folio::render::Renderer r(ro, mesh);
    mark(10 * kPageUpload + 1, r.cache().uploads());
  }
  folio::render::Renderer renderer(costRendererOptions(folder, w, h), mesh);
  folio::reader::Reader reader(*sim, camera, costReaderOptions(w, h));
  // The first draw builds llvmpipe's shader variants (the shadow pass's too): not measured.
  renderer.draw(mesh, camera, nullptr);
  glFinish();
  folio::input::ReplayTouchSource source(script);
  const double last = source.lastEventMs(), step_ms = folder.scene.sim.dt * 1e3;
  const int left_before = sim->leftLeaves();
  std::vector<folio::input::TouchEvent> events(64);
  long frames = 0, drawn = 0;
  const folio::Rect tiny{w / 2 - 4, h / 2 - 4, 8, 8};
  int shadow_draws = 0;
  double shadow_fragments = 0.0;
  bool first = true, moved = false;
  for (long f = 0; f < 4000; ++f) {
    frames = f + 1;
    const double now = double(f) * step_ms;
    for (;;) {
      const int n = source.read(now, events.data(), int(events.size()));
      reader.input(events.data(), n);
      if (n < int(events.size())) break;
    }
    reader.frame(now);
    mesh.setTransit(reader.transitLeaf());
    mark(10 * kMeshUpdate, f);
    const bool changed = mesh.update(*sim);
    mark(10 * kMeshUpdate + 1, f);
    if (changed) {
      display->beginFrame();
      mark(10 * kUpload, f);
      renderer.upload(mesh);
      mark(10 * kUpload + 1, f);
    }
    mark(10 * kDamage, f);
    const folio::Rect damage = first ? folio::Rect{0, 0, w, h} : renderer.damage(mesh, camera);
    mark(10 * kDamage + 1, f);
    const bool draw = first || !damage.empty();
    // The shadow pass as the tour's moving frames redraw it: the first draws build variants
    // (llvmpipe keys them on more than the program: here the first two did), the fourth is
    // measured (phase kDrawShadowTiny; the others kShadowWarmUp).
    if (draw && changed && shadow_draws < 4) {
      const Phase p = shadow_draws == 3 ? kDrawShadowTiny : kShadowWarmUp;
      mark(10 * p, f);
      const folio::render::FrameStats st = renderer.draw(mesh, camera, &tiny);
      glFinish();
      mark(10 * p + 1, f);
      shadow_fragments = st.cost.shadow.fragments;
      shadow_draws += st.shadow_pass;
    }
    if (!draw) {
      mark(10 * kPrefetch, f);
      const int uploaded = renderer.prefetch(mesh, 1);
      mark(10 * kPrefetch + 1, uploaded);
    }
    mark(kFrameEnd, draw);
    drawn += draw;
    first = false;
    moved = changed;
    if (source.finished() && now >= last && !moved && !reader.busy()) break;  // FrameLoop::busy()
  }
  display->beginFrame();
  auto measured = [&](Phase p, const folio::Rect* region) {
    mark(10 * p);
    const folio::render::FrameStats st = renderer.draw(mesh, camera, region);
    glFinish();
    mark(10 * p + 1);
    return st;
  };
  renderer.draw(mesh, camera, &tiny);  // the shadow pass the last move left stale: not measured
  const folio::render::FrameStats b = measured(kDrawTiny, &tiny);
  const folio::render::FrameStats c = measured(kDrawFull, nullptr);
  // Again: a variant or a buffer made on first use would show as a difference.
  const folio::render::FrameStats b2 = measured(kDrawTiny, &tiny);
  const folio::render::FrameStats c2 = measured(kDrawFull, nullptr);
  std::printf("{\"size\": \"%dx%d\", \"renderer\": \"%s\", \"frames\": %ld, \"drawn\": %ld, "
              "\"left_leaves\": [%d, %d], \"page_uploads\": %lld, \"shadow_draws\": %d, "
              "\"shadow_fragments\": %.6g, \"tiny_fragments\": [%.6g, %.6g], "
              "\"full_fragments\": [%.6g, %.6g]}\n",
              w, h, display->rendererName().c_str(), frames, drawn, left_before, sim->leftLeaves(),
              renderer.cache().uploads(),
              shadow_draws, shadow_fragments,
              b.cost.scene.fragments, b2.cost.scene.fragments,
              c.cost.scene.fragments, c2.cost.scene.fragments);
  return shadow_draws == 4 && !b.shadow_pass && !c.shadow_pass && !c2.shadow_pass ? 0 : 1;
}

int run(int argc, char** argv) {
  std::string dir = "/tmp/folio-frame-bench-book", gesture = std::string(FOLIO_SOURCE_DIR) + "/assets/sample/tour.gesture";
  int w = 936, h = 702;
  std::string only;  // "frame" or "worker": one mode (each in a fresh process is the fair cold)
  bool cost = false, json = false, sized = false, marks = false, book_only = false;
  A53Rates a53;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--dir" && i + 1 < argc) dir = argv[++i];
    else if (a == "--cost") cost = true;
    else if (a == "--cpu-marks") marks = true;
    else if (a == "--book-only") book_only = true;
    else if (a == "--a53-ns" && i + 1 < argc &&
             std::sscanf(argv[++i], "%lf,%lf", &a53.shadow_ns, &a53.book_ns) == 2) {
    }
    else if (a == "--json") json = true;
    else if (a == "--gesture" && i + 1 < argc) gesture = argv[++i];
    else if (a == "--only" && i + 1 < argc) only = argv[++i];
    else if (a == "--size" && i + 1 < argc && std::sscanf(argv[++i], "%dx%d", &w, &h) == 2) {
      sized = true;
    } else {
      std::fprintf(stderr, "usage: folio-frame-bench [--dir DIR] [--gesture FILE] [--size WxH] "
                           "[--only frame|worker | --cost [--json] [--a53-ns SHADOW,BOOK] | --cpu-marks | --book-only]\n");
      return 2;
    }
  }
  ensureBook(dir);
  if (book_only) return 0;  // (writing 400 PNGs under qemu-user takes long: make it natively)
  const folio::book::BookFolder folder = folio::book::loadBookFolder(dir);
  const auto script = folio::input::loadGestureFile(gesture);
  if (marks) {
    // One thread, rasterizing in this one: the plugin's counter is per process and not atomic.
    setenv("LP_NUM_THREADS", "0", 0);
    return runMarks(folder, script, sized ? w : 1404, sized ? h : 1872);
  }
  if (cost) {
    // One llvmpipe thread: the rate per core that the A53 estimate scales (set before EGL starts).
    setenv("LP_NUM_THREADS", "1", 0);
    const std::vector<std::pair<int, int>> sizes =
        sized ? std::vector<std::pair<int, int>>{{w, h}} : std::vector<std::pair<int, int>>{{1404, 1872}, {1872, 1404}};
    return runCost(folder, script, sizes, json, a53);
  }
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
    ro.camera_view = folio::view::defaultView(float(w) / float(h));  // as folio's textures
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
