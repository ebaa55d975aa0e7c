// The GLSL ES 1.00 dither snippet on a real GLES2 implementation (Mesa llvmpipe through EGL
// surfaceless): it compiles, and a gradient dithered by it equals the CPU reference pixel for pixel
// at a size that is not a multiple of the 8x8 tile (so the top-left pixel convention is checked too).
#include <gtest/gtest.h>

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES2/gl2.h>

#include <string>
#include <vector>

#include "eink/eink.h"

namespace folio::test {
namespace {

class GlesContext {
 public:
  GlesContext() {
    auto get_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_display) return;
    display_ = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display_ == EGL_NO_DISPLAY || !eglInitialize(display_, nullptr, nullptr)) return;
    eglBindAPI(EGL_OPENGL_ES_API);
    // EGL_SURFACE_TYPE defaults to EGL_WINDOW_BIT, which surfaceless configs lack.
    const EGLint attribs[] = {EGL_SURFACE_TYPE, 0, EGL_RENDERABLE_TYPE, EGL_OPENGL_ES2_BIT, EGL_NONE};
    EGLConfig config;
    EGLint n = 0;
    if (!eglChooseConfig(display_, attribs, &config, 1, &n) || n < 1) return;
    const EGLint ctx_attribs[] = {EGL_CONTEXT_CLIENT_VERSION, 2, EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, ctx_attribs);
    ok_ = context_ != EGL_NO_CONTEXT && eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_);
  }
  ~GlesContext() {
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

GLuint compile(GLenum type, const std::string& src, std::string* log) {
  const GLuint s = glCreateShader(type);
  const char* text = src.c_str();
  glShaderSource(s, 1, &text, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char buf[2048] = {};
    glGetShaderInfoLog(s, sizeof buf, nullptr, buf);
    *log = buf;
  }
  return s;
}

GLuint texture8(int w, int h, const std::uint8_t* bytes, GLenum wrap) {
  GLuint t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_LUMINANCE, w, h, 0, GL_LUMINANCE, GL_UNSIGNED_BYTE, bytes);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap);
  return t;
}

TEST(DitherGlsl, SnippetMatchesTheCpuReferenceOnLlvmpipe) {
  GlesContext gl;
  if (!gl.ok()) GTEST_SKIP() << "EGL surfaceless (Mesa) with GLES2 is not available";
  const int w = 45, h = 27;  // not multiples of 8
  std::vector<std::uint8_t> src(w * h);  // top row first, every gray value appears
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) src[y * w + x] = static_cast<std::uint8_t>((x * 6 + y * 37) % 256);

  const std::string vs = "attribute vec2 a_pos;\nvoid main() { gl_Position = vec4(a_pos, 0.0, 1.0); }\n";
  // highp gray: Mesa evaluates mediump in fp16, whose rounding of gray * 15 (up to 0.004) can cross
  // a threshold; the CPU reference is exact for exact inputs.
  const auto program = [&](const std::string& output) {
    const std::string fs = std::string("precision highp float;\n") + eink::ditherGlsl() +
                           "uniform highp sampler2D u_src;\nuniform vec2 u_size;\n"
                           "void main() {\n"
                           "  vec2 pixel = vec2(gl_FragCoord.x, u_size.y - gl_FragCoord.y);\n"
                           "  float gray = texture2D(u_src, pixel / u_size).r;\n"
                           "  gl_FragColor = vec4(vec3(" + output + "), 1.0);\n"
                           "}\n";
    std::string log;
    const GLuint v = compile(GL_VERTEX_SHADER, vs, &log);
    EXPECT_TRUE(log.empty()) << log;
    const GLuint f = compile(GL_FRAGMENT_SHADER, fs, &log);
    EXPECT_TRUE(log.empty()) << "the snippet does not compile as GLSL ES 1.00:\n" << log;
    const GLuint prog = glCreateProgram();
    glAttachShader(prog, v);
    glAttachShader(prog, f);
    glBindAttribLocation(prog, 0, "a_pos");
    glLinkProgram(prog);
    GLint linked = 0;
    glGetProgramiv(prog, GL_LINK_STATUS, &linked);
    EXPECT_TRUE(linked);
    glDeleteShader(v);
    glDeleteShader(f);
    return prog;
  };
  const GLuint prog = program("folio_dither(gray, pixel)");
  const GLuint copy = program("gray");
  ASSERT_FALSE(HasFailure());

  GLuint color = 0, fbo = 0;
  glGenTextures(1, &color);
  glBindTexture(GL_TEXTURE_2D, color);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color, 0);
  ASSERT_EQ(glCheckFramebufferStatus(GL_FRAMEBUFFER), static_cast<GLenum>(GL_FRAMEBUFFER_COMPLETE));

  glActiveTexture(GL_TEXTURE0);
  const GLuint src_tex = texture8(w, h, src.data(), GL_CLAMP_TO_EDGE);
  glActiveTexture(GL_TEXTURE1);
  const GLuint dither_tex = texture8(8, 8, eink::ditherThresholdTexture().data(), GL_REPEAT);
  const GLfloat tri[] = {-1.0f, -1.0f, 3.0f, -1.0f, -1.0f, 3.0f};
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, tri);
  glViewport(0, 0, w, h);
  const auto use = [&](GLuint p) {
    glUseProgram(p);
    glUniform1i(glGetUniformLocation(p, "u_src"), 0);
    glUniform1i(glGetUniformLocation(p, "u_folio_dither"), 1);
    glUniform2f(glGetUniformLocation(p, "u_size"), float(w), float(h));
  };
  std::vector<std::uint8_t> rgba(w * h * 4);

  // First the GL implementation itself: a plain copy of the gradient must come back unchanged
  // (otherwise a dither mismatch would say more about the rasterizer than about the snippet).
  use(copy);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  int copy_errors = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) copy_errors += rgba[((h - 1 - y) * w + x) * 4] != src[y * w + x];
  if (copy_errors)
    GTEST_SKIP() << "this GLES2 implementation (" << glGetString(GL_RENDERER) << ") does not copy a texture "
                 << "exactly (" << copy_errors << " of " << w * h << " pixels differ)";

  use(prog);
  for (eink::Levels levels : {eink::Levels::kGray16, eink::Levels::kMono}) {
    glUniform1f(glGetUniformLocation(prog, "u_folio_levels"), float(static_cast<int>(levels)));
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    ASSERT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
    int mismatches = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const std::uint8_t gpu = rgba[((h - 1 - y) * w + x) * 4];  // GL rows are bottom-up
        const std::uint8_t cpu = eink::ditherPixel(src[y * w + x] / 255.0f, x, y, levels);
        if (gpu != cpu && ++mismatches <= 5)
          ADD_FAILURE() << "levels " << static_cast<int>(levels) << " pixel " << x << "," << y << " gray "
                        << int(src[y * w + x]) << ": gpu " << int(gpu) << " cpu " << int(cpu);
      }
    EXPECT_EQ(mismatches, 0);
  }
  glDeleteTextures(1, &src_tex);
  glDeleteTextures(1, &dither_tex);
  glDeleteTextures(1, &color);
  glDeleteFramebuffers(1, &fbo);
  glDeleteProgram(prog);
  glDeleteProgram(copy);
}

}  // namespace
}  // namespace folio::test
