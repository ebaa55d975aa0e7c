// Sizes of the renderer's textures for a display (renderer.h): page textures and the shadow map.
#include <algorithm>
#include <cmath>

#include "render/renderer.h"
#include "view/page_pixels.h"

namespace folio::render {
namespace {

int nearestPowerOfTwo(double v) {
  const int e = int(std::lround(std::log2(std::max(1.0, v))));
  return 1 << std::clamp(e, 0, 14);
}

// The power-of-two height for a page on screen, [256, 2048]. Powers of two for a driver without
// OES_texture_npot: ES 2.0 has mipmaps only for those.
int potHeight(const view::PagePixels& p) { return std::clamp(nearestPowerOfTwo(p.height), 256, 2048); }

}  // namespace

int pageTextureSize(int width, int height, double page_width, double page_height) {
  return potHeight(view::texturePageOnScreen(float(page_width), float(page_height), width, height));
}

TextureExtent pageTextureExtent(int width, int height, double page_width, double page_height, bool npot,
                                int side, int max_side, std::optional<view::CameraView> on_screen) {
  const float pw = float(page_width), ph = float(page_height);
  TextureExtent e;
  if (!npot) {
    const int h = side > 0 ? nearestPowerOfTwo(side)
                           : potHeight(view::texturePageOnScreen(pw, ph, width, height, on_screen));
    e.height = std::min(h, max_side);
    e.width = std::min(e.height, nearestPowerOfTwo(e.height * page_width / page_height));
    return e;
  }
  float w = 0.0f, h = 0.0f;
  if (side > 0) {
    h = float(side);
    w = h * pw / ph;
  } else {
    const view::PagePixels p = view::texturePageOnScreen(pw, ph, width, height, on_screen);
    w = p.width;
    h = p.height;
  }
  e.width = std::clamp(int(std::ceil(w)), 16, max_side);
  e.height = std::clamp(int(std::ceil(h)), 16, max_side);
  return e;
}

TextureExtent fitTextureBudget(TextureExtent e, int slots, int texel_bytes, long long budget, bool npot) {
  auto bytes = [&](const TextureExtent& x) { return slots * mippedTextureBytes(x.width, x.height, texel_bytes); };
  if (budget <= 0 || bytes(e) <= budget) return e;
  if (!npot) {  // halve the longer side: ES 2.0 mipmaps need powers of two
    while (bytes(e) > budget && std::max(e.width, e.height) > 16) (e.width >= e.height ? e.width : e.height) /= 2;
    return e;
  }
  // Bytes go as the area: scale both sides by the root of the ratio, then trim the rounding.
  const double s = std::sqrt(double(budget) / double(bytes(e)));
  const double aspect = double(e.width) / double(e.height);
  int h = std::max(16, int(std::floor(e.height * s)));
  for (;; --h) {
    const TextureExtent x{std::max(16, int(std::lround(h * aspect))), h};
    if (bytes(x) <= budget || h <= 16) return x;
  }
}

int pageImageTexelBytes(const std::vector<PageSource>& pages) {
  int gray = 0;
  for (const PageSource& p : pages) {
    if (p.path.empty() || p.failed) continue;
    if (p.channels != 1) return 3;  // colour, or not known
    ++gray;
  }
  return gray > 0 ? 1 : 3;
}

int shadowMapSize(int width, int height) {
  int s = 256;
  while (s < std::max(width, height) && s < 1024) s *= 2;
  return s;
}

}  // namespace folio::render
