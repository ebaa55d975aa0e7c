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

}  // namespace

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
  proj_(0, 0) = fy / aspect_;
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
  const float ndc_x = 2.0f * sx - 1.0f;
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
  const float ndc_x = right_.dot(pe) / (z * tan_half_x_);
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
  return fitBook(book_half_width, page_height, screen_aspect, kDefaultElevationDeg);
}

Camera Camera::readingForBook(float book_half_width, float page_height, float screen_aspect) {
  return fitBook(book_half_width, page_height, screen_aspect, 90.0f);
}

}  // namespace folio::view
