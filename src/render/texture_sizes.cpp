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

}  // namespace

int pageTextureSize(int width, int height, double page_width, double page_height) {
  // The spread's and the reading camera's page (view::kTextureViews). Not the page view's
  // (larger: 1589 px tall for an A5 page on 1404x1872): sized for it, these would be 2048, four
  // times the memory, and the page view magnifies the page at rest.
  const view::PagePixels p = view::texturePageOnScreen(float(page_width), float(page_height), width, height);
  return std::clamp(nearestPowerOfTwo(p.height), 256, 2048);
}

TextureExtent pageTextureExtent(int width, int height, double page_width, double page_height, bool npot,
                                int side, int max_side) {
  const float pw = float(page_width), ph = float(page_height);
  TextureExtent e;
  if (!npot) {
    const int h = side > 0 ? nearestPowerOfTwo(side) : pageTextureSize(width, height, page_width, page_height);
    e.height = std::min(h, max_side);
    e.width = std::min(e.height, nearestPowerOfTwo(e.height * page_width / page_height));
    return e;
  }
  float w = 0.0f, h = 0.0f;
  if (side > 0) {
    h = float(side);
    w = h * pw / ph;
  } else {
    const view::PagePixels p = view::texturePageOnScreen(pw, ph, width, height);
    w = p.width;
    h = p.height;
  }
  e.width = std::clamp(int(std::ceil(w)), 16, max_side);
  e.height = std::clamp(int(std::ceil(h)), 16, max_side);
  return e;
}

int shadowMapSize(int width, int height) {
  int s = 256;
  while (s < std::max(width, height) && s < 1024) s *= 2;
  return s;
}

}  // namespace folio::render
