#include "view/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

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

// The two flat-book fits: fitBook at 60 degrees (the flat spread, folio's default camera before
// the sweep was fitted) and the reading camera.
Camera bothCameras(int which, float aspect) {
  return which == 0 ? Camera::fitBook(kHW, kH, aspect, Camera::kDefaultElevationDeg)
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

TEST(Camera, FlatSpreadConventions) {
  const Camera cam = Camera::fitBook(kHW, kH, 1872.0f / 1404.0f, Camera::kDefaultElevationDeg);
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

// The cameras folio shows (issue 11): the spread keeps everything a turn sweeps on screen, the
// page view lets it leave only over the binding. The sweep: a page rotating rigidly about the
// binding, a page width from it (the simulation's pages stay within 1 % of that).
Eigen::Vector3f sweep(int k, int n, float z, float reach = kHW) {
  const float th = std::numbers::pi_v<float> * float(k) / float(n);
  return Eigen::Vector3f(reach * std::cos(th), reach * std::sin(th), z);
}

TEST(Camera, DefaultViewIsThePageOnPortraitAndTheSpreadOnLandscape) {
  EXPECT_EQ(defaultView(1404.0f / 1872.0f), CameraView::Page);
  EXPECT_EQ(defaultView(1872.0f / 1404.0f), CameraView::Spread);
  EXPECT_EQ(defaultView(1.0f), CameraView::Spread);
  EXPECT_EQ(defaultView(std::nanf("")), CameraView::Spread);
  CameraView v = CameraView::Reading;
  EXPECT_TRUE(parseView("default", 0.75f, v));
  EXPECT_EQ(v, CameraView::Page);
  EXPECT_TRUE(parseView("default", 4.0f / 3.0f, v));
  EXPECT_EQ(v, CameraView::Spread);
  for (CameraView w : {CameraView::Spread, CameraView::Page, CameraView::Reading}) {
    EXPECT_TRUE(parseView(viewName(w), 0.75f, v));
    EXPECT_EQ(v, w);
  }
  EXPECT_FALSE(parseView("top", 1.0f, v));
  EXPECT_FALSE(parseView("", 1.0f, v));
  const Camera d = Camera::defaultForBook(kHW, kH, 0.75f), p = Camera::pageForBook(kHW, kH, 0.75f);
  EXPECT_EQ(d.eye(), p.eye());
}

TEST(Camera, SpreadCameraKeepsTheSweepOnScreen) {
  for (const AspectCase& a : kAspects) {
    SCOPED_TRACE(a.name);
    const Camera cam = Camera::spreadForBook(kHW, kH, a.aspect);
    float hi_y = 0.0f;
    for (float z : {0.0f, 0.25f * kH, 0.5f * kH, kH})
      for (int k = 0; k <= 64; ++k) {
        const Eigen::Vector2f s = cam.project(sweep(k, 64, z, 1.01f * kHW));
        EXPECT_GE(s.x(), 0.0f);
        EXPECT_LE(s.x(), 1.0f);
        EXPECT_GE(s.y(), 0.0f);
        EXPECT_LE(s.y(), 1.0f);
        hi_y = std::max(hi_y, s.y());
      }
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector2f s = cam.project(boxCorner(k));
      EXPECT_GE(s.minCoeff(), Camera::kSpreadMargin - 1e-4f);
      EXPECT_LE(s.maxCoeff(), 1.0f - Camera::kSpreadMargin + 1e-4f);
    }
    // Both pages, left block on the left, the binding in the middle.
    EXPECT_NEAR(cam.project({0.0f, 0.0f, 0.5f * kH}).x(), 0.5f, 1e-4f);
    EXPECT_LT(cam.project({-kHW, 0.0f, 0.5f * kH}).x(), 0.3f);
    EXPECT_GT(cam.project({kHW, 0.0f, 0.5f * kH}).x(), 0.7f);
  }
  // The flat spread's fit (folio's default before) loses a page standing up at the binding off
  // the top of a landscape screen: what this camera is for.
  const Camera flat = Camera::fitBook(kHW, kH, 1872.0f / 1404.0f, Camera::kDefaultElevationDeg);
  EXPECT_LT(flat.project(sweep(32, 64, 0.0f)).y(), 0.0f);
}

TEST(Camera, PageCameraShowsTheRectoWithTheBindingOnTheLeftEdge) {
  for (float aspect : {1404.0f / 1872.0f, 1264.0f / 1680.0f, 1072.0f / 1448.0f, 0.5f, 1.0f}) {
    SCOPED_TRACE(aspect);
    const Camera cam = Camera::pageForBook(kHW, kH, aspect);
    EXPECT_NEAR((cam.forward() + Eigen::Vector3f::UnitY()).norm(), 0.0f, 1e-6f);  // straight down
    EXPECT_NEAR((cam.right() - Eigen::Vector3f::UnitX()).norm(), 0.0f, 1e-6f);
    EXPECT_NEAR((cam.up() + Eigen::Vector3f::UnitZ()).norm(), 0.0f, 1e-6f);
    // The binding on the left edge, the left block off-screen, the recto as large as it can be:
    // it touches the margin at the right or at the top and bottom.
    for (float z : {0.0f, 0.5f * kH, kH}) {
      EXPECT_NEAR(cam.project({0.0f, 0.0f, z}).x(), 0.0f, 1e-5f);
      EXPECT_LT(cam.project({-0.01f, 0.0f, z}).x(), 0.0f);
    }
    const Eigen::Vector2f fore_top = cam.project({kHW, 0.0f, 0.0f});
    const Eigen::Vector2f fore_bottom = cam.project({kHW, 0.0f, kH});
    EXPECT_LE(fore_top.x(), 1.0f - Camera::kPageMargin + 1e-5f);
    EXPECT_GT(fore_top.y(), Camera::kPageMargin - 1e-5f);
    EXPECT_LT(fore_bottom.y(), 1.0f - Camera::kPageMargin + 1e-5f);
    // Most of the screen: at least 80 % of the limiting dimension at rest.
    EXPECT_GT(std::max(fore_top.x(), fore_bottom.y() - fore_top.y()), 0.8f);
  }
  // 1404x1872 and an A5 page (148 x 210 mm): the page's height limits it.
  const Camera a5 = Camera::pageForBook(0.148f, 0.210f, 1404.0f / 1872.0f);
  EXPECT_GT(a5.project({0.148f, 0.0f, 0.0f}).x(), 0.79f);
}

TEST(Camera, PageCameraLetsTheSweepLeaveOnlyOverTheBinding) {
  for (float aspect : {1404.0f / 1872.0f, 1072.0f / 1448.0f, 0.5f, 1.0f, 4.0f / 3.0f}) {
    SCOPED_TRACE(aspect);
    const Camera cam = Camera::pageForBook(kHW, kH, aspect);
    int left = 0;
    for (float z : {0.0f, 0.25f * kH, 0.5f * kH, kH})
      for (int k = 0; k <= 64; ++k) {
        const Eigen::Vector2f s = cam.project(sweep(k, 64, z, 1.01f * kHW));
        EXPECT_LE(s.x(), 1.0f);
        if (s.x() < 0.0f) {
          ++left;
          continue;  // over the binding's edge: anywhere
        }
        EXPECT_GE(s.y(), 0.0f) << k;
        EXPECT_LE(s.y(), 1.0f) << k;
      }
    EXPECT_GT(left, 0);  // it does leave (the turn carries it over the binding)
  }
}

// A right-to-left book: the mirrored camera shows the mirror image (screen x -> 1 - x) in its
// projection, its matrix and its rays, for every view; the page view's binding is then on the
// screen's right edge and the recto (the simulation's right page) left of it.
TEST(Camera, MirroredCameraShowsTheMirrorImage) {
  for (CameraView v : {CameraView::Spread, CameraView::Page, CameraView::Reading})
    for (float aspect : {1404.0f / 1872.0f, 1872.0f / 1404.0f}) {
      SCOPED_TRACE(std::string(viewName(v)) + " " + std::to_string(aspect));
      const Camera plain = Camera::forBook(v, kHW, kH, aspect);
      Camera mirror = plain;
      mirror.setMirrored(true);
      EXPECT_TRUE(mirror.mirrored());
      EXPECT_FALSE(plain.mirrored());
      EXPECT_EQ(mirror.kind(), plain.kind());
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3f p = boxCorner(k);
        const Eigen::Vector2f a = plain.project(p), b = mirror.project(p);
        EXPECT_NEAR(b.x(), 1.0f - a.x(), 1e-5f);
        EXPECT_NEAR(b.y(), a.y(), 1e-6f);
        const Eigen::Vector4f c = mirror.clip(p);  // what the renderer draws
        EXPECT_NEAR(0.5f * (c.x() / c.w() + 1.0f), b.x(), 1e-5f);
        EXPECT_NEAR(0.5f * (1.0f - c.y() / c.w()), b.y(), 1e-5f);
      }
      for (float sx : {0.0f, 0.2f, 0.5f, 0.9f})
        for (float sy : {0.1f, 0.6f}) {
          const Ray r = mirror.rayThrough(sx, sy), q = plain.rayThrough(1.0f - sx, sy);
          EXPECT_NEAR((r.dir - q.dir).norm(), 0.0f, 1e-6f);
          const Eigen::Vector2f back = mirror.project(r.origin + 0.5f * r.dir);
          EXPECT_NEAR(back.x(), sx, 2e-5f);
          EXPECT_NEAR(back.y(), sy, 2e-5f);
        }
      mirror.setMirrored(false);
      EXPECT_NEAR((mirror.viewProjection() - plain.viewProjection()).norm(), 0.0f, 1e-6f);
    }
  Camera page = Camera::pageForBook(kHW, kH, 1404.0f / 1872.0f);
  page.setMirrored(true);
  for (float z : {0.0f, 0.5f * kH, kH}) {
    EXPECT_NEAR(page.project({0.0f, 0.0f, z}).x(), 1.0f, 1e-5f);  // the binding: the right edge
    EXPECT_GT(page.project({-0.01f, 0.0f, z}).x(), 1.0f);          // the other block off-screen
    EXPECT_LT(page.project({kHW, 0.0f, z}).x(), 0.5f);              // the fore-edge on the left
  }
}

}  // namespace
}  // namespace folio::view
