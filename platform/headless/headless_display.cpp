// EGL surfaceless set-up in kmscube's order: client extensions, platform display, initialize,
// ES2 config, context, make current without a surface; then an FBO the frame is drawn into.
#include "platform/headless/headless_display.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES2/gl2.h>
#include <GLES2/gl2ext.h>

#include <cstring>
#include <string_view>

namespace folio::platform {
namespace {

bool hasExtension(const char* list, std::string_view name) {
  if (!list) return false;
  std::string_view all(list);
  for (std::size_t pos = 0; pos < all.size();) {
    const std::size_t end = std::min(all.find(' ', pos), all.size());
    if (all.substr(pos, end - pos) == name) return true;
    pos = end + 1;
  }
  return false;
}

[[noreturn]] void fail(const std::string& what) {
  throw NoDisplayError("headless display: " + what);
}

}  // namespace

std::unique_ptr<HeadlessDisplay> HeadlessDisplay::open(int width, int height) {
  if (width < 1 || height < 1 || width > 8192 || height > 8192)
    throw std::invalid_argument("headless display: size " + std::to_string(width) + "x" +
                                std::to_string(height) + " outside 1..8192");
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!hasExtension(client, "EGL_MESA_platform_surfaceless"))
    fail("EGL has no EGL_MESA_platform_surfaceless (is Mesa's libEGL installed?)");
  auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_display) fail("eglGetPlatformDisplayEXT is missing");

  std::unique_ptr<HeadlessDisplay> d(new HeadlessDisplay());
  EGLDisplay dpy = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (dpy == EGL_NO_DISPLAY) fail("no surfaceless EGL display");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(dpy, &major, &minor)) fail("eglInitialize failed on the surfaceless platform");
  d->egl_display_ = dpy;
  if (!hasExtension(eglQueryString(dpy, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context"))
    fail("EGL_KHR_surfaceless_context is missing");
  if (!eglBindAPI(EGL_OPENGL_ES_API)) fail("eglBindAPI(EGL_OPENGL_ES_API) failed");

  const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_ES2_BIT, EGL_SURFACE_TYPE,
                                   EGL_DONT_CARE, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (!eglChooseConfig(dpy, config_attribs, &config, 1, &count) || count < 1)
    fail("no EGL config with OpenGL ES 2");
  const EGLint context_attribs[] = {EGL_CONTEXT_CLIENT_VERSION, 2, EGL_NONE};
  EGLContext ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, context_attribs);
  if (ctx == EGL_NO_CONTEXT) fail("eglCreateContext (OpenGL ES 2) failed");
  d->egl_context_ = ctx;
  if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx))
    fail("eglMakeCurrent without a surface failed");
  if (const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER))) d->renderer_ = r;

  d->width_ = width;
  d->height_ = height;
  GLuint fbo = 0, color = 0, depth = 0;
  glGenTextures(1, &color);
  glBindTexture(GL_TEXTURE_2D, color);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glGenRenderbuffers(1, &depth);
  glBindRenderbuffer(GL_RENDERBUFFER, depth);
  const bool depth24 =
      hasExtension(reinterpret_cast<const char*>(glGetString(GL_EXTENSIONS)), "GL_OES_depth24");
  glRenderbufferStorage(GL_RENDERBUFFER, depth24 ? GL_DEPTH_COMPONENT24_OES : GL_DEPTH_COMPONENT16,
                        width, height);
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
  d->fbo_ = fbo;
  d->color_ = color;
  d->depth_ = depth;
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    fail("the " + std::to_string(width) + "x" + std::to_string(height) + " FBO is incomplete");
  glViewport(0, 0, width, height);
  glClearColor(0, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  d->pixels_.assign(std::size_t(width) * std::size_t(height) * 4, 0);
  d->row_.assign(std::size_t(width) * 4, 0);
  return d;
}

HeadlessDisplay::~HeadlessDisplay() {
  auto dpy = static_cast<EGLDisplay>(egl_display_);
  if (!dpy) return;
  if (egl_context_) {
    eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, static_cast<EGLContext>(egl_context_));
    if (fbo_) glDeleteFramebuffers(1, &fbo_);
    if (color_) glDeleteTextures(1, &color_);
    if (depth_) glDeleteRenderbuffers(1, &depth_);
    eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(dpy, static_cast<EGLContext>(egl_context_));
  }
  eglTerminate(dpy);
}

void HeadlessDisplay::beginFrame() {
  eglMakeCurrent(static_cast<EGLDisplay>(egl_display_), EGL_NO_SURFACE, EGL_NO_SURFACE,
                 static_cast<EGLContext>(egl_context_));
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, width_, height_);
}

bool HeadlessDisplay::present(const Rect* damage) {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, pixels_.data());
  if (glGetError() != GL_NO_ERROR) return false;
  // GL rows run bottom-up; flip in place to the top-down order of Image and Rect.
  const std::size_t stride = std::size_t(width_) * 4;
  for (int y = 0; y < height_ / 2; ++y) {
    std::uint8_t* a = pixels_.data() + std::size_t(y) * stride;
    std::uint8_t* b = pixels_.data() + std::size_t(height_ - 1 - y) * stride;
    std::memcpy(row_.data(), a, stride);
    std::memcpy(a, b, stride);
    std::memcpy(b, row_.data(), stride);
  }
  last_damage_ = damage ? damage->intersected({0, 0, width_, height_}) : Rect{0, 0, width_, height_};
  ++presented_;
  return true;
}

}  // namespace folio::platform
