// Damage rectangles: a world box through the camera to a pixel rectangle, grown, aligned, clipped.
#include <algorithm>
#include <cmath>

#include "eink/eink.h"

namespace folio::eink {
namespace {

int floorDiv(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }
int ceilDiv(int a, int b) { return -floorDiv(-a, b); }

}  // namespace

Rect grown(const Rect& r, int margin) {
  if (r.empty()) return {};
  return {r.x - margin, r.y - margin, r.w + 2 * margin, r.h + 2 * margin};
}

Rect alignedOut(const Rect& r, int align) {
  if (r.empty() || align <= 1) return r;
  const int x0 = floorDiv(r.x, align) * align, y0 = floorDiv(r.y, align) * align;
  const int x1 = ceilDiv(r.right(), align) * align, y1 = ceilDiv(r.bottom(), align) * align;
  return {x0, y0, x1 - x0, y1 - y0};
}

Rect clippedTo(const Rect& r, int width, int height) { return r.intersected({0, 0, width, height}); }

Rect damageRect(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, const Eigen::Matrix4f& view_proj,
                int width, int height, const DamageOptions& options) {
  if (width <= 0 || height <= 0) return {};
  if (!(lo.array() <= hi.array()).all()) return {};  // empty box (NaN included)
  const Rect screen{0, 0, width, height};
  float x_min = INFINITY, y_min = INFINITY, x_max = -INFINITY, y_max = -INFINITY;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector4f p((corner & 1) ? hi.x() : lo.x(), (corner & 2) ? hi.y() : lo.y(),
                            (corner & 4) ? hi.z() : lo.z(), 1.0f);
    const Eigen::Vector4f c = view_proj * p;
    // Behind (or at) the eye the perspective divide flips: take the whole display.
    if (!(c.w() > 1e-6f) || !c.allFinite()) return clippedTo(screen, width, height);
    const float sx = (c.x() / c.w() + 1.0f) * 0.5f * static_cast<float>(width);
    const float sy = (1.0f - c.y() / c.w()) * 0.5f * static_cast<float>(height);
    x_min = std::min(x_min, sx), x_max = std::max(x_max, sx);
    y_min = std::min(y_min, sy), y_max = std::max(y_max, sy);
  }
  // Clamp in float before converting (a corner near the eye projects far outside).
  const float fw = static_cast<float>(width), fh = static_cast<float>(height);
  x_min = std::clamp(x_min, -fw, 2.0f * fw), x_max = std::clamp(x_max, -fw, 2.0f * fw);
  y_min = std::clamp(y_min, -fh, 2.0f * fh), y_max = std::clamp(y_max, -fh, 2.0f * fh);
  const int x0 = static_cast<int>(std::floor(x_min)), y0 = static_cast<int>(std::floor(y_min));
  const int x1 = std::max(static_cast<int>(std::ceil(x_max)), x0 + 1);  // a point still covers a pixel
  const int y1 = std::max(static_cast<int>(std::ceil(y_max)), y0 + 1);
  const Rect r{x0, y0, x1 - x0, y1 - y0};
  return clippedTo(alignedOut(grown(r, std::max(options.margin, 0)), options.align), width, height);
}

}  // namespace folio::eink
