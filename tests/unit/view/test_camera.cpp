#include "view/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace folio::view {
namespace {

constexpr float kHW = 0.15f;  // page width W = book half width
constexpr float kH = 0.22f;   // page height

struct AspectCase {
  const char* name;
  float aspect;
};

const AspectCase kAspects[] = {
    {"4:3", 4.0f / 3.0f}, {"3:4", 3.0f / 4.0f}, {"16:9", 16.0f / 9.0f},
    {"1872x1404", 1872.0f / 1404.0f}, {"1:1", 1.0f}};

Eigen::Vector3f boxCorner(int k) {
  return Eigen::Vector3f((k & 1) ? kHW : -kHW, (k & 2) ? 0.1f * kHW : 0.0f, (k & 4) ? kH : 0.0f);
}

Camera bothCameras(int which, float aspect) {
  return which == 0 ? Camera::defaultForBook(kHW, kH, aspect)
                    : Camera::readingForBook(kHW, kH, aspect);
}

TEST(Camera, RayThroughProjectRoundTrip) {
  for (const AspectCase& a : kAspects) {
    for (int which = 0; which < 2; ++which) {
      const Camera cam = bothCameras(which, a.aspect);
      for (float sx : {0.0f, 0.1f, 0.37f, 0.5f, 0.9f, 1.0f, -0.3f, 1.4f}) {
        for (float sy : {0.0f, 0.2f, 0.5f, 0.77f, 1.0f, -0.2f, 1.3f}) {
          const Ray r = cam.rayThrough(sx, sy);
          EXPECT_NEAR(r.dir.norm(), 1.0f, 1e-6f);
          EXPECT_EQ(r.origin, cam.eye());
          for (float t : {0.05f, 0.5f, 3.0f}) {
            const Eigen::Vector2f s = cam.project(r.origin + t * r.dir);
            EXPECT_NEAR(s.x(), sx, 2e-5f) << a.name << " t=" << t;
            EXPECT_NEAR(s.y(), sy, 2e-5f) << a.name << " t=" << t;
          }
        }
      }
    }
  }
}

TEST(Camera, ProjectMatchesViewProjectionMatrix) {
  for (const AspectCase& a : kAspects) {
    for (int which = 0; which < 2; ++which) {
      const Camera cam = bothCameras(which, a.aspect);
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3f p = boxCorner(k);
        const Eigen::Vector4f c = cam.clip(p);
        EXPECT_GT(c.w(), 0.0f);
        EXPECT_NEAR(c.w(), cam.depth(p), 1e-5f);
        const Eigen::Vector2f s = cam.project(p);
        EXPECT_NEAR(0.5f * (c.x() / c.w() + 1.0f), s.x(), 1e-5f);
        EXPECT_NEAR(0.5f * (1.0f - c.y() / c.w()), s.y(), 1e-5f);
        // Inside the depth range: GL clip z in [-1, 1].
        EXPECT_GT(c.z() / c.w(), -1.0f);
        EXPECT_LT(c.z() / c.w(), 1.0f);
      }
      const Eigen::Vector4f cn = cam.clip(cam.eye() + cam.zNear() * cam.forward());
      EXPECT_NEAR(cn.z() / cn.w(), -1.0f, 1e-4f);
      const Eigen::Vector4f cf = cam.clip(cam.eye() + cam.zFar() * cam.forward());
      EXPECT_NEAR(cf.z() / cf.w(), 1.0f, 1e-4f);
    }
  }
}

TEST(Camera, BookFitsScreenWithMargin) {
  const float m = Camera::kScreenMargin;
  for (const AspectCase& a : kAspects) {
    for (int which = 0; which < 2; ++which) {
      const Camera cam = bothCameras(which, a.aspect);
      float lo_x = 1.0f, hi_x = 0.0f, lo_y = 1.0f, hi_y = 0.0f;
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector2f s = cam.project(boxCorner(k));
        lo_x = std::min(lo_x, s.x());
        hi_x = std::max(hi_x, s.x());
        lo_y = std::min(lo_y, s.y());
        hi_y = std::max(hi_y, s.y());
      }
      SCOPED_TRACE(std::string(a.name) + (which == 0 ? " default" : " reading"));
      const float tol = 1e-4f;
      EXPECT_GE(lo_x, m - tol);
      EXPECT_LE(hi_x, 1.0f - m + tol);
      EXPECT_GE(lo_y, m - tol);
      EXPECT_LE(hi_y, 1.0f - m + tol);
      // Tight: the limiting side touches the margin (the book is as large as it can be).
      const float slack = std::min({lo_x - m, 1.0f - m - hi_x, lo_y - m, 1.0f - m - hi_y});
      EXPECT_LT(slack, 1e-3f);
    }
  }
}

TEST(Camera, DefaultConventions) {
  const Camera cam = Camera::defaultForBook(kHW, kH, 1872.0f / 1404.0f);
  // Elevation 60 deg above the table from the +Z side, looking at the book center.
  const Eigen::Vector3f center(0.0f, 0.0f, 0.5f * kH);
  const Eigen::Vector3f to_eye = (cam.eye() - center).normalized();
  const float el = std::asin(to_eye.y()) * 180.0f / std::numbers::pi_v<float>;
  EXPECT_NEAR(el, 60.0f, 1e-3f);
  EXPECT_NEAR(to_eye.x(), 0.0f, 1e-6f);
  EXPECT_GT(to_eye.z(), 0.0f);  // reader side
  EXPECT_NEAR(cam.forward().dot(-to_eye), 1.0f, 1e-6f);
  EXPECT_NEAR(cam.fovY() * 180.0f / std::numbers::pi_v<float>, 35.0f, 1e-4f);
  const Eigen::Vector2f sc = cam.project(center);
  EXPECT_NEAR(sc.x(), 0.5f, 1e-5f);
  EXPECT_NEAR(sc.y(), 0.5f, 1e-5f);
  // Orthonormal, right-handed GL frame.
  EXPECT_NEAR(cam.right().dot(cam.up()), 0.0f, 1e-6f);
  EXPECT_NEAR(cam.right().dot(cam.forward()), 0.0f, 1e-6f);
  EXPECT_NEAR((cam.right().cross(cam.up()) + cam.forward()).norm(), 0.0f, 1e-6f);
  EXPECT_NEAR((cam.right() - Eigen::Vector3f::UnitX()).norm(), 0.0f, 1e-6f);
}

TEST(Camera, LeftBlockOnTheLeftAndTopEdgeUp) {
  for (const AspectCase& a : kAspects) {
    for (int which = 0; which < 2; ++which) {
      const Camera cam = bothCameras(which, a.aspect);
      const Eigen::Vector2f left = cam.project(Eigen::Vector3f(-0.5f * kHW, 0.0f, 0.5f * kH));
      const Eigen::Vector2f right = cam.project(Eigen::Vector3f(0.5f * kHW, 0.0f, 0.5f * kH));
      EXPECT_LT(left.x(), 0.5f);
      EXPECT_GT(right.x(), 0.5f);
      EXPECT_LT(left.x(), right.x());
      // The Z = 0 edge is nearer the top of the screen (smaller sy) than the Z = H edge.
      for (float x : {-kHW, 0.0f, kHW}) {
        const Eigen::Vector2f z0 = cam.project(Eigen::Vector3f(x, 0.0f, 0.0f));
        const Eigen::Vector2f zh = cam.project(Eigen::Vector3f(x, 0.0f, kH));
        EXPECT_LT(z0.y(), zh.y());
      }
      // Raising a point moves it up on screen.
      const Eigen::Vector2f low = cam.project(Eigen::Vector3f(0.05f, 0.0f, 0.1f));
      const Eigen::Vector2f high = cam.project(Eigen::Vector3f(0.05f, 0.05f, 0.1f));
      EXPECT_LT(high.y(), low.y() + 1e-6f);
    }
  }
}

TEST(Camera, ReadingCameraLooksStraightDown) {
  const Camera cam = Camera::readingForBook(kHW, kH, 1872.0f / 1404.0f);
  EXPECT_NEAR((cam.forward() + Eigen::Vector3f::UnitY()).norm(), 0.0f, 1e-6f);
  EXPECT_NEAR((cam.up() + Eigen::Vector3f::UnitZ()).norm(), 0.0f, 1e-6f);
  EXPECT_NEAR((cam.right() - Eigen::Vector3f::UnitX()).norm(), 0.0f, 1e-6f);
  EXPECT_NEAR(cam.eye().x(), 0.0f, 1e-6f);
  EXPECT_NEAR(cam.eye().z(), 0.5f * kH, 1e-6f);
  EXPECT_GT(cam.eye().y(), 0.1f * kHW);
}

TEST(Camera, ClipWPositiveInFrontNegativeBehind) {
  const Camera cam = Camera::defaultForBook(kHW, kH, 4.0f / 3.0f);
  const Eigen::Vector3f front = cam.eye() + 0.3f * cam.forward() + 0.05f * cam.right();
  const Eigen::Vector3f behind = cam.eye() - 0.3f * cam.forward();
  EXPECT_GT(cam.clip(front).w(), 0.0f);
  EXPECT_LT(cam.clip(behind).w(), 0.0f);
  EXPECT_TRUE(std::isnan(cam.project(behind).x()));
  EXPECT_TRUE(cam.project(front).allFinite());
}

TEST(Camera, SetAspectKeepsPoseAndRefits) {
  Camera cam = Camera::defaultForBook(kHW, kH, 4.0f / 3.0f);
  const Eigen::Vector3f eye = cam.eye();
  cam.setAspect(16.0f / 9.0f);
  EXPECT_EQ(cam.eye(), eye);
  EXPECT_NEAR(cam.aspect(), 16.0f / 9.0f, 1e-7f);
  const Eigen::Vector2f s = cam.project(cam.rayThrough(0.2f, 0.7f).origin +
                                        cam.rayThrough(0.2f, 0.7f).dir);
  EXPECT_NEAR(s.x(), 0.2f, 1e-5f);
  EXPECT_NEAR(s.y(), 0.7f, 1e-5f);
}

TEST(Camera, DegenerateArgumentsAreRepaired) {
  const float nan = std::nanf("");
  const Camera c1(Eigen::Vector3f(0, 1, 0), Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(0, 1, 0),
                  nan, -1.0f, 0.0f, -5.0f);
  EXPECT_TRUE(c1.viewProjection().allFinite());
  EXPECT_TRUE(c1.rayThrough(0.3f, 0.6f).dir.allFinite());
  const Camera c2(Eigen::Vector3f(1, 1, 1), Eigen::Vector3f(1, 1, 1), Eigen::Vector3f::Zero(),
                  0.5f, 1.0f, 0.1f, 10.0f);
  EXPECT_TRUE(c2.viewProjection().allFinite());
  const Camera c3 = Camera::defaultForBook(nan, -1.0f, 0.0f);
  EXPECT_TRUE(c3.viewProjection().allFinite());
  // Huge screen coordinates still give a unit direction.
  const Ray r = c3.rayThrough(1e30f, -1e30f);
  EXPECT_TRUE(r.dir.allFinite());
  EXPECT_NEAR(r.dir.norm(), 1.0f, 1e-5f);
}

}  // namespace
}  // namespace folio::view
