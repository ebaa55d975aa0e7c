#pragma once
// The KMS display backend: a DRM card, one connector and mode, a GBM surface with EGL (GLES2) on it,
// atomic modesetting with page flips on vblank (legacy drmModeSetCrtc/drmModePageFlip when the driver
// refuses atomic), FB_DAMAGE_CLIPS set to each frame's damage, and the CRTC's previous state (mode,
// framebuffer, connectors) restored when the display is destroyed. Shaped after kmscube.
//
// Use with the stop flag (stop_signal.h) so SIGTERM/SIGINT end the main loop and the destructor runs:
//   folio::platform::installStopSignalHandlers();
//   auto display = folio::platform::openKmsDisplay(options);   // throws KmsError
//   while (!folio::platform::stopRequested()) { display->beginFrame(); draw(); display->present(&r); }
//   // display destroyed: previous mode restored
#include <memory>
#include <stdexcept>
#include <string>

#include "reader/display.h"

namespace folio::platform {

struct KmsOptions {
  std::string card;       // e.g. "/dev/dri/card1"; empty: the first /dev/dri/card* with a connected connector
  std::string connector;  // e.g. "HDMI-A-1", "DSI-1", "eDP-1"; empty: the first connected one
  std::string mode;       // "WxH" or "WxH@R" (R in Hz, rounded); empty: the connector's preferred mode
  bool force_legacy = false;  // skip atomic modesetting even where the driver offers it
  int flip_timeout_ms = 3000; // a page flip not done by then makes present() return false
};

// One clear line naming what failed ("no DRM card in /dev/dri", "/dev/dri/card0: connector HDMI-A-2
// not found (connected: DSI-1)", "DSI-1: no mode 800x600 (modes: 1404x1872@85, ...)", "EGL: ...").
// The tool prints what() and exits 2; whatever was changed on the display is restored before the throw.
class KmsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// beginFrame() makes the GLES2 context current and binds the display's frame store: an FBO whose
// content persists between frames, so a caller may redraw only the damaged rectangle (e-ink).
// It is not framebuffer 0: passes that switch framebuffers must query GL_FRAMEBUFFER_BINDING after
// beginFrame() and bind that one back. present(damage) copies the store to the scanout buffer,
// commits it with FB_DAMAGE_CLIPS = damage (nullptr: the whole plane) and waits for the flip; an
// empty damage rectangle commits nothing (the panel keeps its content).
std::unique_ptr<reader::Display> openKmsDisplay(const KmsOptions& options);

// Parses a mode string as in KmsOptions::mode; false on a malformed one (refresh 0 = any).
bool parseModeString(const std::string& text, int* width, int* height, int* refresh_hz);

}  // namespace folio::platform
