#pragma once
// Headless display: EGL on Mesa's surfaceless platform (llvmpipe here), a GLES2 context and an
// FBO of any size; present() reads the frame back so it can be written as PNG or checked in tests.
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/rect.h"
#include "reader/display.h"

namespace folio::platform {

// No usable EGL/GLES2 (no surfaceless platform, no ES2 config, no context): callers print it and
// exit with status 2; tests skip on it.
class NoDisplayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class HeadlessDisplay final : public reader::Display {
 public:
  // Opens EGL surfaceless and an RGBA8 + depth FBO of width x height (1..8192). Throws
  // NoDisplayError when EGL or GLES2 is missing, std::invalid_argument for a bad size.
  static std::unique_ptr<HeadlessDisplay> open(int width, int height);
  ~HeadlessDisplay() override;
  HeadlessDisplay(const HeadlessDisplay&) = delete;
  HeadlessDisplay& operator=(const HeadlessDisplay&) = delete;

  int width() const override { return width_; }
  int height() const override { return height_; }
  void beginFrame() override;
  // Reads the whole frame back into frame() (top-down rows) and records the damage.
  bool present(const Rect* damage) override;

  // The last presented frame, RGBA8, rows top-down (pixel (x, y) at (y * width + x) * 4).
  const std::vector<std::uint8_t>& frame() const { return pixels_; }
  // The damage passed to the last present() (the whole frame for nullptr).
  const Rect& lastDamage() const { return last_damage_; }
  long presentedFrames() const { return presented_; }
  // GL_RENDERER of the context (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
  const std::string& rendererName() const { return renderer_; }

 private:
  HeadlessDisplay() = default;
  void* egl_display_ = nullptr;  // EGLDisplay
  void* egl_context_ = nullptr;  // EGLContext
  unsigned fbo_ = 0, color_ = 0, depth_ = 0;
  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> pixels_, row_;
  Rect last_damage_;
  long presented_ = 0;
  std::string renderer_;
};

}  // namespace folio::platform
