// The KMS display's frame store on a real GLES2 implementation (Mesa llvmpipe, EGL surfaceless;
// GBM needs a DRM card, the store does not): the copy reproduces the store exactly and upright,
// pixels persist between frames (partial redraws), and the caller's GL state survives the copy.
#include <gtest/gtest.h>

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <vector>

#include "kms/frame_store.h"
#include "kms/kms_display.h"

namespace folio::test {
namespace {

using platform::kms::FrameStore;

class SurfacelessContext {
 public:
  SurfacelessContext() {
    auto get_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_display) return;
    display_ = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display_ == EGL_NO_DISPLAY || !eglInitialize(display_, nullptr, nullptr)) return;
    eglBindAPI(EGL_OPENGL_ES_API);
    const EGLint attribs[] = {EGL_SURFACE_TYPE, 0, EGL_RENDERABLE_TYPE, EGL_OPENGL_ES2_BIT, EGL_NONE};
    EGLConfig config;
    EGLint n = 0;
    if (!eglChooseConfig(display_, attribs, &config, 1, &n) || n < 1) return;
    const EGLint ctx[] = {EGL_CONTEXT_CLIENT_VERSION, 2, EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, ctx);
    ok_ = context_ != EGL_NO_CONTEXT && eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_);
  }
  ~SurfacelessContext() {
    if (display_ == EGL_NO_DISPLAY) return;
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    eglTerminate(display_);
  }
  bool ok() const { return ok_; }

 private:
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  bool ok_ = false;
};

struct Target {
  GLuint tex = 0, fbo = 0;
  Target(int w, int h) {
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, tex, 0);
    glBindTexture(GL_TEXTURE_2D, 0);
  }
  ~Target() {
    glDeleteFramebuffers(1, &fbo);
    glDeleteTextures(1, &tex);
  }
};

std::vector<std::uint8_t> readback(GLuint fbo, int w, int h) {
  std::vector<std::uint8_t> px(static_cast<std::size_t>(w) * h * 4);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
  return px;
}

void fillRect(int x, int y, int w, int h, float r, float g, float b) {  // GL (bottom-left) coordinates
  glEnable(GL_SCISSOR_TEST);
  glScissor(x, y, w, h);
  glClearColor(r, g, b, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
}

TEST(FrameStore, CopyIsExactUprightPersistentAndKeepsTheCallersState) {
  SurfacelessContext gl;
  if (!gl.ok()) GTEST_SKIP() << "EGL surfaceless (Mesa) with GLES2 is not available";
  const int w = 37, h = 21;
  FrameStore store(w, h, "test: ");

  store.bind();
  GLint bound = -1, viewport[4] = {};
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &bound);
  glGetIntegerv(GL_VIEWPORT, viewport);
  EXPECT_EQ(static_cast<GLuint>(bound), store.framebuffer());
  EXPECT_NE(store.framebuffer(), 0u) << "callers must query the binding, it is not 0";
  EXPECT_EQ(viewport[2], w);
  EXPECT_EQ(viewport[3], h);
  GLint depth_bits = 0;
  glGetIntegerv(GL_DEPTH_BITS, &depth_bits);
  EXPECT_GE(depth_bits, 16) << "the renderer needs a depth buffer";

  fillRect(0, 0, w, h, 1.0f, 0.0f, 0.0f);
  fillRect(5, 3, 10, 6, 0.0f, 1.0f, 0.0f);  // near the bottom-left corner, in GL terms

  // Caller state that the copy must not disturb.
  const GLuint dummy_buffer = [] {
    GLuint b = 0;
    glGenBuffers(1, &b);
    return b;
  }();
  static const GLfloat client_data[8] = {};
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 12, client_data);
  glEnableVertexAttribArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, dummy_buffer);
  glActiveTexture(GL_TEXTURE3);
  glEnable(GL_SCISSOR_TEST);
  glEnable(GL_BLEND);
  glEnable(GL_DEPTH_TEST);
  glViewport(1, 2, 3, 4);

  Target first(w, h);
  store.copyTo(first.fbo);
  ASSERT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));

  GLint v[4] = {}, active = 0, array_buffer = 0, enabled = 0, size = 0, stride = 0;
  void* pointer = nullptr;
  glGetIntegerv(GL_VIEWPORT, v);
  glGetIntegerv(GL_ACTIVE_TEXTURE, &active);
  glGetIntegerv(GL_ARRAY_BUFFER_BINDING, &array_buffer);
  glGetVertexAttribiv(0, GL_VERTEX_ATTRIB_ARRAY_ENABLED, &enabled);
  glGetVertexAttribiv(0, GL_VERTEX_ATTRIB_ARRAY_SIZE, &size);
  glGetVertexAttribiv(0, GL_VERTEX_ATTRIB_ARRAY_STRIDE, &stride);
  glGetVertexAttribPointerv(0, GL_VERTEX_ATTRIB_ARRAY_POINTER, &pointer);
  EXPECT_EQ(v[0], 1);
  EXPECT_EQ(v[1], 2);
  EXPECT_EQ(v[2], 3);
  EXPECT_EQ(v[3], 4);
  EXPECT_EQ(active, GL_TEXTURE3);
  EXPECT_EQ(static_cast<GLuint>(array_buffer), dummy_buffer);
  EXPECT_TRUE(enabled);
  EXPECT_EQ(size, 3);
  EXPECT_EQ(stride, 12);
  EXPECT_EQ(pointer, static_cast<const void*>(client_data));
  EXPECT_TRUE(glIsEnabled(GL_SCISSOR_TEST));
  EXPECT_TRUE(glIsEnabled(GL_BLEND));
  EXPECT_TRUE(glIsEnabled(GL_DEPTH_TEST));
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  glDisableVertexAttribArray(0);

  const std::vector<std::uint8_t> src = readback(store.framebuffer(), w, h);
  const std::vector<std::uint8_t> out = readback(first.fbo, w, h);
  EXPECT_EQ(out, src) << "the copy reproduces the store pixel for pixel, same orientation";
  const auto at = [&](const std::vector<std::uint8_t>& px, int x, int y) { return &px[(y * w + x) * 4]; };
  EXPECT_EQ(at(out, 5, 3)[1], 255);   // green block's corner
  EXPECT_EQ(at(out, 4, 3)[0], 255);   // red just left of it
  EXPECT_EQ(at(out, 14, 8)[1], 255);  // green block's far corner
  EXPECT_EQ(at(out, 15, 8)[0], 255);

  // A later frame redraws only a small rectangle: the rest is still there.
  store.bind();
  fillRect(30, 15, 4, 4, 0.0f, 0.0f, 1.0f);
  Target second(w, h);
  store.copyTo(second.fbo);
  const std::vector<std::uint8_t> later = readback(second.fbo, w, h);
  int changed = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool in_blue = x >= 30 && x < 34 && y >= 15 && y < 19;
      const bool same = std::equal(at(later, x, y), at(later, x, y) + 4, at(out, x, y));
      if (in_blue) {
        EXPECT_EQ(at(later, x, y)[2], 255);
      } else if (!same) {
        ++changed;
      }
    }
  EXPECT_EQ(changed, 0) << "pixels outside the redrawn rectangle persist";
  glDeleteBuffers(1, &dummy_buffer);
}

}  // namespace
}  // namespace folio::test
