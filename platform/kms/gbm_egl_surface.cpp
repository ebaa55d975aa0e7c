// The real scanout surface: a GBM device and surface on the DRM descriptor, EGL on GBM with a GLES2
// context (as kmscube sets it up), and the persistent frame store (frame_store.h) that beginFrame()
// binds; swap() copies the store into the window surface, swaps and locks the new front buffer.
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES2/gl2.h>
#include <GLES2/gl2ext.h>
#include <gbm.h>

#include <cstring>
#include <string>

#include "kms/frame_store.h"
#include "kms/kms_display.h"
#include "kms/scanout_surface.h"

namespace folio::platform::kms {
namespace {

const char* eglErrorName(EGLint e) {
  switch (e) {
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_WINDOW: return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_CONTEXT_LOST: return "EGL_CONTEXT_LOST";
    default: return "EGL error";
  }
}

bool hasExtension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)); p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

class GbmEglSurface final : public ScanoutSurface {
 public:
  GbmEglSurface(DrmDevice& dev, int width, int height) : width_(width), height_(height) {
    const std::string where = dev.path() + ": ";
    gbm_ = gbm_create_device(dev.fd());
    if (!gbm_) fail(where + "GBM: cannot create a device on the card");
    surface_ = gbm_surface_create(gbm_, width, height, GBM_FORMAT_XRGB8888,
                                  GBM_BO_USE_SCANOUT | GBM_BO_USE_RENDERING);
    if (!surface_) fail(where + "GBM: cannot create a " + std::to_string(width) + "x" + std::to_string(height) +
                        " XRGB8888 scanout surface");
    initEgl(where);
    try {
      store_ = std::make_unique<FrameStore>(width, height, where);
    } catch (...) {
      destroy();
      throw;
    }
  }

  ~GbmEglSurface() override { destroy(); }

  void beginFrame() override {
    eglMakeCurrent(display_, window_, window_, context_);
    store_->bind();
  }

  bool swap(ScanoutBuffer* front, std::string* error) override {
    eglMakeCurrent(display_, window_, window_, context_);
    store_->copyTo(0);
    if (!eglSwapBuffers(display_, window_)) {
      *error = std::string("EGL: eglSwapBuffers failed: ") + eglErrorName(eglGetError());
      return false;
    }
    gbm_bo* bo = gbm_surface_lock_front_buffer(surface_);
    if (!bo) {
      *error = "GBM: no front buffer after the swap";
      return false;
    }
    front->key = bo;
    front->handle = gbm_bo_get_handle(bo).u32;
    front->pitch = gbm_bo_get_stride(bo);
    front->width = gbm_bo_get_width(bo);
    front->height = gbm_bo_get_height(bo);
    front->fourcc = gbm_bo_get_format(bo);
    return true;
  }

  void release(const void* key) override {
    gbm_surface_release_buffer(surface_, static_cast<gbm_bo*>(const_cast<void*>(key)));
  }

 private:
  [[noreturn]] void fail(const std::string& what) {
    destroy();
    throw KmsError(what);
  }

  void initEgl(const std::string& where) {
    auto get_platform_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    const char* client_ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (get_platform_display && hasExtension(client_ext, "EGL_KHR_platform_gbm"))
      display_ = get_platform_display(EGL_PLATFORM_GBM_KHR, gbm_, nullptr);
    else if (get_platform_display && hasExtension(client_ext, "EGL_MESA_platform_gbm"))
      display_ = get_platform_display(EGL_PLATFORM_GBM_MESA, gbm_, nullptr);
    else
      display_ = eglGetDisplay(reinterpret_cast<EGLNativeDisplayType>(gbm_));
    if (display_ == EGL_NO_DISPLAY) fail(where + "EGL: no display on GBM");
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display_, &major, &minor))
      fail(where + "EGL: eglInitialize on GBM failed: " + eglErrorName(eglGetError()));
    egl_initialized_ = true;
    if (!eglBindAPI(EGL_OPENGL_ES_API)) fail(where + "EGL: no OpenGL ES API");

    // A window config whose native visual is the GBM surface's format (XRGB8888).
    const EGLint attribs[] = {EGL_SURFACE_TYPE, EGL_WINDOW_BIT, EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8,
                              EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 0, EGL_RENDERABLE_TYPE, EGL_OPENGL_ES2_BIT,
                              EGL_NONE};
    EGLConfig configs[64];
    EGLint count = 0;
    if (!eglChooseConfig(display_, attribs, configs, 64, &count) || count == 0)
      fail(where + "EGL: no GLES2 window config with 8-bit RGB");
    EGLConfig config = nullptr;
    for (EGLint i = 0; i < count && !config; ++i) {
      EGLint visual = 0;
      if (eglGetConfigAttrib(display_, configs[i], EGL_NATIVE_VISUAL_ID, &visual) &&
          static_cast<std::uint32_t>(visual) == GBM_FORMAT_XRGB8888)
        config = configs[i];
    }
    if (!config) fail(where + "EGL: no config matches GBM format XRGB8888");
    const EGLint context_attribs[] = {EGL_CONTEXT_CLIENT_VERSION, 2, EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attribs);
    if (context_ == EGL_NO_CONTEXT) fail(where + "EGL: cannot create a GLES2 context: " + eglErrorName(eglGetError()));
    window_ = eglCreateWindowSurface(display_, config, reinterpret_cast<EGLNativeWindowType>(surface_), nullptr);
    if (window_ == EGL_NO_SURFACE)
      fail(where + "EGL: cannot create a window surface on GBM: " + eglErrorName(eglGetError()));
    if (!eglMakeCurrent(display_, window_, window_, context_))
      fail(where + "EGL: eglMakeCurrent failed: " + eglErrorName(eglGetError()));
  }

  void destroy() {
    if (store_ && eglMakeCurrent(display_, window_, window_, context_)) store_.reset();  // needs the context
    store_.reset();
    if (display_ != EGL_NO_DISPLAY) {
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      if (window_ != EGL_NO_SURFACE) eglDestroySurface(display_, window_);
      if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
      if (egl_initialized_) eglTerminate(display_);
    }
    window_ = EGL_NO_SURFACE;
    context_ = EGL_NO_CONTEXT;
    display_ = EGL_NO_DISPLAY;
    egl_initialized_ = false;
    if (surface_) gbm_surface_destroy(surface_);
    if (gbm_) gbm_device_destroy(gbm_);
    surface_ = nullptr;
    gbm_ = nullptr;
  }

  int width_, height_;
  gbm_device* gbm_ = nullptr;
  gbm_surface* surface_ = nullptr;
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  EGLSurface window_ = EGL_NO_SURFACE;
  bool egl_initialized_ = false;
  std::unique_ptr<FrameStore> store_;
};

}  // namespace

std::unique_ptr<ScanoutSurface> makeGbmEglSurface(DrmDevice& device, int width, int height) {
  return std::make_unique<GbmEglSurface>(device, width, height);
}

}  // namespace folio::platform::kms
