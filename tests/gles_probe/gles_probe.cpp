// gles_probe: is GLSL ES 1.00 rounding arithmetic exact on this GLES2 implementation?
//
// A standalone program (no folio code) that opens Mesa's surfaceless EGL platform, draws one row
// of 64 pixels per (function, precision) into an RGBA8 FBO and reads it back. Pixel i evaluates the
// function at x = i / 4 - 8 (taken from gl_FragCoord, so it is exact in fp32 and fp16), and writes
// (16 v + 128) / 255 to red: the byte read back is 16 v + 128, exact for every v on the 1/16 grid in
// [-8, 8). The expected bytes are computed here on the CPU. Rows: floor, fract, mod, ceil,
// float(int()), x - fract(x), floor built from step() sums (the e-ink dither's form), floor of a
// uniform, GL_NEAREST texel selection (llvmpipe floors the texel coordinate internally), and
// x - mod(x, 1.0); each in highp and in mediump.
//
// It prints GL_RENDERER, the Mesa environment it saw, one line per row (ok / the first wrong
// values) and "gles_probe: N wrong of M values"; exit status 0 if all are exact, 1 if not, 77 if
// there is no EGL surfaceless GLES2 (a skip). docs/armhf-llvmpipe.md says what it found on
// qemu-arm and how to run it.
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES2/gl2.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

constexpr int kWidth = 64;

float inputAt(int i) { return static_cast<float>(i) * 0.25f - 8.0f; }

struct Probe {
  const char* name;
  const char* glsl;          // an expression in x (and u_x, u_tex); the result is clamped to [-8, 8)
  float (*cpu)(float x);     // the exact answer
};

float cpuFloor(float x) { return std::floor(x); }
float cpuFract(float x) { return x - std::floor(x); }
float cpuMod3(float x) { return x - 3.0f * std::floor(x / 3.0f); }
float cpuCeil(float x) { return std::ceil(x); }
float cpuTrunc(float x) { return std::trunc(x); }
float cpuUniformFloor(float) { return 2.0f; }      // floor(u_x), u_x = 2.5

const Probe kProbes[] = {
    {"floor(x)", "floor(x)", cpuFloor},
    {"fract(x)", "fract(x)", cpuFract},
    {"mod(x,3.0)", "mod(x, 3.0)", cpuMod3},
    {"ceil(x)", "ceil(x)", cpuCeil},
    {"float(int(x))", "float(int(x))", cpuTrunc},
    {"x-fract(x)", "x - fract(x)", cpuFloor},
    {"x-mod(x,1.0)", "x - mod(x, 1.0)", cpuFloor},
    {"step-sum floor", "stepFloor(x)", cpuFloor},
    {"floor(uniform)", "floor(u_x)", cpuUniformFloor},
    // 16 texels, texel k holds k * 16: sampling at (x + 8) / 16 selects texel floor(x + 8).
    {"NEAREST texel", "texture2D(u_tex, vec2((x + 8.0) / 16.0, 0.5)).r * 255.0 / 16.0 - 8.0", cpuFloor},
};

const char* const kVertex =
    "attribute vec2 a_pos;\n"
    "void main() { gl_Position = vec4(a_pos, 0.0, 1.0); }\n";

std::string fragment(const char* precision, const char* expr) {
  std::string s = "precision ";
  s += precision;
  s += " float;\n"
       "uniform float u_x;\n"
       "uniform sampler2D u_tex;\n"
       // floor(y) for y in [-8, 8) without floor/fract/int: -8 + the number of integers j in
       // (-8, 8) with j <= y.
       "float stepFloor(float y) {\n"
       "  float k = -8.0;\n"
       "  for (float j = -7.0; j < 7.5; j += 1.0) k += step(j, y);\n"
       "  return k;\n"
       "}\n"
       "void main() {\n"
       "  float x = gl_FragCoord.x * 0.25 - 8.125;\n"   // pixel centre i + 0.5 -> i / 4 - 8
       "  float v = clamp(";
  s += expr;
  s += ", -8.0, 7.9375);\n"
       "  gl_FragColor = vec4((v * 16.0 + 128.0) / 255.0, 0.0, 0.0, 1.0);\n"
       "}\n";
  return s;
}

GLuint compileShader(GLenum type, const std::string& src) {
  const GLuint s = glCreateShader(type);
  const char* text = src.c_str();
  glShaderSource(s, 1, &text, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    std::fprintf(stderr, "gles_probe: shader does not compile:\n%s\n%s\n", src.c_str(), log);
    std::exit(1);
  }
  return s;
}

int byteFor(float v) {  // what an exact implementation writes for v (16 v + 128, rounded)
  const float c = std::fmin(std::fmax(v, -8.0f), 7.9375f);
  return static_cast<int>(std::lround(c * 16.0f + 128.0f));
}

bool initEgl() {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!client || !std::strstr(client, "EGL_MESA_platform_surfaceless")) return false;
  auto get_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_display) return false;
  EGLDisplay dpy = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (dpy == EGL_NO_DISPLAY || !eglInitialize(dpy, nullptr, nullptr)) return false;
  if (!eglBindAPI(EGL_OPENGL_ES_API)) return false;
  const EGLint attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_ES2_BIT, EGL_SURFACE_TYPE, EGL_DONT_CARE,
                            EGL_NONE};
  EGLConfig config = nullptr;
  EGLint n = 0;
  if (!eglChooseConfig(dpy, attribs, &config, 1, &n) || n < 1) return false;
  const EGLint ctx_attribs[] = {EGL_CONTEXT_CLIENT_VERSION, 2, EGL_NONE};
  EGLContext ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, ctx_attribs);
  return ctx != EGL_NO_CONTEXT && eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx);
}

}  // namespace

int main(int argc, char** argv) {
  bool verbose = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "-v") == 0) {
      verbose = true;
    } else {
      std::fprintf(stderr, "usage: %s [-v]   (-v: every value of a wrong row)\n", argv[0]);
      return 2;
    }
  }
  if (!initEgl()) {
    std::printf("gles_probe: SKIP: no EGL surfaceless display with OpenGL ES 2 (Mesa)\n");
    return 77;
  }
  std::printf("GL_RENDERER: %s\n", reinterpret_cast<const char*>(glGetString(GL_RENDERER)));
  for (const char* var : {"LP_NATIVE_VECTOR_WIDTH", "GALLIVM_PERF", "GALLIVM_DEBUG", "LP_NUM_THREADS"}) {
    const char* v = std::getenv(var);
    std::printf("%s=%s\n", var, v ? v : "(unset)");
  }

  const int rows = 2 * static_cast<int>(sizeof kProbes / sizeof kProbes[0]);
  GLuint color = 0, fbo = 0, tex = 0;
  glGenTextures(1, &color);
  glBindTexture(GL_TEXTURE_2D, color);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, kWidth, rows, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color, 0);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    std::fprintf(stderr, "gles_probe: the RGBA8 framebuffer is incomplete\n");
    return 1;
  }
  // The lookup texture: texel k (of 16) holds the byte 16 k.
  std::vector<unsigned char> lut(16);
  for (int k = 0; k < 16; ++k) lut[k] = static_cast<unsigned char>(16 * k);
  glActiveTexture(GL_TEXTURE0);
  glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D, tex);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_LUMINANCE, 16, 1, 0, GL_LUMINANCE, GL_UNSIGNED_BYTE, lut.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);

  const float quad[] = {-1.f, -1.f, 1.f, -1.f, -1.f, 1.f, 1.f, 1.f};
  glClearColor(0.f, 0.f, 0.f, 0.f);
  glClear(GL_COLOR_BUFFER_BIT);
  const GLuint vs = compileShader(GL_VERTEX_SHADER, kVertex);
  int row = 0;
  for (const char* precision : {"highp", "mediump"}) {
    for (const Probe& p : kProbes) {
      const GLuint fs = compileShader(GL_FRAGMENT_SHADER, fragment(precision, p.glsl));
      const GLuint prog = glCreateProgram();
      glAttachShader(prog, vs);
      glAttachShader(prog, fs);
      glBindAttribLocation(prog, 0, "a_pos");
      glLinkProgram(prog);
      GLint linked = 0;
      glGetProgramiv(prog, GL_LINK_STATUS, &linked);
      if (!linked) {
        std::fprintf(stderr, "gles_probe: %s %s does not link\n", precision, p.name);
        return 1;
      }
      glUseProgram(prog);
      glUniform1f(glGetUniformLocation(prog, "u_x"), 2.5f);
      glUniform1i(glGetUniformLocation(prog, "u_tex"), 0);
      glViewport(0, row, kWidth, 1);
      glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, quad);
      glEnableVertexAttribArray(0);
      glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
      glDeleteProgram(prog);
      glDeleteShader(fs);
      ++row;
    }
  }
  std::vector<unsigned char> pixels(static_cast<std::size_t>(kWidth) * rows * 4);
  glReadPixels(0, 0, kWidth, rows, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
  if (glGetError() != GL_NO_ERROR) {
    std::fprintf(stderr, "gles_probe: a GL error\n");
    return 1;
  }

  int wrong = 0, total = 0;
  row = 0;
  for (const char* precision : {"highp", "mediump"}) {
    for (const Probe& p : kProbes) {
      int row_wrong = 0;
      std::string detail;
      for (int i = 0; i < kWidth; ++i) {
        const float x = inputAt(i);
        const int got = pixels[(static_cast<std::size_t>(row) * kWidth + i) * 4];
        const int want = byteFor(p.cpu(x));
        ++total;
        if (got == want) continue;
        ++row_wrong;
        if (verbose || row_wrong <= 4) {
          char buf[96];
          std::snprintf(buf, sizeof buf, "  x=%+.2f: %+.4f (want %+.4f)", x, (got - 128) / 16.0,
                        (want - 128) / 16.0);
          detail += buf;
        }
      }
      wrong += row_wrong;
      std::printf("%-8s %-15s %s%s\n", precision, p.name,
                  row_wrong ? (std::to_string(row_wrong) + " wrong:").c_str() : "ok", detail.c_str());
      ++row;
    }
  }
  std::printf("gles_probe: %d wrong of %d values\n", wrong, total);
  return wrong ? 1 : 0;
}
