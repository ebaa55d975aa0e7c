#include "view/page_pixels.h"

#include <algorithm>

namespace folio::view {

PagePixels pageOnScreen(const Camera& cam, float hw, float h, int screen_w, int screen_h) {
  const Eigen::Vector2f px{float(screen_w), float(screen_h)};
  auto span = [&](const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
    return (cam.project(b) - cam.project(a)).cwiseProduct(px).norm();
  };
  PagePixels out;
  out.width = span({0.0f, 0.0f, 0.5f * h}, {hw, 0.0f, 0.5f * h});
  out.height = span({0.5f * hw, 0.0f, 0.0f}, {0.5f * hw, 0.0f, h});
  return out;
}

PagePixels pageOnScreen(CameraView view, float hw, float h, int screen_w, int screen_h) {
  const float aspect = float(screen_w) / float(screen_h > 0 ? screen_h : 1);
  return pageOnScreen(Camera::forBook(view, hw, h, aspect), hw, h, screen_w, screen_h);
}

PagePixels texturePageOnScreen(float hw, float h, int screen_w, int screen_h,
                               std::optional<CameraView> on_screen) {
  PagePixels out;
  auto widen = [&](CameraView v) {
    const PagePixels p = pageOnScreen(v, hw, h, screen_w, screen_h);
    out.width = std::max(out.width, p.width);
    out.height = std::max(out.height, p.height);
  };
  for (const CameraView v : kTextureViews) widen(v);
  if (on_screen) widen(*on_screen);
  return out;
}

}  // namespace folio::view
