#include "input/grab.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "view/camera.h"

namespace folio::input {
namespace {

using view::Camera;
using view::Ray;

constexpr float kW = 0.148f;
constexpr float kH = 0.210f;

BookFootprint book() {
  BookFootprint b;
  b.page_width = kW;
  b.page_height = kH;
  b.left_top_y = 0.012f;
  b.right_top_y = 0.018f;
  return b;
}

Camera cam() { return Camera::fitBook(kW, kH, 1872.0f / 1404.0f, Camera::kDefaultElevationDeg); }

Ray rayTo(const Camera& c, const Eigen::Vector3f& p) {
  const Eigen::Vector2f s = c.project(p);
  return c.rayThrough(s.x(), s.y());
}

// Flat active page lying on the right block: node (i, j) at x = i W / nx, z = j H / ny.
std::vector<Eigen::Vector3f> flatPage(int nx, int ny, float y) {
  std::vector<Eigen::Vector3f> nodes((nx + 1) * (ny + 1));
  for (int i = 0; i <= nx; ++i)
    for (int j = 0; j <= ny; ++j)
      nodes[i * (ny + 1) + j] = Eigen::Vector3f(kW * i / nx, y, kH * j / ny);
  return nodes;
}

TEST(PickBlock, LeftRightNone) {
  const BookFootprint b = book();
  for (int which = 0; which < 2; ++which) {
    const Camera c = which == 0 ? cam() : Camera::readingForBook(kW, kH, 0.75f);
    for (float fx : {0.05f, 0.3f, 0.5f, 0.7f, 0.95f}) {
      for (float fz : {0.05f, 0.5f, 0.95f}) {
        EXPECT_EQ(pickBlock(rayTo(c, Eigen::Vector3f(-fx * kW, b.left_top_y, fz * kH)), b),
                  BlockSide::Left);
        EXPECT_EQ(pickBlock(rayTo(c, Eigen::Vector3f(fx * kW, b.right_top_y, fz * kH)), b),
                  BlockSide::Right);
      }
    }
    // Beyond the fore-edges, beyond the head and tail.
    EXPECT_EQ(pickBlock(rayTo(c, Eigen::Vector3f(-1.1f * kW, 0.0f, 0.5f * kH)), b),
              BlockSide::None);
    EXPECT_EQ(pickBlock(rayTo(c, Eigen::Vector3f(1.1f * kW, 0.0f, 0.5f * kH)), b),
              BlockSide::None);
    EXPECT_EQ(pickBlock(rayTo(c, Eigen::Vector3f(0.5f * kW, 0.0f, 1.15f * kH)), b),
              BlockSide::None);
    EXPECT_EQ(pickBlock(rayTo(c, Eigen::Vector3f(-0.5f * kW, 0.0f, -0.15f * kH)), b),
              BlockSide::None);
    // Screen corners miss the book.
    EXPECT_EQ(pickBlock(c.rayThrough(0.0f, 0.0f), b), BlockSide::None);
    EXPECT_EQ(pickBlock(c.rayThrough(1.0f, 1.0f), b), BlockSide::None);
  }
}

TEST(PickBlock, AFingerJustOffTheCornerTakesThatBlock) {
  // The benchmark's back-turn lands 6 mm (of paper) outside the far left corner: a fingertip
  // there covers the corner. Within the reach the block is taken, beyond it (and without a
  // reach) nothing is.
  const BookFootprint b = book();
  const Camera c = cam();
  const float out = 0.6f * kFingerReach;
  EXPECT_EQ(pickBlock(rayTo(c, Eigen::Vector3f(-kW - out, b.left_top_y, 0.0f)), b, kFingerReach),
            BlockSide::Left);
  EXPECT_EQ(pickBlock(rayTo(c, Eigen::Vector3f(kW + out, b.right_top_y, kH + out)), b,
                      kFingerReach),
            BlockSide::Right);
  EXPECT_EQ(pickBlock(rayTo(c, Eigen::Vector3f(-0.5f * kW, b.left_top_y, -out)), b, kFingerReach),
            BlockSide::Left);
  EXPECT_EQ(pickBlock(rayTo(c, Eigen::Vector3f(-kW - out, b.left_top_y, 0.0f)), b),
            BlockSide::None);
  const float far = 1.5f * kFingerReach;
  EXPECT_EQ(pickBlock(rayTo(c, Eigen::Vector3f(-kW - far, b.left_top_y, 0.5f * kH)), b,
                      kFingerReach),
            BlockSide::None);
  EXPECT_EQ(pickBlock(rayTo(c, Eigen::Vector3f(0.5f * kW, b.right_top_y, kH + far)), b,
                      kFingerReach),
            BlockSide::None);
}

TEST(PickBlock, RayAwayOrDegenerate) {
  const BookFootprint b = book();
  Ray up;
  up.origin = Eigen::Vector3f(0.05f, 0.5f, 0.1f);
  up.dir = Eigen::Vector3f(0, 1, 0);  // looking away from the book
  EXPECT_EQ(pickBlock(up, b), BlockSide::None);
  Ray flat;
  flat.origin = Eigen::Vector3f(0.05f, 0.5f, 0.1f);
  flat.dir = Eigen::Vector3f(1, 0, 0);  // parallel to the top planes
  EXPECT_EQ(pickBlock(flat, b), BlockSide::None);
  Ray nan_ray;
  nan_ray.origin = Eigen::Vector3f(std::nanf(""), 0.5f, 0.1f);
  nan_ray.dir = Eigen::Vector3f(0, -1, 0);
  EXPECT_EQ(pickBlock(nan_ray, b), BlockSide::None);
  // Straight down onto the binding line: the higher (right) block's plane is hit first.
  Ray down;
  down.origin = Eigen::Vector3f(0.0f, 0.5f, 0.1f);
  down.dir = Eigen::Vector3f(0, -1, 0);
  EXPECT_EQ(pickBlock(down, b), BlockSide::Right);
}

TEST(PickPageNode, RayThroughNodeProjection) {
  const int nx = 12, ny = 16;
  const std::vector<Eigen::Vector3f> nodes = flatPage(nx, ny, 0.02f);
  const Camera c = cam();
  for (int i = 1; i < nx; ++i) {
    for (int j = 1; j < ny; ++j) {
      const int k = i * (ny + 1) + j;
      EXPECT_EQ(pickPageNode(rayTo(c, nodes[k]), nodes.data(), nx, ny), k) << i << "," << j;
    }
  }
}

TEST(PickPageNode, BorderNodesMoveOneRowIn) {
  const int nx = 6, ny = 8;
  const std::vector<Eigen::Vector3f> nodes = flatPage(nx, ny, 0.02f);
  const Camera c = cam();
  auto idx = [&](int i, int j) { return i * (ny + 1) + j; };
  for (int i = 0; i <= nx; ++i) {
    for (int j = 0; j <= ny; ++j) {
      const int got = pickPageNode(rayTo(c, nodes[idx(i, j)]), nodes.data(), nx, ny);
      const int ei = std::clamp(i, 1, nx - 1), ej = std::clamp(j, 1, ny - 1);
      EXPECT_EQ(got, idx(ei, ej)) << i << "," << j;
    }
  }
  // Far outside the page, beyond the fore-edge / head corner: the nearest interior corner node.
  EXPECT_EQ(pickPageNode(rayTo(c, Eigen::Vector3f(3 * kW, 0.02f, -kH)), nodes.data(), nx, ny),
            idx(nx - 1, 1));
  EXPECT_EQ(pickPageNode(rayTo(c, Eigen::Vector3f(-kW, 0.02f, 2 * kH)), nodes.data(), nx, ny),
            idx(1, ny - 1));
}

TEST(PickPageNode, CurledPageAndInvalidInput) {
  // A page lifted into a half cylinder: the ray through a raised node picks that node, not the
  // node lying under it on the same screen line.
  const int nx = 10, ny = 10;
  std::vector<Eigen::Vector3f> nodes((nx + 1) * (ny + 1));
  for (int i = 0; i <= nx; ++i) {
    const float a = 3.14159265f * i / nx;
    for (int j = 0; j <= ny; ++j)
      nodes[i * (ny + 1) + j] = Eigen::Vector3f(0.5f * kW * (1 - std::cos(a)) / 2,
                                                0.02f + 0.3f * kW * std::sin(a), kH * j / ny);
  }
  const Camera c = cam();
  const int k = 5 * (ny + 1) + 4;
  EXPECT_EQ(pickPageNode(rayTo(c, nodes[k]), nodes.data(), nx, ny), k);

  EXPECT_EQ(pickPageNode(c.rayThrough(0.5f, 0.5f), nullptr, nx, ny), -1);
  EXPECT_EQ(pickPageNode(c.rayThrough(0.5f, 0.5f), nodes.data(), 1, ny), -1);
  EXPECT_EQ(pickPageNode(c.rayThrough(0.5f, 0.5f), nodes.data(), nx, 1), -1);
  Ray bad = c.rayThrough(0.5f, 0.5f);
  bad.dir.x() = std::numeric_limits<float>::infinity();
  EXPECT_EQ(pickPageNode(bad, nodes.data(), nx, ny), -1);
  // A NaN node is skipped.
  std::vector<Eigen::Vector3f> with_nan = nodes;
  with_nan[k] = Eigen::Vector3f::Constant(std::nanf(""));
  const int got = pickPageNode(rayTo(c, nodes[k]), with_nan.data(), nx, ny);
  EXPECT_NE(got, k);
  EXPECT_GE(got, 0);
}

// The material point (u, v) in [0, 1]^2 that a PagePoint holds on an nx x ny grid.
Eigen::Vector2f materialPoint(const PagePoint& p, int nx, int ny) {
  return {(p.node / (ny + 1) + p.a) / nx, (p.node % (ny + 1) + p.b) / ny};
}

TEST(PickPagePoint, HoldsThePointUnderTheRayOnEveryGrid) {
  // The same touches on the 11x8, 16x12 and 22x16 grids of one flat page hold the same point of
  // the paper: where the ray meets it, or, near the border, the margin's edge (a default cell in:
  // 1/11 of the width, 1/8 of the height). pickPageNode's node differs between the grids.
  const Camera c = cam();
  const float touches[][2] = {{0.5f, 0.5f},   {0.37f, 0.61f}, {0.93f, 0.55f}, {0.99f, 0.97f},
                              {0.02f, 0.04f}, {0.6f, 0.1f},   {0.8f, 0.9f}};
  const int grids[][2] = {{11, 8}, {16, 12}, {22, 16}};
  for (const auto& t : touches) {
    const Eigen::Vector2f expect(std::clamp(t[0], kHeldMarginAcross, 1 - kHeldMarginAcross),
                                 std::clamp(t[1], kHeldMarginAlong, 1 - kHeldMarginAlong));
    for (const auto& g : grids) {
      const int nx = g[0], ny = g[1];
      const std::vector<Eigen::Vector3f> nodes = flatPage(nx, ny, 0.02f);
      const PagePoint p = pickPagePoint(rayTo(c, {t[0] * kW, 0.02f, t[1] * kH}), nodes.data(), nx, ny);
      ASSERT_GE(p.node, 0);
      const int i = p.node / (ny + 1), j = p.node % (ny + 1);
      EXPECT_TRUE(i >= 1 && i + 1 <= nx - 1 && j >= 1 && j + 1 <= ny - 1) << "not an interior cell";
      EXPECT_TRUE(p.a >= 0 && p.a <= 1 && p.b >= 0 && p.b <= 1);
      const Eigen::Vector2f got = materialPoint(p, nx, ny);
      EXPECT_NEAR(got.x(), expect.x(), 2e-4f) << nx << "x" << ny << " touch " << t[0] << "," << t[1];
      EXPECT_NEAR(got.y(), expect.y(), 2e-4f) << nx << "x" << ny << " touch " << t[0] << "," << t[1];
    }
  }
}

TEST(PickPagePoint, CoarseGridKeepsOneCellIn) {
  // On a grid coarser than the default the margin is one of its own cells (its row one in).
  const int nx = 5, ny = 4;
  const std::vector<Eigen::Vector3f> nodes = flatPage(nx, ny, 0.02f);
  const PagePoint p = pickPagePoint(rayTo(cam(), {0.99f * kW, 0.02f, 0.01f * kH}), nodes.data(), nx, ny);
  const Eigen::Vector2f got = materialPoint(p, nx, ny);
  EXPECT_NEAR(got.x(), 4.0f / 5, 1e-5f);
  EXPECT_NEAR(got.y(), 1.0f / 4, 1e-5f);
}

TEST(PickPagePoint, CurledPageAndInvalidInput) {
  // A page lifted into a half cylinder: the ray through a point between raised nodes holds it,
  // not the page lying under it on the same screen line.
  const int nx = 10, ny = 10;
  std::vector<Eigen::Vector3f> nodes((nx + 1) * (ny + 1));
  auto at = [&](float u, float v) {
    const float a = 3.14159265f * u;
    return Eigen::Vector3f(0.5f * kW * (1 - std::cos(a)) / 2, 0.02f + 0.3f * kW * std::sin(a), kH * v);
  };
  for (int i = 0; i <= nx; ++i)
    for (int j = 0; j <= ny; ++j) nodes[i * (ny + 1) + j] = at(float(i) / nx, float(j) / ny);
  const Camera c = cam();
  // Midway between nodes (5, 4) and (6, 5): the cell's bilinear point, on the chord of the arc.
  const Eigen::Vector3f mid = 0.25f * (nodes[5 * 11 + 4] + nodes[6 * 11 + 4] + nodes[5 * 11 + 5] +
                                       nodes[6 * 11 + 5]);
  const PagePoint p = pickPagePoint(rayTo(c, mid), nodes.data(), nx, ny);
  EXPECT_EQ(p.node, 5 * 11 + 4);
  EXPECT_NEAR(p.a, 0.5f, 0.02f);
  EXPECT_NEAR(p.b, 0.5f, 0.02f);

  EXPECT_EQ(pickPagePoint(c.rayThrough(0.5f, 0.5f), nullptr, nx, ny).node, -1);
  EXPECT_EQ(pickPagePoint(c.rayThrough(0.5f, 0.5f), nodes.data(), 1, ny).node, -1);
  Ray bad = c.rayThrough(0.5f, 0.5f);
  bad.dir.y() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(pickPagePoint(bad, nodes.data(), nx, ny).node, -1);
  // A NaN node: its cells are skipped, the point stays finite and inside.
  std::vector<Eigen::Vector3f> with_nan = nodes;
  with_nan[5 * 11 + 4] = Eigen::Vector3f::Constant(std::nanf(""));
  const PagePoint q = pickPagePoint(rayTo(c, mid), with_nan.data(), nx, ny);
  ASSERT_GE(q.node, 0);
  EXPECT_TRUE(std::isfinite(q.a) && std::isfinite(q.b));
}

TEST(Tent, DefaultShape) {
  const BookFootprint b = book();
  const TentParams t = defaultTent(b);
  const float top = std::max(b.left_top_y, b.right_top_y);
  EXPECT_NEAR(t.apex_height, top + 0.6f * kW, 1e-6f);
  EXPECT_NEAR(t.base_height, top + 0.005f, 1e-6f);
  EXPECT_NEAR(t.half_span, kW, 1e-7f);
  EXPECT_NEAR(tentHeight(t, 0.0f), t.apex_height, 1e-7f);
  EXPECT_NEAR(tentHeight(t, kW), t.base_height, 1e-6f);
  EXPECT_NEAR(tentHeight(t, -kW), t.base_height, 1e-6f);
  EXPECT_NEAR(tentHeight(t, 0.5f * kW), 0.5f * (t.apex_height + t.base_height), 1e-6f);
  EXPECT_NEAR(tentHeight(t, 2 * kW), t.base_height, 1e-7f);
}

void expectOnTentInFootprint(const Eigen::Vector3f& p, const BookFootprint& b,
                             const TentParams& t) {
  ASSERT_TRUE(p.allFinite());
  EXPECT_GE(p.x(), -b.page_width);
  EXPECT_LE(p.x(), b.page_width);
  EXPECT_GE(p.z(), 0.0f);
  EXPECT_LE(p.z(), b.page_height);
  EXPECT_NEAR(p.y(), tentHeight(t, p.x()), 1e-6f);
  EXPECT_GE(p.y(), t.base_height - 1e-6f);
  EXPECT_LE(p.y(), t.apex_height + 1e-6f);
}

TEST(DragTarget, OnTentWithinFootprint) {
  const BookFootprint b = book();
  const TentParams t = defaultTent(b);
  const Camera c = cam();
  const Eigen::Vector3f grab(0.8f * kW, b.right_top_y, 0.6f * kH);
  for (float sx = -0.5f; sx <= 1.5f; sx += 0.05f) {
    for (float sy = -0.5f; sy <= 1.5f; sy += 0.05f) {
      expectOnTentInFootprint(dragTarget(c.rayThrough(sx, sy), grab, c.forward(), b, t), b, t);
    }
  }
}

TEST(DragTarget, ApexOverBindingAndPlaneIntersection) {
  const BookFootprint b = book();
  const TentParams t = defaultTent(b);
  const Camera c = cam();
  const Eigen::Vector3f grab(0.8f * kW, b.right_top_y, 0.6f * kH);
  // A point on the drag plane over the binding.
  const Eigen::Vector3f on_plane = grab - 0.8f * kW * c.right();
  ASSERT_NEAR(on_plane.x(), 0.0f, 1e-6f);
  const Eigen::Vector3f p = dragTarget(rayTo(c, on_plane), grab, c.forward(), b, t);
  EXPECT_NEAR(p.x(), 0.0f, 1e-5f);
  EXPECT_NEAR(p.y(), t.apex_height, 1e-4f);
  EXPECT_NEAR(p.z(), on_plane.z(), 1e-5f);
  // Not moving the finger: the target is the grab point moved onto the tent.
  const Eigen::Vector3f q = dragTarget(rayTo(c, grab), grab, c.forward(), b, t);
  EXPECT_NEAR(q.x(), grab.x(), 1e-5f);
  EXPECT_NEAR(q.z(), grab.z(), 1e-5f);
  EXPECT_NEAR(q.y(), tentHeight(t, grab.x()), 1e-6f);
}

TEST(DragTarget, HorizontalSwipeIsMonotonic) {
  const BookFootprint b = book();
  const TentParams t = defaultTent(b);
  const Camera c = cam();
  const Eigen::Vector3f grab(0.9f * kW, b.right_top_y, 0.5f * kH);
  const Eigen::Vector2f s0 = c.project(grab);
  float prev_x = -1e9f;
  float prev_z = 0.0f;
  int strictly = 0;
  // Swipe from right to left across the whole screen, and beyond.
  for (int k = 0; k <= 400; ++k) {
    const float sx = 1.2f - 1.4f * k / 400.0f;
    const Eigen::Vector3f p = dragTarget(c.rayThrough(sx, s0.y()), grab, c.forward(), b, t);
    if (k > 0) {
      EXPECT_LE(p.x(), prev_x + 1e-7f) << "sx=" << sx;
      if (p.x() < prev_x) ++strictly;
      // The plane is parallel to the image plane: a horizontal swipe keeps Z constant.
      EXPECT_NEAR(p.z(), prev_z, 1e-5f);
    }
    prev_x = p.x();
    prev_z = p.z();
  }
  EXPECT_GT(strictly, 100);
  // Ends clamped at the fore-edges, at base height.
  EXPECT_NEAR(prev_x, -kW, 1e-6f);
  const Eigen::Vector3f right_end = dragTarget(c.rayThrough(1.2f, s0.y()), grab, c.forward(), b, t);
  EXPECT_NEAR(right_end.x(), kW, 1e-6f);
  EXPECT_NEAR(right_end.y(), t.base_height, 1e-6f);
}

TEST(DragTarget, ExtremeRaysStayFinite) {
  const BookFootprint b = book();
  const TentParams t = defaultTent(b);
  const Camera c = cam();
  const Eigen::Vector3f grab(0.5f * kW, b.right_top_y, 0.5f * kH);
  const float big = std::numeric_limits<float>::max();
  const float tiny = std::numeric_limits<float>::denorm_min();
  std::vector<Ray> rays;
  rays.push_back(c.rayThrough(1e30f, 0.5f));
  rays.push_back(c.rayThrough(-1e30f, 1e30f));
  rays.push_back(c.rayThrough(1e6f, -1e6f));
  Ray r;
  r.origin = c.eye();
  r.dir = -c.forward();  // pointing back: plane behind the origin -> closest point fallback
  rays.push_back(r);
  r.dir = c.right();  // parallel to the drag plane
  rays.push_back(r);
  r.dir = Eigen::Vector3f::Zero();  // degenerate direction
  rays.push_back(r);
  r.origin = Eigen::Vector3f(big, -big, big);
  r.dir = Eigen::Vector3f(-big, big, tiny);  // non-unit, huge
  rays.push_back(r);
  r.origin = Eigen::Vector3f(-big, big, -big);
  r.dir = Eigen::Vector3f(tiny, -tiny, tiny);
  rays.push_back(r);
  r.dir = (c.right() + 1e-7f * c.forward()).normalized();  // almost parallel
  r.origin = c.eye();
  rays.push_back(r);
  for (const Ray& ray : rays) {
    expectOnTentInFootprint(dragTarget(ray, grab, c.forward(), b, t), b, t);
    expectOnTentInFootprint(dragTarget(ray, grab, Eigen::Vector3f::Zero(), b, t), b, t);
    expectOnTentInFootprint(
        dragTarget(ray, Eigen::Vector3f(big, big, -big), Eigen::Vector3f(big, -big, big), b, t),
        b, t);
  }
  // Behind-the-camera fallback: the closest point of the ray to the grab point is the eye.
  r.origin = c.eye();
  r.dir = -c.forward();
  const Eigen::Vector3f p = dragTarget(r, grab, c.forward(), b, t);
  EXPECT_NEAR(p.x(), std::clamp(c.eye().x(), -kW, kW), 1e-6f);
  EXPECT_NEAR(p.z(), std::clamp(c.eye().z(), 0.0f, kH), 1e-6f);
}

TEST(DragTarget, NonFiniteInputReturnsGrabOrigin) {
  const BookFootprint b = book();
  const TentParams t = defaultTent(b);
  const Camera c = cam();
  const Eigen::Vector3f grab(0.5f * kW, b.right_top_y, 0.5f * kH);
  const float nan = std::nanf("");
  Ray r = c.rayThrough(0.3f, 0.4f);
  r.dir.y() = nan;
  EXPECT_EQ(dragTarget(r, grab, c.forward(), b, t), grab);
  r = c.rayThrough(0.3f, 0.4f);
  r.origin.x() = std::numeric_limits<float>::infinity();
  EXPECT_EQ(dragTarget(r, grab, c.forward(), b, t), grab);
  r = c.rayThrough(0.3f, 0.4f);
  EXPECT_EQ(dragTarget(r, grab, Eigen::Vector3f(nan, 0, 0), b, t), grab);
  BookFootprint bb = b;
  bb.page_height = nan;
  EXPECT_EQ(dragTarget(r, grab, c.forward(), bb, t), grab);
  TentParams tt = t;
  tt.apex_height = nan;
  EXPECT_EQ(dragTarget(r, grab, c.forward(), b, tt), grab);
}

TEST(DragTarget, PageViewGainCarriesThePageAcrossTheBook) {
  // The page view's camera: a swipe from the fore-edge to the binding (the screen's left edge)
  // takes the target across the binding to the left block with x_gain 2, to the binding without.
  const Camera c = Camera::pageForBook(kW, kH, 1404.0f / 1872.0f);
  const BookFootprint b = book();
  const TentParams t = defaultTent(b);
  const Eigen::Vector3f grab(0.9f * kW, b.right_top_y, 0.5f * kH);
  const Ray to_binding = rayTo(c, Eigen::Vector3f(0.0f, b.right_top_y, 0.5f * kH));
  EXPECT_NEAR(dragTarget(to_binding, grab, c.forward(), b, t).x(), 0.0f, 0.01f * kW);
  EXPECT_LT(dragTarget(to_binding, grab, c.forward(), b, t, 2.0f).x(), -0.8f * kW);
  // Not moving the finger does not move the target, whatever the gain.
  EXPECT_NEAR(dragTarget(rayTo(c, grab), grab, c.forward(), b, t, 2.0f).x(), grab.x(), 1e-4f);
}

TEST(ClampToReach, PullsBackOnlyWhatIsOutOfReach) {
  const Eigen::Vector3f anchor(0.0f, 0.01f, 0.1f);
  const Eigen::Vector3f near(0.05f, 0.02f, 0.12f);
  EXPECT_EQ(clampToReach(near, anchor, 0.1f), near);
  const Eigen::Vector3f far(0.3f, 0.01f, 0.5f);
  const Eigen::Vector3f c = clampToReach(far, anchor, 0.1f);
  EXPECT_NEAR((c - anchor).norm(), 0.1f, 1e-6f);
  EXPECT_NEAR((c - anchor).normalized().dot((far - anchor).normalized()), 1.0f, 1e-6f);
  const float nan = std::nanf("");
  EXPECT_EQ(clampToReach(far, anchor, nan), far);
  EXPECT_EQ(clampToReach(far, anchor, -1.0f), far);
}

}  // namespace
}  // namespace folio::input
