// folio-kms-probe: checks the KMS backend on a device without the reader, as kmscube does for a
// GPU: --list shows cards, connectors and modes; otherwise it opens the display (same options as
// folio), sweeps a bar across it for --frames frames under the e-ink update policy, prints what was
// committed and the median present time, and restores the previous mode. SIGTERM/SIGINT stop it.
// Errors: one line, exit 2.
#include <GLES2/gl2.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "eink/eink.h"
#include "kms/kms_choice.h"
#include "kms/kms_display.h"
#include "kms/stop_signal.h"

namespace {

int usage() {
  std::fprintf(stderr,
               "usage: folio-kms-probe [--list] [--card PATH] [--connector NAME] [--mode WxH[@R]] [--legacy]\n"
               "                       [--frames N] [--eink off|gray16|mono]\n");
  return 2;
}

// Fills the top-left-origin rectangle r of the bound framebuffer with a gray.
void fill(const folio::Rect& r, int height, float gray) {
  glEnable(GL_SCISSOR_TEST);
  glScissor(r.x, height - r.bottom(), r.w, r.h);
  glClearColor(gray, gray, gray, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
}

}  // namespace

int main(int argc, char** argv) {
  folio::platform::KmsOptions options;
  bool list = false;
  int frames = 120;
  std::string eink = "gray16";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    const char* v = nullptr;
    if (a == "--list") list = true;
    else if (a == "--legacy") options.force_legacy = true;
    else if (a == "--card" && (v = value())) options.card = v;
    else if (a == "--connector" && (v = value())) options.connector = v;
    else if (a == "--mode" && (v = value())) options.mode = v;
    else if (a == "--frames" && (v = value())) frames = std::atoi(v);
    else if (a == "--eink" && (v = value())) eink = v;
    else return usage();
  }
  if (frames < 1 || (eink != "off" && eink != "gray16" && eink != "mono")) return usage();
  if (list) {
    const auto system = folio::platform::kms::makeLibdrmSystem();
    std::fputs(folio::platform::kms::describeCards(*system).c_str(), stdout);
    return 0;
  }

  folio::platform::installStopSignalHandlers();
  try {
    auto display = folio::platform::openKmsDisplay(options);
    const int w = display->width(), h = display->height();
    folio::eink::PolicyOptions po;
    po.width = w;
    po.height = h;
    po.rest_levels = eink == "mono" ? folio::eink::Levels::kMono : folio::eink::Levels::kGray16;
    folio::eink::UpdatePolicy policy(po);
    std::vector<double> present_ms;
    present_ms.reserve(static_cast<std::size_t>(frames) + 2);
    long long committed = 0;
    int presented = 0;
    const int bar = std::max(8, w / 10);
    folio::Rect previous;
    for (int f = 0; f <= frames && !folio::platform::stopRequested(); ++f) {
      const bool moving = f < frames;  // the last frame is still: the rest update
      const folio::Rect now = moving ? folio::Rect{(w - bar) * f / std::max(1, frames - 1), 0, bar, h} : previous;
      const folio::Rect damage = moving ? now.united(previous) : folio::Rect{};
      folio::Rect region = damage;
      bool draw = true;
      if (eink != "off") {
        const folio::eink::Update u = policy.next({moving, damage, false, false});
        draw = u.draw;
        region = u.region;
      }
      previous = now;
      if (!draw) continue;
      display->beginFrame();
      fill(region, h, 1.0f);                                  // paper
      fill(now.intersected(region), h, moving ? 0.0f : 0.5f);  // the bar
      const auto t0 = std::chrono::steady_clock::now();
      if (!display->present(&region)) return 2;  // the display printed why; restored on return
      present_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      committed += region.area();
      ++presented;
    }
    std::sort(present_ms.begin(), present_ms.end());
    std::printf("folio-kms-probe: %dx%d, %d frames presented, median present %.2f ms, committed %.1f%% of the "
                "display per frame on average%s\n",
                w, h, presented, present_ms.empty() ? 0.0 : present_ms[present_ms.size() / 2],
                presented ? 100.0 * double(committed) / presented / (double(w) * h) : 0.0,
                folio::platform::stopRequested() ? " (stopped by a signal)" : "");
    return 0;
  } catch (const folio::platform::KmsError& e) {
    std::fprintf(stderr, "folio-kms-probe: %s\n", e.what());
    return 2;
  }
}
