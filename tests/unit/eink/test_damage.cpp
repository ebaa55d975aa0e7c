// Damage rectangles: a world box through a view-projection matrix to pixels, checked against the
// camera's own projection of points sampled on the box (view::Camera::project, an independent path),
// plus growing, alignment and clipping.
#include <gtest/gtest.h>

#include <cmath>

#include "eink/eink.h"
#include "view/camera.h"

namespace folio::test {
namespace {

using Eigen::Vector3f;

bool contains(const Rect& outer, const Rect& inner) { return outer.intersected(inner) == inner; }

TEST(Damage, IdentityMatrixMapsNdcToPixels) {
  // With view_proj = I, world x, y are NDC: [-0.5, 0.5]^2 is the middle half of the display.
  const Rect r = eink::damageRect({-0.5f, -0.5f, 0.0f}, {0.5f, 0.5f, 0.0f}, Eigen::Matrix4f::Identity(), 100, 80,
                                  {0, 1});
  EXPECT_EQ(r, (Rect{25, 20, 50, 40}));
  // y up in NDC is y down in pixels: the top half of NDC is the top of the display.
  const Rect top = eink::damageRect({-1.0f, 0.0f, 0.0f}, {1.0f, 1.0f, 0.0f}, Eigen::Matrix4f::Identity(), 100, 80,
                                    {0, 1});
  EXPECT_EQ(top, (Rect{0, 0, 100, 40}));
}

TEST(Damage, MarginAlignmentAndClipping) {
  const Eigen::Matrix4f I = Eigen::Matrix4f::Identity();
  const Rect r = eink::damageRect({-0.5f, -0.5f, 0.0f}, {0.5f, 0.5f, 0.0f}, I, 100, 80, {3, 8});
  // 25..75 x 20..60, grown by 3: 22..78 x 17..63, aligned out to 8: 16..80 x 16..64.
  EXPECT_EQ(r, (Rect{16, 16, 64, 48}));
  EXPECT_EQ(r.x % 8, 0);
  EXPECT_EQ(r.right() % 8, 0);
  // Reaching past the display: clipped.
  const Rect past = eink::damageRect({0.8f, -2.0f, 0.0f}, {3.0f, -0.9f, 0.0f}, I, 100, 80, {2, 1});
  EXPECT_EQ(past, (Rect{88, 74, 12, 6}));
  EXPECT_TRUE(eink::damageRect({2.0f, 2.0f, 0.0f}, {3.0f, 3.0f, 0.0f}, I, 100, 80).empty()) << "off screen";
  EXPECT_TRUE(eink::damageRect({1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, I, 100, 80).empty()) << "empty box";
  // A point still covers a pixel (plus the margin).
  EXPECT_EQ(eink::damageRect({0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}, I, 100, 80, {1, 1}), (Rect{49, 39, 3, 3}));
}

TEST(Damage, Pieces) {
  EXPECT_EQ(eink::grown({5, 5, 2, 2}, 3), (Rect{2, 2, 8, 8}));
  EXPECT_TRUE(eink::grown({}, 3).empty());
  EXPECT_EQ(eink::alignedOut({-3, 9, 2, 7}, 8), (Rect{-8, 8, 8, 8}));
  EXPECT_EQ(eink::alignedOut({8, 8, 8, 8}, 8), (Rect{8, 8, 8, 8}));
  EXPECT_EQ(eink::clippedTo({-5, -5, 20, 20}, 10, 12), (Rect{0, 0, 10, 12}));
}

TEST(Damage, BoxBehindTheEyeIsTheWholeDisplay) {
  const view::Camera cam(Vector3f(0, 0, 1), Vector3f(0, 0, 0), Vector3f(0, 1, 0), 0.6f, 1.5f, 0.01f, 10.0f);
  const Rect r = eink::damageRect({-0.1f, -0.1f, 0.5f}, {0.1f, 0.1f, 2.0f}, cam.viewProjection(), 300, 200);
  EXPECT_EQ(r, (Rect{0, 0, 300, 200}));
}

// The book camera: the rectangle holds every projected sample of the box and is tight (its edges
// are within margin + 1 pixel of the samples' extremes), for boxes like a page mid-turn.
TEST(Damage, BookCameraRectHoldsTheProjectedBoxTightly) {
  const int w = 1404, h = 1872;
  for (const bool reading : {false, true}) {
    const view::Camera cam = reading ? view::Camera::readingForBook(0.15f, 0.2f, float(w) / h)
                                     : view::Camera::fitBook(0.15f, 0.2f, float(w) / h, view::Camera::kDefaultElevationDeg);
    const Vector3f boxes[][2] = {
        {{0.0f, 0.0f, 0.0f}, {0.15f, 0.01f, 0.2f}},     // right block
        {{-0.02f, 0.0f, 0.0f}, {0.09f, 0.11f, 0.2f}},   // a page standing up mid-turn
        {{-0.15f, 0.0f, 0.05f}, {-0.1f, 0.03f, 0.07f}}, // a small corner
    };
    for (const auto& box : boxes) {
      const int margin = 2;
      const Rect r = eink::damageRect(box[0], box[1], cam.viewProjection(), w, h, {margin, 1});
      float x0 = 1e9f, y0 = 1e9f, x1 = -1e9f, y1 = -1e9f;
      const int n = 10;
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j)
          for (int k = 0; k <= n; ++k) {
            const Vector3f t(float(i) / n, float(j) / n, float(k) / n);
            const Vector3f p = box[0] + (box[1] - box[0]).cwiseProduct(t);
            const Eigen::Vector2f s = cam.project(p);
            ASSERT_TRUE(std::isfinite(s.x()) && std::isfinite(s.y()));
            const float px = s.x() * w, py = s.y() * h;
            x0 = std::min(x0, px), x1 = std::max(x1, px), y0 = std::min(y0, py), y1 = std::max(y1, py);
            EXPECT_TRUE(contains(r, {int(std::floor(px)), int(std::floor(py)), 1, 1}))
                << "sample at " << px << "," << py << " outside " << r.x << "," << r.y << " " << r.w << "x" << r.h;
          }
      // Tight: the samples include the corners, so the extremes are the box's.
      const Rect expected = eink::clippedTo({int(std::floor(x0)) - margin, int(std::floor(y0)) - margin,
                                             int(std::ceil(x1)) - int(std::floor(x0)) + 2 * margin,
                                             int(std::ceil(y1)) - int(std::floor(y0)) + 2 * margin},
                                            w, h);
      EXPECT_LE(std::abs(r.x - expected.x), 1);
      EXPECT_LE(std::abs(r.y - expected.y), 1);
      EXPECT_LE(std::abs(r.right() - expected.right()), 1);
      EXPECT_LE(std::abs(r.bottom() - expected.bottom()), 1);
      EXPECT_LT(r.area(), static_cast<long long>(w) * h) << "not the conservative full screen";
    }
  }
}

}  // namespace
}  // namespace folio::test
