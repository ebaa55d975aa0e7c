#pragma once
// What the frame loop (src/reader/frame_loop.h) needs of a display: a current GLES2 context, a
// framebuffer to draw into and a way to show the frame. Backends: headless (EGL surfaceless + FBO, frames to PNG) and KMS (GBM +
// EGL window surface, atomic page flips). kmscube's shape: one small interface, one file a backend.
#include "core/rect.h"

namespace folio::reader {

class Display {
 public:
  virtual ~Display() = default;
  virtual int width() const = 0;   // pixels of the framebuffer drawn into
  virtual int height() const = 0;
  // Makes the GLES2 context current and binds the framebuffer to draw this frame into
  // (an FBO for headless, 0 for a window surface).
  virtual void beginFrame() = 0;
  // Shows the frame. damage: the changed rectangle (top-left origin); nullptr = the whole frame.
  // false: the display failed (the caller stops in a safe state).
  virtual bool present(const Rect* damage) = 0;
};

}  // namespace folio::reader
