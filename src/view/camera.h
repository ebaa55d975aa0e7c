#pragma once
// Pinhole perspective camera shared by touch picking (src/input/grab.h) and the renderer.
//
// World frame (meters): X across the book (left block at -X, binding at X = 0), Y up (table at
// Y = 0), Z along the binding, pages span Z in [0, H]. The reader sits at +Z.
//
// Camera frame: right(), up(), forward() are orthonormal and right-handed in the GL sense
// (right x up = -forward). The view matrix maps world to eye coordinates with the camera looking
// down -z_eye; the projection is the usual OpenGL perspective (clip z in [-1, 1], w = depth
// along forward()). Normalized screen coordinates: (0, 0) top-left, (1, 1) bottom-right, so
// sx = (ndc_x + 1) / 2 and sy = (1 - ndc_y) / 2.
//
// The book cameras below put the left block on the left of the screen (screen-right = +X) and
// the Z = 0 edge of the pages nearer the top of the screen (screen-up has a -Z component).
//
// All member functions are allocation-free and cheap (no matrix inversion per call).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace folio::view {

struct Ray {
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();
  Eigen::Vector3f dir = Eigen::Vector3f(0.0f, 0.0f, -1.0f);  // unit length
};

class Camera {
 public:
  // Field of view and elevation used by the book cameras.
  static constexpr float kDefaultFovYDeg = 35.0f;
  static constexpr float kDefaultElevationDeg = 60.0f;
  // Screen margin of the fitted book: its box projects into [m, 1 - m]^2 of the normalized
  // screen, m = kScreenMargin, touching that border on the limiting side.
  static constexpr float kScreenMargin = 0.05f;

  // Identity-ish default: at (0, 0, 1) looking down -Z, 35 deg fov, aspect 4:3.
  Camera();

  // eye: camera position; target: a point it looks at (!= eye); up_hint: any vector not parallel
  // to target - eye (the camera's up is its component orthogonal to the viewing direction).
  // fovy_radians in (0, pi); aspect = width / height > 0; 0 < z_near < z_far.
  // Degenerate arguments are repaired (documented in camera.cpp) rather than producing NaN.
  Camera(const Eigen::Vector3f& eye, const Eigen::Vector3f& target, const Eigen::Vector3f& up_hint,
         float fovy_radians, float aspect, float z_near, float z_far);

  // The open book seen from above and in front (elevation kDefaultElevationDeg above the table,
  // from the +Z side), looking at the book center (0, 0, H/2), fov kDefaultFovYDeg, at the
  // smallest distance for which the box X in [-hw, hw], Y in [0, 0.1 hw], Z in [0, H] projects
  // into [m, 1 - m]^2 (m = kScreenMargin) for the given aspect (width / height).
  static Camera defaultForBook(float book_half_width, float page_height, float screen_aspect);

  // Straight from above (forward = -Y, screen-up = -Z, screen-right = +X), looking at
  // (0, 0, H/2), same fov and fitting rule as defaultForBook.
  static Camera readingForBook(float book_half_width, float page_height, float screen_aspect);

  // Elevation in degrees above the table (0 < elevation <= 90), from the +Z side, looking at
  // (0, 0, H/2); distance fitted as in defaultForBook. The two cameras above use this.
  static Camera fitBook(float book_half_width, float page_height, float screen_aspect,
                        float elevation_deg, float fovy_deg = kDefaultFovYDeg);

  // Changes the aspect (window resize) keeping position, orientation and vertical fov.
  void setAspect(float aspect);

  const Eigen::Vector3f& eye() const { return eye_; }
  const Eigen::Vector3f& forward() const { return forward_; }
  const Eigen::Vector3f& right() const { return right_; }
  const Eigen::Vector3f& up() const { return up_; }
  const Eigen::Vector3f& target() const { return target_; }
  float fovY() const { return fovy_; }  // radians
  float aspect() const { return aspect_; }
  float zNear() const { return near_; }
  float zFar() const { return far_; }

  // GL conventions: column vectors, clip = projection() * view() * (p, 1).
  const Eigen::Matrix4f& view() const { return view_; }
  const Eigen::Matrix4f& projection() const { return proj_; }
  const Eigen::Matrix4f& viewProjection() const { return view_proj_; }

  // Homogeneous clip coordinates of a world point (w = depth along forward()).
  Eigen::Vector4f clip(const Eigen::Vector3f& p) const;
  // Signed distance of p in front of the eye along forward().
  float depth(const Eigen::Vector3f& p) const { return forward_.dot(p - eye_); }

  // Ray from the eye through normalized screen point (sx, sy); any finite (sx, sy) is accepted,
  // also outside [0, 1]. dir is unit length.
  Ray rayThrough(float sx, float sy) const;

  // Normalized screen coordinates of p (inverse of rayThrough). Only meaningful for points in
  // front of the eye: for depth(p) <= 0 it returns (NaN, NaN).
  Eigen::Vector2f project(const Eigen::Vector3f& p) const;

 private:
  void rebuild();

  Eigen::Vector3f eye_, target_, forward_, right_, up_;
  float fovy_, aspect_, near_, far_;
  float tan_half_y_, tan_half_x_;
  Eigen::Matrix4f view_, proj_, view_proj_;
};

}  // namespace folio::view
