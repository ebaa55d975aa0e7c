// folio: the reader. Headless it replays a gesture script (one frame per 1/60 s) through
// sim -> mesh -> render -> display and writes PNG frames and a contact sheet; on a device it opens
// the KMS display. Bad input: one line on stderr naming the thing, exit 2.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "book/book_folder.h"
#include "core/error.h"
#include "eink/eink.h"
#include "image/image.h"
#include "input/gesture_driver.h"
#include "input/gesture_script.h"
#include "mesh/book_mesh.h"
#include "platform/headless/contact_sheet.h"
#include "platform/headless/headless_display.h"
#include "render/renderer.h"
#include "sim/simulation.h"
#include "tools/tool_main.h"
#ifdef FOLIO_HAVE_KMS
#include "kms/kms_display.h"
#include "kms/stop_signal.h"
#endif

namespace {

using folio::InputError;

struct Options {
  std::string book, gesture, frames_out, contact_sheet;
  bool headless = false;
  int width = 1872, height = 1404;
  std::string camera = "default";
  std::string eink = "off";
  std::string card, connector, mode;
  int max_seconds = 30;
  bool quiet = false;
  int refresh_every = 6;  // e-ink: page turns between full (flashing) refreshes; 0 = on request only
  bool animate = true;    // e-ink: false = a turn shows only its result
};

// "Refresh now" on a device: SIGUSR1 asks for one full e-ink refresh (e.g. from a button daemon).
volatile std::sig_atomic_t g_refresh_requested = 0;
extern "C" void onRefreshSignal(int) { g_refresh_requested = 1; }

const char* kUsage =
    "usage: folio --book DIR [--headless --gesture FILE --frames-out DIR] [--size WxH]\n"
    "             [--camera default|reading] [--eink off|gray16|mono] [--contact-sheet FILE]\n"
    "             [--max-seconds S] [--quiet] [--refresh-every N] [--no-animation]\n"
    "       on a device (KMS): folio --book DIR [--gesture FILE] [--card PATH] [--connector NAME]\n"
    "             [--mode WxH[@R]] [--camera ...] [--eink ...]\n";

[[noreturn]] void usageError(const std::string& what) { folio::tools::usageError("folio", what); }

int integer(const std::string& opt, const std::string& v, int lo, int hi) {
  return folio::tools::integerArg("folio", opt, v, lo, hi);
}

Options parseArgs(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usageError(a + " needs a value");
      return argv[++i];
    };
    if (a == "--book") o.book = value();
    else if (a == "--headless") o.headless = true;
    else if (a == "--gesture") o.gesture = value();
    else if (a == "--frames-out") o.frames_out = value();
    else if (a == "--contact-sheet") o.contact_sheet = value();
    else if (a == "--size") {
      const std::string v = value();
      const auto x = v.find('x');
      if (x == std::string::npos) usageError("--size: expected WxH, got '" + v + "'");
      o.width = integer(a, v.substr(0, x), 16, 8192);
      o.height = integer(a, v.substr(x + 1), 16, 8192);
    } else if (a == "--camera") {
      o.camera = value();
      if (o.camera != "default" && o.camera != "reading")
        usageError("--camera: expected default or reading, got '" + o.camera + "'");
    } else if (a == "--eink") {
      o.eink = value();
      if (o.eink != "off" && o.eink != "gray16" && o.eink != "mono")
        usageError("--eink: expected off, gray16 or mono, got '" + o.eink + "'");
    } else if (a == "--card") o.card = value();
    else if (a == "--connector") o.connector = value();
    else if (a == "--mode") o.mode = value();
    else if (a == "--max-seconds") o.max_seconds = integer(a, value(), 1, 3600);
    else if (a == "--quiet") o.quiet = true;
    else if (a == "--refresh-every") o.refresh_every = integer(a, value(), 0, 1000);
    else if (a == "--no-animation") o.animate = false;
    else if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      std::exit(0);
    } else usageError("unknown option '" + a + "'");
  }
  if (o.book.empty()) usageError("--book is required");
  if (o.headless && o.gesture.empty()) usageError("--headless needs --gesture FILE");
  if (o.headless && o.frames_out.empty()) usageError("--headless needs --frames-out DIR");
  if (!o.headless && (!o.frames_out.empty() || !o.contact_sheet.empty()))
    usageError("--frames-out and --contact-sheet need --headless");
  return o;
}

double median(const std::vector<double>& v) { return v.empty() ? 0.0 : folio::tools::percentile(v, 0.5); }

folio::Image rgbFrame(const folio::platform::HeadlessDisplay& d) {
  folio::Image img;
  img.width = d.width();
  img.height = d.height();
  img.channels = 3;
  img.pixels.resize(std::size_t(img.width) * img.height * 3);
  const auto& src = d.frame();
  for (std::size_t p = 0, n = std::size_t(img.width) * img.height; p < n; ++p)
    for (int c = 0; c < 3; ++c) img.pixels[p * 3 + c] = src[p * 4 + c];
  return img;
}

int run(const Options& o) {
  const folio::book::BookFolder folder = folio::book::loadBookFolder(o.book);
  for (const std::string& w : folder.warnings) std::cerr << "folio: warning: " << w << "\n";
  std::vector<folio::input::TouchEvent> events;
  if (!o.gesture.empty()) events = folio::input::loadGestureFile(o.gesture);

  // The display first: "no display" must fail before any work.
  std::unique_ptr<folio::platform::Display> display;
  folio::platform::HeadlessDisplay* headless = nullptr;
  if (o.headless) {
    auto d = folio::platform::HeadlessDisplay::open(o.width, o.height);
    headless = d.get();
    display = std::move(d);
  } else {
#ifdef FOLIO_HAVE_KMS
    folio::platform::installStopSignalHandlers();
    display = folio::platform::openKmsDisplay({o.card, o.connector, o.mode});
#else
    std::cerr << "folio: KMS backend not built (this build has only --headless)\n";
    return 2;
#endif
  }
  const int w = display->width(), h = display->height();
  const float aspect = float(w) / float(h);

  auto sim = folio::sim::createSimulation(folder.scene);
  const folio::view::Camera touch_camera = folio::input::GestureDriver::defaultCamera(*sim, aspect);
  folio::input::GestureDriver driver(*sim, touch_camera);
  const auto& book = *folder.scene.book;
  const float page_w = float(book.width_mm * 1e-3), page_h = float(book.height_mm * 1e-3);
  const folio::view::Camera camera =
      o.camera == "reading" ? folio::view::Camera::readingForBook(page_w, page_h, aspect) : touch_camera;

  folio::mesh::BookMesh mesh(*sim);
  folio::render::RendererOptions ro;
  ro.width = w;
  ro.height = h;
  ro.page_width = page_w;
  ro.page_height = page_h;
  ro.leaf_thickness_um = folder.scene.paper.thickness_um;
  ro.translucency_alpha = folder.scene.paper.translucency_alpha;
  for (const auto& p : folder.pages)
    ro.pages.push_back({p.path, p.state == folio::book::PageImage::State::Missing ||
                                    p.state == folio::book::PageImage::State::Unreadable});
  ro.eink = o.eink != "off";
  ro.soft_cover = folder.scene.cover.type == folio::book::CoverType::Soft;
  ro.warn = [](const std::string& line) { std::cerr << "folio: " << line << "\n"; };
  display->beginFrame();
  folio::render::Renderer renderer(ro, mesh);

  const bool eink = ro.eink;
  folio::eink::PolicyOptions po;
  po.width = w;
  po.height = h;
  po.rest_levels = o.eink == "mono" ? folio::eink::Levels::kMono : folio::eink::Levels::kGray16;
  po.full_refresh_every = o.refresh_every;
  po.animate = o.animate;
  folio::eink::UpdatePolicy policy(po);
  if (!headless) std::signal(SIGUSR1, onRefreshSignal);

  if (headless) std::filesystem::create_directories(o.frames_out);
  const double dt = folder.scene.sim.dt;
  const double last_input_ms = events.empty() ? 0.0 : events.back().t_ms;
  // Headless (and a device replaying a script) stop when all is at rest after the last input; a
  // device without a script runs until SIGTERM/SIGINT.
  const bool until_stopped = !headless && events.empty();
  const long max_frames = until_stopped ? std::numeric_limits<long>::max() : long(std::ceil(o.max_seconds / dt));
  // Per-frame statistics, reserved up front (a device running until stopped keeps none).
  const bool keep_stats = !until_stopped;
  std::vector<double> render_ms, step_ms;
  std::vector<int> draw_calls;
  std::vector<long long> eink_area;
  if (keep_stats) {
    for (auto* v : {&render_ms, &step_ms}) v->reserve(std::size_t(max_frames));
    draw_calls.reserve(std::size_t(max_frames));
    eink_area.reserve(std::size_t(max_frames));
  }
  std::vector<folio::Image> thumbs;
  long frames = 0, drawn = 0;
  std::size_t next_event = 0;
  bool first = true, settled = false;
  for (long f = 0; f < max_frames; ++f) {
#ifdef FOLIO_HAVE_KMS
    if (!headless && folio::platform::stopRequested()) break;
#endif
    const double t_ms = double(f) * dt * 1e3;
    while (next_event < events.size() && events[next_event].t_ms <= t_ms)
      driver.apply(events[next_event++]);
    const auto t0 = std::chrono::steady_clock::now();
    const folio::sim::StepInfo info = sim->step();
    const bool changed = mesh.update(*sim);
    if (keep_stats)
      step_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    if (changed) renderer.upload(mesh);
    const folio::Rect damage = first ? folio::Rect{0, 0, w, h} : renderer.damage(mesh, camera);

    folio::Rect region;
    folio::render::Output output = folio::render::Output::Color;
    bool draw = false;
    if (eink) {
      const bool refresh = g_refresh_requested != 0;
      g_refresh_requested = 0;
      const folio::eink::Update u = policy.next({changed, damage, info.merged, refresh});
      draw = u.draw;
      region = u.region;
      output = u.levels == folio::eink::Levels::kMono ? folio::render::Output::Mono
                                                      : folio::render::Output::Gray16;
      if (keep_stats) eink_area.push_back(u.draw ? u.region.area() : 0);
    } else {
      draw = first || !damage.empty();
      region = damage;
    }
    if (draw) {
      display->beginFrame();
      const auto r0 = std::chrono::steady_clock::now();
      const folio::render::FrameStats st = renderer.draw(mesh, camera, &region, output);
      glFinish();
      if (keep_stats) {
        render_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - r0).count());
        draw_calls.push_back(st.draw_calls);
      }
      if (!display->present(&region)) {
        std::cerr << "folio: the display failed to present a frame\n";
        return 2;
      }
      ++drawn;
    }
    if (!draw) renderer.prefetch(mesh, 1);  // idle: get the next pages ready
    first = false;
    ++frames;
    // Nothing drawn on a device: no page flip paced this frame, so wait one frame's time here
    // (there is no touch input yet to wake on; see the report of issue 4).
    if (!headless && !draw) std::this_thread::sleep_for(std::chrono::microseconds(long(dt * 1e6)));
    if (headless) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%04ld.png", f);
      folio::Image img = rgbFrame(*headless);
      folio::writePng(o.frames_out + "/" + name, img);
      if (!o.contact_sheet.empty())
        thumbs.push_back(folio::resized(img, 480, std::max(1, 480 * h / w)));
    }
    const bool inputs_done = next_event >= events.size() && t_ms >= last_input_ms;
    settled = inputs_done && info.at_rest && !changed;
    if (settled && (headless || !events.empty())) break;
  }
  if (headless && !o.contact_sheet.empty() && !thumbs.empty()) {
    std::vector<folio::Image> picked;
    for (int i : folio::platform::contactSheetPicks(int(thumbs.size()), 16)) picked.push_back(thumbs[std::size_t(i)]);
    folio::writePng(o.contact_sheet, folio::platform::contactSheet(picked, 4, 480));
  }
  if (!o.quiet) {
    long long area_sum = 0;
    for (long long a : eink_area) area_sum += a;
    std::printf("folio: %ld frames (%ld drawn) at %dx%d, camera %s, eink %s, settled %s\n", frames, drawn,
                w, h, o.camera.c_str(), o.eink.c_str(), settled ? "yes" : "no");
    std::printf("folio: render median %.2f ms, sim+mesh median %.3f ms, draw calls median %d, "
                "texture memory %.1f MiB, page uploads %lld, shadow map %s\n",
                median(render_ms), median(step_ms),
                draw_calls.empty() ? 0 : int(median(std::vector<double>(draw_calls.begin(), draw_calls.end()))),
                double(renderer.textureBytes()) / 1048576.0, renderer.cache().uploads(),
                renderer.depthTextureShadows() ? "depth texture" : "packed RGBA");
    if (eink)
      std::printf("folio: e-ink updated %.1f%% of the display per frame on average\n",
                  frames ? 100.0 * double(area_sum) / double(frames) / (double(w) * h) : 0.0);
    if (headless) std::printf("folio: frames in %s%s%s\n", o.frames_out.c_str(),
                              o.contact_sheet.empty() ? "" : ", contact sheet ", o.contact_sheet.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parseArgs(argc, argv);
  try {
    return run(o);
  } catch (const InputError& e) {
    std::cerr << "folio: " << e.what() << "\n";
  } catch (const folio::platform::NoDisplayError& e) {
    std::cerr << "folio: " << e.what() << "\n";
#ifdef FOLIO_HAVE_KMS
  } catch (const folio::platform::KmsError& e) {
    std::cerr << "folio: " << e.what() << "\n";
#endif
  } catch (const std::exception& e) {
    std::cerr << "folio: " << e.what() << "\n";
  }
  return 2;
}
