#pragma once
// The KMS display's frame store: an FBO (RGBA colour texture + depth renderbuffer) the caller draws
// into, whose pixels persist from frame to frame, and one full-screen triangle that copies it into
// another framebuffer (the EGL window surface's, 0) before each swap. GBM hands out buffers that
// are two or three frames old, so redrawing only the damaged rectangle needs a store like this.
// Needs a current GLES2 context for construction, use and destruction.
#include <GLES2/gl2.h>

#include <string>

namespace folio::platform::kms {

class FrameStore {
 public:
  // Throws KmsError ("<where>GLES2: ...") when the FBO is incomplete or the copy program fails.
  FrameStore(int width, int height, const std::string& where);
  ~FrameStore();
  FrameStore(const FrameStore&) = delete;
  FrameStore& operator=(const FrameStore&) = delete;

  // Binds the store and sets the viewport to all of it.
  void bind() const;
  GLuint framebuffer() const { return fbo_; }
  // Draws the store into `target` (all of it); the caller's program, buffer, texture binding,
  // viewport, scissor/depth/blend/cull enables and attribute 0 are put back. Leaves `target` bound.
  void copyTo(GLuint target) const;

 private:
  void release();

  int width_, height_;
  GLuint tex_ = 0, depth_ = 0, fbo_ = 0, program_ = 0, vbo_ = 0;
  GLint sampler_ = -1;
};

}  // namespace folio::platform::kms
