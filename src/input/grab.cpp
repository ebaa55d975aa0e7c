#include "input/grab.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace folio::input {

namespace {

using Vec3d = Eigen::Vector3d;

bool finiteBook(const BookFootprint& b) {
  return std::isfinite(b.page_width) && std::isfinite(b.page_height) &&
         std::isfinite(b.left_top_y) && std::isfinite(b.right_top_y);
}

bool finiteRay(const view::Ray& r) { return r.origin.allFinite() && r.dir.allFinite(); }

// Ray parameter of the hit with the plane Y = y over x in [x0, x1], z in [-r, H + r]; +inf if
// none.
double hitTop(const Vec3d& o, const Vec3d& d, double y, double x0, double x1, double H, double r) {
  const double inf = std::numeric_limits<double>::infinity();
  if (d.y() == 0.0) return inf;
  const double t = (y - o.y()) / d.y();
  if (!(t > 0.0) || !std::isfinite(t)) return inf;
  const Vec3d p = o + t * d;
  if (p.x() < x0 || p.x() > x1 || p.z() < -r || p.z() > H + r) return inf;
  return t;
}

}  // namespace

BlockSide pickBlock(const view::Ray& ray, const BookFootprint& book, float reach) {
  if (!finiteRay(ray) || !finiteBook(book) || !std::isfinite(reach)) return BlockSide::None;
  const Vec3d o = ray.origin.cast<double>();
  const Vec3d d = ray.dir.cast<double>();
  const double W = book.page_width, H = book.page_height, r = std::max(0.0, double(reach));
  const double tl = hitTop(o, d, book.left_top_y, -W - r, 0.0, H, r);
  const double tr = hitTop(o, d, book.right_top_y, 0.0, W + r, H, r);
  if (std::isinf(tl) && std::isinf(tr)) return BlockSide::None;
  return tl <= tr ? BlockSide::Left : BlockSide::Right;
}

int pickPageNode(const view::Ray& ray, const Eigen::Vector3f* nodes, int nx, int ny) {
  if (nodes == nullptr || nx < 2 || ny < 2 || !finiteRay(ray)) return -1;
  const Vec3d o = ray.origin.cast<double>();
  Vec3d d = ray.dir.cast<double>();
  const double dn = d.norm();
  if (!(dn > 0.0)) return -1;
  d /= dn;
  const int count = (nx + 1) * (ny + 1);
  int best = -1;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < count; ++k) {
    if (!nodes[k].allFinite()) continue;
    const Vec3d v = nodes[k].cast<double>() - o;
    const double t = std::max(0.0, v.dot(d));
    const double d2 = (v - t * d).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = k;
    }
  }
  if (best < 0) return -1;
  const int i = std::clamp(best / (ny + 1), 1, nx - 1);
  const int j = std::clamp(best % (ny + 1), 1, ny - 1);
  return i * (ny + 1) + j;
}

TentParams defaultTent(const BookFootprint& book) {
  const float top = std::max(book.left_top_y, book.right_top_y);
  TentParams t;
  t.apex_height = top + 0.6f * book.page_width;
  t.half_span = book.page_width;
  t.base_height = top + 0.005f;
  return t;
}

float tentHeight(const TentParams& tent, float x) {
  const double ax = std::abs(static_cast<double>(x));
  double w;
  if (tent.half_span > 0.0f) {
    w = std::max(0.0, 1.0 - ax / tent.half_span);
  } else {
    w = ax == 0.0 ? 1.0 : 0.0;
  }
  return static_cast<float>(tent.base_height +
                            (static_cast<double>(tent.apex_height) - tent.base_height) * w);
}

Eigen::Vector3f dragTarget(const view::Ray& ray, const Eigen::Vector3f& grab_origin,
                           const Eigen::Vector3f& camera_forward, const BookFootprint& book,
                           const TentParams& tent, float x_gain) {
  if (!std::isfinite(x_gain)) x_gain = 1.0f;
  if (!finiteRay(ray) || !grab_origin.allFinite() || !camera_forward.allFinite() ||
      !finiteBook(book) || !std::isfinite(tent.apex_height) || !std::isfinite(tent.half_span) ||
      !std::isfinite(tent.base_height)) {
    return grab_origin;
  }
  // Double precision: squares and products of any finite floats stay finite (< 1e78).
  const Vec3d o = ray.origin.cast<double>();
  const Vec3d d = ray.dir.cast<double>();
  const Vec3d g = grab_origin.cast<double>();
  const Vec3d n = camera_forward.cast<double>();

  Vec3d p = o;
  const double dd = d.squaredNorm();
  if (dd > 0.0) {
    const double denom = n.dot(d);
    const double num = n.dot(g - o);
    // Parallel if the angle between d and the plane is below ~1e-9 rad.
    const bool parallel = !(std::abs(denom) > 1e-9 * std::sqrt(dd * n.squaredNorm()));
    const double t = parallel ? -1.0 : num / denom;
    if (!parallel && t >= 0.0 && std::isfinite(t)) {
      p = o + t * d;
    } else {
      const double tc = std::max(0.0, d.dot(g - o) / dd);
      p = o + tc * d;
    }
  }
  // Paranoia: if anything overflowed after all, keep the finger's last known place.
  if (!p.allFinite()) p = g;
  p.x() = g.x() + double(x_gain) * (p.x() - g.x());

  const double W = std::max(0.0, static_cast<double>(book.page_width));
  const double H = std::max(0.0, static_cast<double>(book.page_height));
  const float x = static_cast<float>(std::clamp(p.x(), -W, W));
  const float z = static_cast<float>(std::clamp(p.z(), 0.0, H));
  return Eigen::Vector3f(x, tentHeight(tent, x), z);
}

Eigen::Vector3f clampToReach(const Eigen::Vector3f& target, const Eigen::Vector3f& anchor, float reach) {
  if (!target.allFinite() || !anchor.allFinite() || !std::isfinite(reach) || reach < 0.0f) return target;
  const Eigen::Vector3f d = target - anchor;
  const float n = d.norm();
  if (!(n > reach)) return target;
  return anchor + d * (reach / n);
}

}  // namespace folio::input
