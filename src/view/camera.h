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
// A mirrored camera (setMirrored, right-to-left books) shows the mirror image of what it shows
// unmirrored: screen x -> 1 - x in project(), rayThrough() and the projection (clip x negated).
// That is the world mirrored about the binding (X -> -X) seen through the mirrored camera, so the
// book, its simulation and its lighting stay in the left-to-right frame: the block at -X (the
// leaves read) is on the screen's right, the binding of the page view on the screen's right edge.
// Only what is printed must not mirror: the renderer flips the page images' u (renderer.h).
//
// All member functions are allocation-free and cheap (no matrix inversion per call).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string_view>

namespace folio::view {

// What the screen shows of the book (folio --camera):
//  Spread:  both pages from above and in front (kDefaultElevationDeg), fitted so that a page in
//           hand stays on screen through a whole turn (landscape screens);
//  Page:    straight down on the right page (the current recto), its binding on the screen's left
//           edge, the left block just off-screen; a turning page leaves only over that edge
//           (portrait screens);
//  Reading: straight down on the whole flat spread (fitBook at 90 degrees).
enum class CameraView { Spread, Page, Reading };

// The view "default" means: Page on a portrait screen (aspect = width / height < 1), else Spread.
CameraView defaultView(float screen_aspect);
// "spread", "page", "reading"; "default" gives defaultView(screen_aspect). False for anything else.
bool parseView(std::string_view name, float screen_aspect, CameraView& out);
const char* viewName(CameraView v);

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
  // The spread's elevation: steeper than fitBook's 60 degrees, so a page standing up at the
  // binding takes less of the screen's height above the book (the spread is larger).
  static constexpr float kSpreadElevationDeg = 70.0f;
  // The spread's margin around what a turn can sweep (the flat book then has more).
  static constexpr float kSpreadMargin = 0.03f;
  // The page view's margin on the right, top and bottom (its left edge is the binding).
  static constexpr float kPageMargin = 0.01f;
  // The page view's vertical fov: nearly orthographic (from ~2.4 m for an A5 page), so a page
  // lifted toward the viewer grows little (a point y above the table is magnified by d / (d - y))
  // and the page at rest can be large: an A5 page on a 3:4 screen gets 80 % of the width (85 % of
  // the height); with 35 degrees it would get about 60 %, and at most (no sweep) 90 %.
  static constexpr float kPageFovYDeg = 6.0f;
  // How far a page can reach from the binding, as a multiple of its width: the sweep fitted
  // covers the half cylinder of this radius about the binding (a page stretches ~1 % and
  // overshoots a little where the hand lets go).
  static constexpr float kSweepReach = 1.04f;
  // ... and how far past its head and tail (a fraction of its height): a falling page's corners
  // swing out along the binding by up to ~4 % of the height (extreme drags, 1872x1404).
  static constexpr float kSweepAlongBinding = 0.05f;

  // Identity-ish default: at (0, 0, 1) looking down -Z, 35 deg fov, aspect 4:3.
  Camera();

  // eye: camera position; target: a point it looks at (!= eye); up_hint: any vector not parallel
  // to target - eye (the camera's up is its component orthogonal to the viewing direction).
  // fovy_radians in (0, pi); aspect = width / height > 0; 0 < z_near < z_far.
  // Degenerate arguments are repaired (documented in camera.cpp) rather than producing NaN.
  Camera(const Eigen::Vector3f& eye, const Eigen::Vector3f& target, const Eigen::Vector3f& up_hint,
         float fovy_radians, float aspect, float z_near, float z_far);

  // forBook(defaultView(screen_aspect), ...): the page view on a portrait screen, the spread on a
  // landscape one.
  static Camera defaultForBook(float book_half_width, float page_height, float screen_aspect);

  static Camera forBook(CameraView view, float book_half_width, float page_height,
                        float screen_aspect);

  // The open book from above and in front (elevation kSpreadElevationDeg, from the +Z side, fov
  // kDefaultFovYDeg), placed (not only distanced) and centred so that everything a page can
  // sweep in a turn projects into [0, 1]^2 and the flat book into [m, 1 - m]^2
  // (m = kSpreadMargin): the flat book X in [-hw, hw], Y in [0, 0.1 hw], Z in [0, H]; the sweep,
  // the half cylinder of radius kSweepReach * hw about the binding, kSweepAlongBinding * H past
  // head and tail (a page standing up reaches a page width above the table).
  static Camera spreadForBook(float book_half_width, float page_height, float screen_aspect);

  // Straight down on the right page X in [0, hw] (fov kPageFovYDeg): the binding line (X = 0 on
  // the table) on the screen's left edge, the left block off-screen; as large as it can be with
  // the flat page inside the right, top and bottom margins (kPageMargin) and every point of the
  // sweep (as in spreadForBook) on the visible side of the binding's edge inside the screen. The
  // page fills what the sweep leaves: the width when its proportions allow, else the height
  // (an A5 page on 3:4 leaves room on the right).
  static Camera pageForBook(float book_half_width, float page_height, float screen_aspect);

  // Straight from above (forward = -Y, screen-up = -Z, screen-right = +X), looking at
  // (0, 0, H/2), same fov and fitting rule as fitBook (the flat spread: a lifted page may leave).
  static Camera readingForBook(float book_half_width, float page_height, float screen_aspect);

  // Elevation in degrees above the table (0 < elevation <= 90), from the +Z side, looking at
  // (0, 0, H/2), at the smallest distance for which the flat book's box X in [-hw, hw],
  // Y in [0, 0.1 hw], Z in [0, H] projects into [m, 1 - m]^2 (m = kScreenMargin). readingForBook
  // uses this (it was also the default camera before the sweep was fitted).
  static Camera fitBook(float book_half_width, float page_height, float screen_aspect,
                        float elevation_deg, float fovy_deg = kDefaultFovYDeg);

  // Which view the camera is (pageForBook and readingForBook set it; else Spread). The hand reads it:
  // on the page view a drag carries the page faster than the finger (input/gesture_driver.h).
  CameraView kind() const { return kind_; }
  void setKind(CameraView v) { kind_ = v; }

  // Changes the aspect (window resize) keeping position, orientation and vertical fov.
  void setAspect(float aspect);

  // The screen shows the mirror image (see the top of this file); right(), eye() and view() stay
  // the unmirrored camera's, projection() and viewProjection() negate clip x.
  void setMirrored(bool mirrored);
  bool mirrored() const { return mirrored_; }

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
  CameraView kind_ = CameraView::Spread;
  bool mirrored_ = false;
  Eigen::Matrix4f view_, proj_, view_proj_;
};

}  // namespace folio::view
