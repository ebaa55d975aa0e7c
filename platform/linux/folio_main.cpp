// folio: the reader. main only chooses backends (as kmscube does): the display (headless EGL or
// KMS), the touch source (a gesture script, an evemu recording, the live evdev devices, or none)
// and the loop (virtual time for replays, a poll() loop that sleeps at rest otherwise); what a
// frame does is src/reader/frame_loop.h. It restores the saved reading position at start and
// saves it when the book comes to rest after a turn. Bad input: one line on stderr naming the
// thing, exit 2.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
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
#include "platform/linux/evdev/touch_input.h"
#include "platform/linux/live_loop.h"
#include "platform/linux/position_file.h"
#include "reader/frame_loop.h"
#include "reader/reader.h"
#include "render/renderer.h"
#include "sim/simulation.h"
#include "tools/tool_main.h"
#ifdef FOLIO_HAVE_KMS
#include "kms/kms_display.h"
#endif

namespace {

using folio::InputError;

struct Options {
  std::string book, gesture, input_replay, frames_out, contact_sheet, state, touch;
  bool headless = false;
  int width = 1872, height = 1404;
  std::string camera = "default";
  std::string eink = "off";
  std::string card, connector, mode;
  int max_seconds = 30;
  bool quiet = false, json = false, trace = false;
  int refresh_every = 6;  // e-ink: page turns between full (flashing) refreshes; 0 = on request only
  bool animate = true;    // e-ink: false = a turn shows only its result
  double dpi = 300.0;
  folio::platform::PanelTransform transform;
};

const char* kUsage =
    "usage: folio --book DIR [options]\n"
    "  input (at most one; none: the book at rest until SIGTERM, or the touch devices on KMS):\n"
    "    --gesture FILE        a gesture script (T_MS down|move|up SLOT X Y), replayed\n"
    "    --input-replay FILE   an evemu recording (evemu-record output), replayed\n"
    "    --touch PATH          on a device: only this /dev/input/eventN (default: every touch\n"
    "                          device and page-key device, also those plugged in later)\n"
    "    --swap-xy --invert-x --invert-y   the panel transform (recordings and devices)\n"
    "    --dpi N               screen density for gesture thresholds (default 300)\n"
    "  display:\n"
    "    --headless            EGL surfaceless, no screen; --size WxH (default 1872x1404)\n"
    "    --frames-out DIR      headless: write every frame as DIR/frame_NNNN.png\n"
    "    --contact-sheet FILE  headless: 16 frames of the run in one PNG\n"
    "    --card PATH --connector NAME --mode WxH[@R]   on a device (KMS)\n"
    "    --camera default|spread|page|reading   what the screen shows (default: page on a\n"
    "                          portrait screen, spread on a landscape one)\n"
    "    --eink off|gray16|mono  --refresh-every N  --no-animation\n"
    "  state and output:\n"
    "    --state FILE          the reading position (default: $STATE_DIRECTORY, $XDG_STATE_HOME/folio,\n"
    "                          ~/.local/state/folio; one file per book)\n"
    "    --json                replays: one JSON line of results at the end\n"
    "    --trace               one line per frame on stderr: time, touch events, steps, page, ms\n"
    "    --max-seconds S       replays: stop at most S simulated seconds after the last event\n"
    "                          (default 30)\n"
    "    --quiet\n";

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
    else if (a == "--input-replay") o.input_replay = value();
    else if (a == "--touch") o.touch = value();
    else if (a == "--swap-xy") o.transform.swap_xy = true;
    else if (a == "--invert-x") o.transform.invert_x = true;
    else if (a == "--invert-y") o.transform.invert_y = true;
    else if (a == "--dpi") o.dpi = folio::tools::numberArg("folio", a, value(), 5, 2000);
    else if (a == "--state") o.state = value();
    else if (a == "--json") o.json = true;
    else if (a == "--trace") o.trace = true;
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
      folio::view::CameraView v;
      if (!folio::view::parseView(o.camera, 1.0f, v))
        usageError("--camera: expected default, spread, page or reading, got '" + o.camera + "'");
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
  if (!o.gesture.empty() && !o.input_replay.empty()) usageError("--gesture and --input-replay exclude each other");
  if (!o.headless && (!o.frames_out.empty() || !o.contact_sheet.empty()))
    usageError("--frames-out and --contact-sheet need --headless");
  if (!o.contact_sheet.empty() && o.gesture.empty() && o.input_replay.empty())
    usageError("--contact-sheet needs a replay (--gesture or --input-replay)");
  if (o.headless && !o.touch.empty()) usageError("--touch is for a device; headless replays use --input-replay");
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

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string jsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
      continue;
    }
    out += c;
  }
  return out + "\"";
}

void warn(const std::string& line) { std::cerr << "folio: warning: " << line << "\n"; }

int run(const Options& o) {
  folio::book::BookFolder folder = folio::book::loadBookFolder(o.book);
  for (const std::string& w : folder.warnings) warn(w);
  auto& book = *folder.scene.book;

  // The input first: a bad script or recording fails before any work.
  std::unique_ptr<folio::input::ReplayTouchSource> replay;
  if (!o.gesture.empty())
    replay = std::make_unique<folio::input::ReplayTouchSource>(folio::input::loadGestureFile(o.gesture));
  else if (!o.input_replay.empty())
    replay = folio::platform::openRecording(o.input_replay, o.transform);

  // The reading position: restored over the book's open_at_leaf.
  const folio::reader::BookIdentity identity =
      folio::reader::bookIdentity(readText(folder.book_file), int(folder.pages.size()));
  const std::string state_path =
      folio::platform::positionFilePath(folder.dir, identity, o.state, [](const char* n) { return std::getenv(n); });
  folio::platform::PositionFile position(state_path, identity, warn);
  bool from_saved = false;
  if (const auto saved = position.load()) {
    if (saved->left_leaves >= 0 && saved->left_leaves <= book.leaves) {
      book.open_at_leaf = saved->left_leaves;
      from_saved = true;
    } else
      warn(state_path + ": saved leaf " + std::to_string(saved->left_leaves) + " is outside the book (0.." +
           std::to_string(book.leaves) + "); opening at leaf " + std::to_string(book.open_at_leaf));
  }

  // The display: "no display" must fail before any work.
  std::unique_ptr<folio::reader::Display> display;
  folio::platform::HeadlessDisplay* headless = nullptr;
  if (o.headless) {
    auto d = folio::platform::HeadlessDisplay::open(o.width, o.height);
    headless = d.get();
    display = std::move(d);
  } else {
#ifdef FOLIO_HAVE_KMS
    display = folio::platform::openKmsDisplay({o.card, o.connector, o.mode});
#else
    std::cerr << "folio: KMS backend not built (this build has only --headless)\n";
    return 2;
#endif
  }
  // On a device without a script: the touch devices.
  std::unique_ptr<folio::platform::DeviceTouchSource> device;
  if (!o.headless && !replay) device = folio::platform::DeviceTouchSource::open(o.touch, o.transform, warn);

  const int w = display->width(), h = display->height();
  // What a person (or the device's system test) checks first on the console.
  std::cerr << "folio: " << (o.headless ? "headless" : "display") << " " << w << "x" << h << ", "
            << book.leaves << " leaves, open at leaf " << book.open_at_leaf
            << (from_saved ? " (saved position " + state_path + ")" : std::string(" (the book's start)")) << "\n";
  const float aspect = float(w) / float(h);
  auto sim = folio::sim::createSimulation(folder.scene);
  const int left_before = sim->leftLeaves();
  const float page_w = float(book.width_mm * 1e-3), page_h = float(book.height_mm * 1e-3);
  // Gestures and picking go through the camera on screen ("default" picks it by the aspect).
  folio::view::CameraView view = folio::view::CameraView::Spread;
  folio::view::parseView(o.camera, aspect, view);
  folio::view::Camera camera = folio::input::GestureDriver::camera(*sim, view, aspect);
  // A right-to-left book is the mirror image of the left-to-right one (binding on the right):
  // the simulation, the saved position and the leaf counts stay in reading order.
  camera.setMirrored(book.direction == folio::book::Direction::Rtl);

  folio::mesh::BookMesh mesh(*sim);
  folio::render::RendererOptions ro;
  ro.width = w;
  ro.height = h;
  ro.page_width = page_w;
  ro.page_height = page_h;
  ro.opacity = folder.scene.paper.opacity;
  ro.camera_view = view;  // page textures big enough for it at rest
  for (const auto& p : folder.pages)
    ro.pages.push_back({p.path,
                        p.state == folio::book::PageImage::State::Missing ||
                            p.state == folio::book::PageImage::State::Unreadable,
                        p.width, p.height, p.channels});
  // Live, page images decode on a worker thread (a frame never waits for one); replays decode
  // in the frame that needs them, so their frames never depend on the machine's load.
  ro.decode_thread = replay == nullptr;
  ro.shadow_size = 0;  // from the display
  ro.eink = o.eink != "off";
  if (ro.eink) ro.page_channels = 1;  // every frame is gray: gray textures even for colour pages
  ro.soft_cover = folder.scene.cover.type == folio::book::CoverType::Soft;
  ro.warn = [](const std::string& line) { std::cerr << "folio: " << line << "\n"; };
  display->beginFrame();
  folio::render::Renderer renderer(ro, mesh);

  folio::reader::ReaderOptions rdo;
  rdo.gestures.screen_width_px = w;
  rdo.gestures.screen_height_px = h;
  rdo.gestures.dpi = float(o.dpi);
  folio::reader::Reader reader(*sim, camera, rdo);

  folio::reader::FrameLoopOptions fo;
  fo.eink = ro.eink;
  fo.policy.width = w;
  fo.policy.height = h;
  fo.policy.rest_levels = o.eink == "mono" ? folio::eink::Levels::kMono : folio::eink::Levels::kGray16;
  fo.policy.full_refresh_every = o.refresh_every;
  fo.policy.animate = o.animate;
  // Live, a slow device catches up with the clock, up to 0.1 s of simulation a frame; replays
  // run in virtual time, one step a frame.
  fo.step_ms = folder.scene.sim.dt * 1e3;
  fo.max_steps_per_frame = replay ? 1 : std::max(1, int(100.0 / fo.step_ms));
  fo.eink_output = o.eink == "mono" ? folio::render::Output::Mono : folio::render::Output::Gray16;
  folio::reader::FrameLoop loop(reader, *sim, mesh, renderer, *display, camera, fo);

  // After every frame: save the position at rest after a turn, keep statistics, write frames.
  const bool keep_stats = replay != nullptr;
  const double dt_ms = folder.scene.sim.dt * 1e3;
  // A replay ends at rest after its last event, or at most --max-seconds after it.
  const double last_ms = replay ? std::max(0.0, replay->lastEventMs()) : 0.0;
  const long max_frames = long(std::ceil((last_ms + o.max_seconds * 1e3) / dt_ms)) + 1;
  std::vector<double> render_ms, step_ms, draw_calls;
  if (keep_stats) {
    render_ms.reserve(std::size_t(max_frames));
    step_ms.reserve(std::size_t(max_frames));
    draw_calls.reserve(std::size_t(max_frames));
  }
  if (!o.frames_out.empty()) std::filesystem::create_directories(o.frames_out);
  std::vector<folio::Image> thumbs;
  long frames = 0, drawn = 0;
  double eink_area = 0;
  bool settled = false;
  auto after_frame = [&](double now_ms, const folio::reader::FrameResult& r) {
    if (o.trace)
      std::fprintf(stderr, "folio: frame %.1f ms: %d events, %d steps, page %s, grabbed %d, step %.1f ms, draw %.1f ms\n",
                   now_ms, r.events, r.steps, sim->hasActivePage() ? "active" : "none", sim->grabbed() ? 1 : 0,
                   r.step_ms, r.render_ms);
    int leaves = 0;
    if (reader.takePositionToSave(leaves) && position.save(leaves))
      std::cerr << "folio: position saved: left_leaves " << leaves << "\n";
    if (keep_stats) {
      step_ms.push_back(r.step_ms);
      if (r.drawn) {
        render_ms.push_back(r.render_ms);
        draw_calls.push_back(r.draw_calls);
      }
    }
    if (r.drawn) {
      ++drawn;
      eink_area += double(r.region.area());
    }
    if (headless && (!o.frames_out.empty() || !o.contact_sheet.empty())) {
      folio::Image img = rgbFrame(*headless);
      if (!o.frames_out.empty()) {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%04ld.png", frames);
        folio::writePng(o.frames_out + "/" + name, img);
      }
      // A contact sheet alone needs no frame files; thumbnails are never enlarged.
      const int tw = std::min(480, w);
      if (!o.contact_sheet.empty()) thumbs.push_back(folio::resized(img, tw, std::max(1, tw * h / w)));
    }
    ++frames;
    settled = !loop.busy();
    return true;
  };

  folio::platform::LoopEnd end;
  if (replay) {
    end = folio::platform::runReplay(loop, *replay, dt_ms, max_frames, after_frame);
    settled = settled && replay->finished();
  } else {
    auto at_rest = [&] { std::cerr << "folio: at rest" << std::endl; };
    end = folio::platform::runLive(loop, device.get(), dt_ms, after_frame, at_rest);
  }
  if (end.display_failed) {
    std::cerr << "folio: the display failed to present a frame\n";
    return 2;
  }

  if (headless && !o.contact_sheet.empty() && !thumbs.empty()) {
    std::vector<folio::Image> picked;
    for (int i : folio::platform::contactSheetPicks(int(thumbs.size()), 16)) picked.push_back(thumbs[std::size_t(i)]);
    folio::writePng(o.contact_sheet, folio::platform::contactSheet(picked, 4, std::min(480, w)));
  }
  const folio::reader::ReaderStats& st = reader.stats();
  if (!o.quiet && keep_stats) {
    std::printf("folio: %ld frames (%ld drawn) at %dx%d, camera %s, eink %s, settled %s\n", frames, drawn, w, h,
                folio::view::viewName(view), o.eink.c_str(), settled ? "yes" : "no");
    std::printf("folio: render median %.2f ms, sim+mesh median %.3f ms, draw calls median %d, "
                "texture memory %.1f MiB, page uploads %lld, shadow map %s\n",
                median(render_ms), median(step_ms), int(median(draw_calls)),
                double(renderer.textureBytes()) / 1048576.0, renderer.cache().uploads(),
                renderer.depthTextureShadows() ? "depth texture" : "packed RGBA");
    std::printf("folio: leaves left %d -> %d (%d forward, %d back), grip max %d, %lld touches\n", left_before,
                sim->leftLeaves(), st.turns_forward, st.turns_back, st.grip_max, (long long)st.contacts);
    if (fo.eink)
      std::printf("folio: e-ink updated %.1f%% of the display per frame on average\n",
                  frames ? 100.0 * eink_area / double(frames) / (double(w) * h) : 0.0);
    if (!o.frames_out.empty())
      std::printf("folio: frames in %s%s%s\n", o.frames_out.c_str(), o.contact_sheet.empty() ? "" : ", contact sheet ",
                  o.contact_sheet.c_str());
  }
  if (o.json)
    std::printf("{\"frames\": %ld, \"drawn\": %ld, \"contacts\": %lld, \"turns_forward\": %d, \"turns_back\": %d, "
                "\"grip_max\": %d, \"left_leaves_before\": %d, \"left_leaves_after\": %d, \"settled\": %s, "
                "\"state_file\": %s}\n",
                frames, drawn, (long long)st.contacts, st.turns_forward, st.turns_back, st.grip_max, left_before,
                sim->leftLeaves(), settled ? "true" : "false", jsonString(state_path).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Before any thread exists (Mesa starts some): SIGTERM, SIGINT and SIGUSR1 go to the loop's
  // signalfd, so a stop always ends the loop and runs the destructors that restore the display.
  folio::platform::blockSignals();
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
