#include "view/camera.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace folio::view {

namespace {

constexpr float kDegToRad = std::numbers::pi_v<float> / 180.0f;

bool finite3(const Eigen::Vector3f& v) { return v.allFinite(); }

// Unit vector orthogonal to f closest to hint; falls back to another axis when hint is parallel
// to f (or not finite).
Eigen::Vector3f orthoUp(const Eigen::Vector3f& f, const Eigen::Vector3f& hint) {
  const Eigen::Vector3f candidates[4] = {hint, Eigen::Vector3f::UnitY(), -Eigen::Vector3f::UnitZ(),
                                         Eigen::Vector3f::UnitX()};
  for (const Eigen::Vector3f& c : candidates) {
    if (!finite3(c)) continue;
    const float n = c.norm();
    if (!(n > 0.0f) || !std::isfinite(n)) continue;
    const Eigen::Vector3f cu = c / n;
    const Eigen::Vector3f o = cu - f * f.dot(cu);
    const float on = o.norm();
    if (on > 1e-3f) return o / on;
  }
  return Eigen::Vector3f::UnitY();  // unreachable: one of the axes is always usable
}

// Places the eye of a camera with a fixed orientation (r, u, f) and fov so that every point of
// the anchors projects inside the screen less margins `am`, and every point of pts inside the
// screen less margins `pm`, as near as possible. In the basis (r, u, f) the eye is (a, b, c); a
// point p inside the right edge means (p.r - a) <= tR (p.f - c), i.e. a >= p.r - tR (p.f - c),
// and likewise for the other three edges: for a given distance c the feasible a and b are
// intervals, which shrink as c moves forward, so the nearest c is found by bisection.
// Horizontally the slack is centred, or, with left_tight, left all on the right (the left edge
// touches the anchors). With left_tight, points of pts on the far side of the left edge's plane
// (behind the binding in the page view) are skipped: what leaves over that edge may leave.
struct Margins {
  float left, right, top, bottom;
};

Eigen::Vector3f fitEye(const Eigen::Vector3f* anchors, int n_anchors, const Margins& am,
                       const Eigen::Vector3f* pts, int n, const Margins& pm,
                       const Eigen::Vector3f& r, const Eigen::Vector3f& u, const Eigen::Vector3f& f,
                       float tan_x, float tan_y, bool left_tight) {
  struct Bounds {
    float tl, tr, tt, tb;  // the edges' slopes
    float bl, br, bt, bb;  // the largest p.r - t p.f (and mirrored) over the set
  };
  auto slopes = [&](const Margins& m) {
    const float lo = -std::numeric_limits<float>::max();
    return Bounds{(1.0f - 2.0f * m.left) * tan_x, (1.0f - 2.0f * m.right) * tan_x,
                  (1.0f - 2.0f * m.top) * tan_y, (1.0f - 2.0f * m.bottom) * tan_y, lo, lo, lo, lo};
  };
  auto add = [&](Bounds& k, const Eigen::Vector3f& p, bool left) {
    if (left) k.bl = std::max(k.bl, -p.dot(r) - k.tl * p.dot(f));
    k.br = std::max(k.br, p.dot(r) - k.tr * p.dot(f));
    k.bt = std::max(k.bt, p.dot(u) - k.tt * p.dot(f));
    k.bb = std::max(k.bb, -p.dot(u) - k.tb * p.dot(f));
  };
  Bounds A = slopes(am), P = slopes(pm);
  float c_max = std::numeric_limits<float>::max();  // the eye behind every point
  for (int k = 0; k < n_anchors; ++k) {
    add(A, anchors[k], true);
    c_max = std::min(c_max, anchors[k].dot(f));
  }
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3f& p = pts[k];
    // Past the anchors' left edge (pts share its slope when left_tight): off-screen, free.
    if (left_tight && -p.dot(r) - A.tl * p.dot(f) > A.bl + 1e-6f) continue;
    add(P, p, !left_tight);
    c_max = std::min(c_max, p.dot(f));
  }
  // For a distance c: a in [lo_a, hi_a], b in [lo_b, hi_b].
  auto range = [&](float c, float& lo_a, float& hi_a, float& lo_b, float& hi_b) {
    lo_a = std::max(A.br + A.tr * c, P.br + P.tr * c);
    hi_a = std::min(-A.bl - A.tl * c, -P.bl - P.tl * c);
    lo_b = std::max(A.bt + A.tt * c, P.bt + P.tt * c);
    hi_b = std::min(-A.bb - A.tb * c, -P.bb - P.tb * c);
  };
  float lo_a, hi_a, lo_b, hi_b;
  float near = c_max, far = c_max - 1.0f;
  for (int k = 0; k < 64; ++k) {  // back off until it fits (every point in front of the eye)
    range(far, lo_a, hi_a, lo_b, hi_b);
    if (lo_a <= hi_a && lo_b <= hi_b) break;
    near = far;
    far = c_max - 2.0f * (c_max - far);
  }
  for (int k = 0; k < 48; ++k) {  // the nearest that fits
    const float mid = 0.5f * (near + far);
    range(mid, lo_a, hi_a, lo_b, hi_b);
    if (lo_a <= hi_a && lo_b <= hi_b) far = mid;
    else near = mid;
  }
  const float c = far;
  range(c, lo_a, hi_a, lo_b, hi_b);
  const float a = left_tight ? -A.bl - A.tl * c : 0.5f * (lo_a + hi_a);
  const float b = 0.5f * (lo_b + hi_b);
  return a * r + b * u + c * f;
}

// The sweep of a page about the binding: the half cylinder of radius reach about the line
// X = 0, Y = y0, sampled at its ends, kSweepAlongBinding * H beyond the page's head and tail
// (k = 0 .. 2 * kArc - 1).
constexpr int kArc = 33;
Eigen::Vector3f sweepPoint(int k, float reach, float y0, float H) {
  const float th = std::numbers::pi_v<float> * float(k % kArc) / float(kArc - 1);
  const float dz = Camera::kSweepAlongBinding * H;
  return Eigen::Vector3f(reach * std::cos(th), y0 + reach * std::sin(th), k < kArc ? -dz : H + dz);
}

struct BookArgs {
  float hw, H, aspect;
};

BookArgs repairArgs(float book_half_width, float page_height, float screen_aspect) {
  BookArgs b;
  b.hw = (std::isfinite(book_half_width) && book_half_width > 0.0f) ? book_half_width : 0.15f;
  b.H = (std::isfinite(page_height) && page_height > 0.0f) ? page_height : 0.2f;
  b.aspect =
      (std::isfinite(screen_aspect) && screen_aspect > 0.0f) ? screen_aspect : 1872.0f / 1404.0f;
  return b;
}

// A camera looking along f (screen-up u) from eye, at the point of its axis nearest look_at.
Camera cameraAt(const Eigen::Vector3f& eye, const Eigen::Vector3f& f, const Eigen::Vector3f& u,
                const Eigen::Vector3f& look_at, float fovy, float aspect, float reach) {
  const float d = std::max(1e-3f, f.dot(look_at - eye));
  // Near plane well in front of anything the book can reach (a page standing up at the binding
  // is at most ~a page width above the table); far plane well behind the table under the book.
  return Camera(eye, eye + d * f, u, fovy, aspect, 0.02f * d, 4.0f * d + 8.0f * reach);
}

}  // namespace

CameraView defaultView(float screen_aspect) {
  return std::isfinite(screen_aspect) && screen_aspect > 0.0f && screen_aspect < 1.0f
             ? CameraView::Page
             : CameraView::Spread;
}

bool parseView(std::string_view name, float screen_aspect, CameraView& out) {
  if (name == "default") out = defaultView(screen_aspect);
  else if (name == "spread") out = CameraView::Spread;
  else if (name == "page") out = CameraView::Page;
  else if (name == "reading") out = CameraView::Reading;
  else return false;
  return true;
}

const char* viewName(CameraView v) {
  switch (v) {
    case CameraView::Spread: return "spread";
    case CameraView::Page: return "page";
    case CameraView::Reading: return "reading";
  }
  return "spread";
}

Camera::Camera()
    : Camera(Eigen::Vector3f(0.0f, 0.0f, 1.0f), Eigen::Vector3f::Zero(), Eigen::Vector3f::UnitY(),
             kDefaultFovYDeg * kDegToRad, 4.0f / 3.0f, 0.01f, 100.0f) {}

// Repairs: non-finite eye -> origin; target == eye (or non-finite) -> forward = -Z; up_hint
// parallel to forward -> +Y, -Z or +X, whichever is usable; fovy outside (0, pi) -> 35 deg;
// aspect <= 0 or non-finite -> 1; z_near <= 0 -> 1e-3; z_far <= z_near -> 1000 * z_near.
Camera::Camera(const Eigen::Vector3f& eye, const Eigen::Vector3f& target,
               const Eigen::Vector3f& up_hint, float fovy_radians, float aspect, float z_near,
               float z_far) {
  eye_ = finite3(eye) ? eye : Eigen::Vector3f::Zero();
  Eigen::Vector3f f = finite3(target) ? Eigen::Vector3f(target - eye_) : Eigen::Vector3f::Zero();
  const float fn = f.norm();
  if (fn > 0.0f && std::isfinite(fn)) {
    forward_ = f / fn;
    target_ = target;
  } else {
    forward_ = -Eigen::Vector3f::UnitZ();
    target_ = eye_ + forward_;
  }
  up_ = orthoUp(forward_, up_hint);
  right_ = forward_.cross(up_).normalized();
  up_ = right_.cross(forward_).normalized();

  const float pi = std::numbers::pi_v<float>;
  fovy_ = (std::isfinite(fovy_radians) && fovy_radians > 0.0f && fovy_radians < pi)
              ? fovy_radians
              : kDefaultFovYDeg * kDegToRad;
  aspect_ = (std::isfinite(aspect) && aspect > 0.0f) ? aspect : 1.0f;
  near_ = (std::isfinite(z_near) && z_near > 0.0f) ? z_near : 1e-3f;
  far_ = (std::isfinite(z_far) && z_far > near_) ? z_far : 1000.0f * near_;
  rebuild();
}

void Camera::setAspect(float aspect) {
  aspect_ = (std::isfinite(aspect) && aspect > 0.0f) ? aspect : 1.0f;
  rebuild();
}

void Camera::setMirrored(bool mirrored) {
  mirrored_ = mirrored;
  rebuild();
}

void Camera::rebuild() {
  tan_half_y_ = std::tan(0.5f * fovy_);
  tan_half_x_ = tan_half_y_ * aspect_;

  view_.setIdentity();
  view_.block<1, 3>(0, 0) = right_.transpose();
  view_.block<1, 3>(1, 0) = up_.transpose();
  view_.block<1, 3>(2, 0) = -forward_.transpose();
  view_(0, 3) = -right_.dot(eye_);
  view_(1, 3) = -up_.dot(eye_);
  view_(2, 3) = forward_.dot(eye_);

  const float fy = 1.0f / tan_half_y_;
  proj_.setZero();
  proj_(0, 0) = (mirrored_ ? -fy : fy) / aspect_;
  proj_(1, 1) = fy;
  proj_(2, 2) = (far_ + near_) / (near_ - far_);
  proj_(2, 3) = 2.0f * far_ * near_ / (near_ - far_);
  proj_(3, 2) = -1.0f;

  view_proj_ = proj_ * view_;
}

Eigen::Vector4f Camera::clip(const Eigen::Vector3f& p) const {
  return view_proj_ * Eigen::Vector4f(p.x(), p.y(), p.z(), 1.0f);
}

Ray Camera::rayThrough(float sx, float sy) const {
  const float ndc_x = mirrored_ ? 1.0f - 2.0f * sx : 2.0f * sx - 1.0f;
  const float ndc_y = 1.0f - 2.0f * sy;
  Eigen::Vector3f d = forward_ + (ndc_x * tan_half_x_) * right_ + (ndc_y * tan_half_y_) * up_;
  Ray r;
  r.origin = eye_;
  r.dir = d.stableNormalized();  // no overflow for huge (sx, sy)
  return r;
}

Eigen::Vector2f Camera::project(const Eigen::Vector3f& p) const {
  const Eigen::Vector3f pe = p - eye_;
  const float z = forward_.dot(pe);
  if (!(z > 0.0f)) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    return Eigen::Vector2f(nan, nan);
  }
  const float ndc_x = (mirrored_ ? -1.0f : 1.0f) * right_.dot(pe) / (z * tan_half_x_);
  const float ndc_y = up_.dot(pe) / (z * tan_half_y_);
  return Eigen::Vector2f(0.5f * (ndc_x + 1.0f), 0.5f * (1.0f - ndc_y));
}

Camera Camera::fitBook(float book_half_width, float page_height, float screen_aspect,
                       float elevation_deg, float fovy_deg) {
  const float hw = (std::isfinite(book_half_width) && book_half_width > 0.0f) ? book_half_width
                                                                                : 0.15f;
  const float H = (std::isfinite(page_height) && page_height > 0.0f) ? page_height : 0.2f;
  const float aspect =
      (std::isfinite(screen_aspect) && screen_aspect > 0.0f) ? screen_aspect : 1872.0f / 1404.0f;
  const float el =
      std::clamp(std::isfinite(elevation_deg) ? elevation_deg : kDefaultElevationDeg, 1.0f, 90.0f) *
      kDegToRad;
  const float fovy =
      std::clamp(std::isfinite(fovy_deg) ? fovy_deg : kDefaultFovYDeg, 1.0f, 170.0f) * kDegToRad;

  const Eigen::Vector3f target(0.0f, 0.0f, 0.5f * H);
  // From the +Z side, above: forward points down (-Y) and away from the reader (-Z).
  const Eigen::Vector3f f(0.0f, -std::sin(el), -std::cos(el));
  const Eigen::Vector3f up(0.0f, std::cos(el), -std::sin(el));  // exactly orthogonal to f
  const Eigen::Vector3f r = f.cross(up);                         // = +X

  // Each corner c of the box constrains the distance d linearly:
  // |(c - t).r| <= s * tan_x * (d + (c - t).f), same for up, with s = 1 - 2 m.
  const float s = 1.0f - 2.0f * kScreenMargin;
  const float tan_y = std::tan(0.5f * fovy);
  const float tan_x = tan_y * aspect;
  float d = 1e-3f;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3f c((k & 1) ? hw : -hw, (k & 2) ? 0.1f * hw : 0.0f, (k & 4) ? H : 0.0f);
    const Eigen::Vector3f p = c - target;
    d = std::max(d, std::abs(p.dot(r)) / (s * tan_x) - p.dot(f));
    d = std::max(d, std::abs(p.dot(up)) / (s * tan_y) - p.dot(f));
  }
  const Eigen::Vector3f eye = target - d * f;
  // Near plane well in front of anything the book can reach (a page standing up at the binding
  // is at most ~hw above the blocks); far plane well behind the table under the book.
  const float z_near = 0.02f * d;
  const float z_far = 4.0f * d + 4.0f * (hw + H);
  return Camera(eye, target, up, fovy, aspect, z_near, z_far);
}

Camera Camera::defaultForBook(float book_half_width, float page_height, float screen_aspect) {
  return forBook(defaultView(screen_aspect), book_half_width, page_height, screen_aspect);
}

Camera Camera::forBook(CameraView view, float book_half_width, float page_height,
                       float screen_aspect) {
  switch (view) {
    case CameraView::Spread: return spreadForBook(book_half_width, page_height, screen_aspect);
    case CameraView::Page: return pageForBook(book_half_width, page_height, screen_aspect);
    case CameraView::Reading: return readingForBook(book_half_width, page_height, screen_aspect);
  }
  return spreadForBook(book_half_width, page_height, screen_aspect);
}

Camera Camera::spreadForBook(float book_half_width, float page_height, float screen_aspect) {
  const BookArgs b = repairArgs(book_half_width, page_height, screen_aspect);
  const float el = kSpreadElevationDeg * kDegToRad, fovy = kDefaultFovYDeg * kDegToRad;
  const Eigen::Vector3f f(0.0f, -std::sin(el), -std::cos(el));
  const Eigen::Vector3f u(0.0f, std::cos(el), -std::sin(el));
  const Eigen::Vector3f r = f.cross(u);
  const float reach = kSweepReach * b.hw;
  // The flat book's box and the sweep of a page about the binding (on top of the blocks).
  Eigen::Vector3f pts[8 + 2 * kArc];
  for (int k = 0; k < 8; ++k)
    pts[k] = Eigen::Vector3f((k & 1) ? b.hw : -b.hw, (k & 2) ? 0.1f * b.hw : 0.0f, (k & 4) ? b.H : 0.0f);
  for (int k = 0; k < 2 * kArc; ++k) pts[8 + k] = sweepPoint(k, reach, 0.025f * b.hw, b.H);
  const float tan_y = std::tan(0.5f * fovy);
  // Centred on what it must show (not on the flat book's centre): a page standing up needs room
  // above the far edge that the near edge does not need below.
  // The margin is for the flat book; the sweep may touch the screen's edges.
  const float m = kSpreadMargin;
  const Eigen::Vector3f eye = fitEye(pts, 8, {m, m, m, m}, pts + 8, 2 * kArc, {0, 0, 0, 0}, r, u, f,
                                     tan_y * b.aspect, tan_y, false);
  return cameraAt(eye, f, u, Eigen::Vector3f(0.0f, 0.0f, 0.5f * b.H), fovy, b.aspect, reach);
}

Camera Camera::pageForBook(float book_half_width, float page_height, float screen_aspect) {
  const BookArgs b = repairArgs(book_half_width, page_height, screen_aspect);
  const float fovy = kPageFovYDeg * kDegToRad;
  // Straight down, screen-right +X, screen-up -Z (as the reading camera).
  const Eigen::Vector3f f(0.0f, -1.0f, 0.0f), u(0.0f, 0.0f, -1.0f), r(1.0f, 0.0f, 0.0f);
  const float reach = kSweepReach * b.hw;
  // Anchors: the binding line on the table (the left edge) and the flat right page.
  Eigen::Vector3f anchors[6] = {{0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, b.H}, {b.hw, 0.0f, 0.0f},
                                {b.hw, 0.0f, b.H},  {b.hw, 0.1f * b.hw, 0.0f},
                                {b.hw, 0.1f * b.hw, b.H}};
  Eigen::Vector3f pts[2 * kArc];
  for (int k = 0; k < 2 * kArc; ++k) pts[k] = sweepPoint(k, reach, 0.025f * b.hw, b.H);
  const float tan_y = std::tan(0.5f * fovy);
  const float m = kPageMargin;
  const Eigen::Vector3f eye = fitEye(anchors, 6, {0, m, m, m}, pts, 2 * kArc, {0, 0, 0, 0}, r, u, f,
                                     tan_y * b.aspect, tan_y, true);
  Camera cam = cameraAt(eye, f, u, Eigen::Vector3f(0.5f * b.hw, 0.0f, 0.5f * b.H), fovy, b.aspect, reach);
  cam.setKind(CameraView::Page);
  return cam;
}

Camera Camera::readingForBook(float book_half_width, float page_height, float screen_aspect) {
  Camera cam = fitBook(book_half_width, page_height, screen_aspect, 90.0f);
  cam.setKind(CameraView::Reading);
  return cam;
}

}  // namespace folio::view
