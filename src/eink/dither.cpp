// Ordered dithering with an 8x8 Bayer matrix, to 2 or 16 gray levels. The GLSL snippet and the CPU
// reference compute the same thing: k = floor(gray * n + t) with n = levels - 1 and the threshold
// t = (byte - 0.5) / 255, byte = 4 i + 2 read from an 8-bit texture. The half-byte offset keeps
// gray * n + t away from integers for every 8-bit gray (b n + byte - 0.5 is never a multiple of 255),
// so float rounding on the GPU and the CPU cannot pick different levels.
#include <algorithm>
#include <cmath>

#include "eink/eink.h"

namespace folio::eink {
namespace {

// The Bayer matrix by doubling: M(2n) = [[4M, 4M + 2], [4M + 3, 4M + 1]], from M(1) = [0].
std::array<std::uint8_t, 64> makeBayer() {
  std::array<std::uint8_t, 64> m{};
  int size = 1;
  while (size < 8) {
    std::array<std::uint8_t, 64> next{};
    const int quadrant_offset[2][2] = {{0, 2}, {3, 1}};
    for (int qy = 0; qy < 2; ++qy)
      for (int qx = 0; qx < 2; ++qx)
        for (int y = 0; y < size; ++y)
          for (int x = 0; x < size; ++x)
            next[(qy * size + y) * 8 + qx * size + x] =
                static_cast<std::uint8_t>(4 * m[y * 8 + x] + quadrant_offset[qy][qx]);
    m = next;
    size *= 2;
  }
  return m;
}

std::array<std::uint8_t, 64> makeThresholds() {
  std::array<std::uint8_t, 64> t{};
  const auto& b = bayer8x8();
  for (int i = 0; i < 64; ++i) t[i] = static_cast<std::uint8_t>(4 * b[i] + 2);
  return t;
}

}  // namespace

const std::array<std::uint8_t, 64>& bayer8x8() {
  static const std::array<std::uint8_t, 64> m = makeBayer();
  return m;
}

const std::array<std::uint8_t, 64>& ditherThresholdTexture() {
  static const std::array<std::uint8_t, 64> t = makeThresholds();
  return t;
}

std::uint8_t ditherPixel(float gray, int x, int y, Levels levels) {
  const float n = static_cast<float>(static_cast<int>(levels) - 1);
  const float g = std::isnan(gray) ? 0.0f : std::clamp(gray, 0.0f, 1.0f);
  const int tx = ((x % 8) + 8) % 8, ty = ((y % 8) + 8) % 8;
  const float t = (static_cast<float>(ditherThresholdTexture()[ty * 8 + tx]) - 0.5f) / 255.0f;
  const float k = std::clamp(std::floor(g * n + t), 0.0f, n);
  return static_cast<std::uint8_t>(std::lround(k * 255.0f / n));
}

void ditherImage(const std::uint8_t* in, int width, int height, int stride, Levels levels,
                 std::uint8_t* out, int out_stride) {
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      out[y * out_stride + x] =
          ditherPixel(static_cast<float>(in[y * stride + x]) / 255.0f, x, y, levels);
}

const char* ditherGlsl() {
  // highp where there is one: in fp16 (mediump on Mali, and in Mesa) gray * 15 is off by up to 0.004,
  // which moves a few pixels of a tile across a threshold. Callers pass a highp gray to match the CPU
  // reference exactly; a mediump gray gives the same pattern but for such ties.
  // floor() is exact in every GLSL ES precision (the result is an integer of the operand's type).
  // Under qemu-arm llvmpipe once returned floor(x) == x: that was the JIT's view of the emulated
  // CPU, not the shader (docs/armhf-llvmpipe.md; the test run's workaround is in
  // toolchains/qemu-arm-root.cmake), so the snippet uses floor() itself, as its CPU reference does.
  return R"glsl(
#ifdef GL_FRAGMENT_PRECISION_HIGH
#define FOLIO_DITHER_P highp
#else
#define FOLIO_DITHER_P mediump
#endif
uniform FOLIO_DITHER_P sampler2D u_folio_dither;
uniform FOLIO_DITHER_P float u_folio_levels;
float folio_luma(vec3 srgb) { return dot(srgb, vec3(0.2126, 0.7152, 0.0722)); }
float folio_dither(FOLIO_DITHER_P float gray, FOLIO_DITHER_P vec2 pixel) {
  FOLIO_DITHER_P float n = u_folio_levels - 1.0;
  FOLIO_DITHER_P float t = texture2D(u_folio_dither, pixel * 0.125).r - 0.5 / 255.0;
  FOLIO_DITHER_P float x = clamp(gray, 0.0, 1.0) * n + t;
  return clamp(floor(x), 0.0, n) / n;
}
)glsl";
}

}  // namespace folio::eink
