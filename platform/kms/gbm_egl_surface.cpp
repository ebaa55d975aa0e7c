// The real scanout surface: a GBM device and surface on the DRM descriptor, EGL on GBM with a GLES2
// context (as kmscube sets it up), and a persistent frame store (an FBO with colour texture and depth)
// that beginFrame() binds; swap() copies the store to the window surface with one textured triangle.
// The store keeps last frame's pixels, so a caller can redraw only the damaged rectangle even though
// GBM hands out buffers whose content is two or three frames old.
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES2/gl2.h>
#include <GLES2/gl2ext.h>
#include <gbm.h>

#include <cstring>
#include <string>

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

const char* kCopyVertex = R"glsl(
attribute vec2 a_pos;
varying vec2 v_uv;
void main() { v_uv = a_pos * 0.5 + 0.5; gl_Position = vec4(a_pos, 0.0, 1.0); }
)glsl";
const char* kCopyFragment = R"glsl(
precision mediump float;
uniform sampler2D u_store;
varying vec2 v_uv;
void main() { gl_FragColor = vec4(texture2D(u_store, v_uv).rgb, 1.0); }
)glsl";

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
    initStore(where);
  }

  ~GbmEglSurface() override { destroy(); }

  void beginFrame() override {
    eglMakeCurrent(display_, window_, window_, context_);
    glBindFramebuffer(GL_FRAMEBUFFER, store_fbo_);
    glViewport(0, 0, width_, height_);
  }

  bool swap(ScanoutBuffer* front, std::string* error) override {
    eglMakeCurrent(display_, window_, window_, context_);
    copyStoreToWindow();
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

  GLuint compile(GLenum type, const char* src, const std::string& where) {
    const GLuint s = glCreateShader(type);
    glShaderSource(s, 1, &src, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) fail(where + "GLES2: the frame-store copy shader does not compile");
    return s;
  }

  void initStore(const std::string& where) {
    glGenTextures(1, &store_tex_);
    glBindTexture(GL_TEXTURE_2D, store_tex_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, width_, height_, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    const char* gl_ext = reinterpret_cast<const char*>(glGetString(GL_EXTENSIONS));
    glGenRenderbuffers(1, &store_depth_);
    glBindRenderbuffer(GL_RENDERBUFFER, store_depth_);
    glRenderbufferStorage(GL_RENDERBUFFER, hasExtension(gl_ext, "GL_OES_depth24") ? GL_DEPTH_COMPONENT24_OES
                                                                                   : GL_DEPTH_COMPONENT16,
                          width_, height_);
    glGenFramebuffers(1, &store_fbo_);
    glBindFramebuffer(GL_FRAMEBUFFER, store_fbo_);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, store_tex_, 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, store_depth_);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      fail(where + "GLES2: the " + std::to_string(width_) + "x" + std::to_string(height_) +
           " frame store is not a complete framebuffer");
    glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

    const GLuint vs = compile(GL_VERTEX_SHADER, kCopyVertex, where);
    const GLuint fs = compile(GL_FRAGMENT_SHADER, kCopyFragment, where);
    copy_program_ = glCreateProgram();
    glAttachShader(copy_program_, vs);
    glAttachShader(copy_program_, fs);
    glBindAttribLocation(copy_program_, 0, "a_pos");
    glLinkProgram(copy_program_);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(copy_program_, GL_LINK_STATUS, &ok);
    if (!ok) fail(where + "GLES2: the frame-store copy program does not link");
    copy_sampler_ = glGetUniformLocation(copy_program_, "u_store");
    const GLfloat triangle[] = {-1.0f, -1.0f, 3.0f, -1.0f, -1.0f, 3.0f};  // covers the viewport
    glGenBuffers(1, &copy_vbo_);
    glBindBuffer(GL_ARRAY_BUFFER, copy_vbo_);
    glBufferData(GL_ARRAY_BUFFER, sizeof triangle, triangle, GL_STATIC_DRAW);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
  }

  // One full-screen triangle sampling the store; the caller's GL state is put back afterwards.
  void copyStoreToWindow() {
    GLint program = 0, array_buffer = 0, active_texture = 0, texture = 0, viewport[4] = {0, 0, 0, 0};
    glGetIntegerv(GL_CURRENT_PROGRAM, &program);
    glGetIntegerv(GL_ARRAY_BUFFER_BINDING, &array_buffer);
    glGetIntegerv(GL_ACTIVE_TEXTURE, &active_texture);
    glGetIntegerv(GL_VIEWPORT, viewport);
    const GLboolean scissor = glIsEnabled(GL_SCISSOR_TEST), depth = glIsEnabled(GL_DEPTH_TEST),
                    blend = glIsEnabled(GL_BLEND), cull = glIsEnabled(GL_CULL_FACE);
    GLint attrib_enabled = 0;
    glGetVertexAttribiv(0, GL_VERTEX_ATTRIB_ARRAY_ENABLED, &attrib_enabled);
    glActiveTexture(GL_TEXTURE0);
    glGetIntegerv(GL_TEXTURE_BINDING_2D, &texture);

    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, width_, height_);
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glUseProgram(copy_program_);
    glBindTexture(GL_TEXTURE_2D, store_tex_);
    glUniform1i(copy_sampler_, 0);
    glBindBuffer(GL_ARRAY_BUFFER, copy_vbo_);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
    glDrawArrays(GL_TRIANGLES, 0, 3);

    if (!attrib_enabled) glDisableVertexAttribArray(0);
    glBindTexture(GL_TEXTURE_2D, static_cast<GLuint>(texture));
    glActiveTexture(static_cast<GLenum>(active_texture));
    glBindBuffer(GL_ARRAY_BUFFER, static_cast<GLuint>(array_buffer));
    glUseProgram(static_cast<GLuint>(program));
    glViewport(viewport[0], viewport[1], viewport[2], viewport[3]);
    if (scissor) glEnable(GL_SCISSOR_TEST);
    if (depth) glEnable(GL_DEPTH_TEST);
    if (blend) glEnable(GL_BLEND);
    if (cull) glEnable(GL_CULL_FACE);
  }

  void destroy() {
    if (display_ != EGL_NO_DISPLAY && context_ != EGL_NO_CONTEXT && window_ != EGL_NO_SURFACE &&
        eglMakeCurrent(display_, window_, window_, context_)) {
      if (copy_vbo_) glDeleteBuffers(1, &copy_vbo_);
      if (copy_program_) glDeleteProgram(copy_program_);
      if (store_fbo_) glDeleteFramebuffers(1, &store_fbo_);
      if (store_depth_) glDeleteRenderbuffers(1, &store_depth_);
      if (store_tex_) glDeleteTextures(1, &store_tex_);
    }
    copy_vbo_ = copy_program_ = store_fbo_ = store_depth_ = store_tex_ = 0;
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
  GLuint store_tex_ = 0, store_depth_ = 0, store_fbo_ = 0, copy_program_ = 0, copy_vbo_ = 0;
  GLint copy_sampler_ = -1;
};

}  // namespace

std::unique_ptr<ScanoutSurface> makeGbmEglSurface(DrmDevice& device, int width, int height) {
  return std::make_unique<GbmEglSurface>(device, width, height);
}

}  // namespace folio::platform::kms
