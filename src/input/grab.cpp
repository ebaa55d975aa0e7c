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

namespace {

// The node closest to the ray (pickPageNode's search, before the clamp), -1 as pickPageNode.
int nearestNode(const view::Ray& ray, const Eigen::Vector3f* nodes, int nx, int ny) {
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
  return best;
}

// Ray parameter and barycentric coordinates (of q1, q2) of the ray's hit with triangle q0 q1 q2
// (Moller-Trumbore, both faces); t = +inf if none.
struct TriangleHit {
  double t, s1, s2;
};
TriangleHit hitTriangle(const Vec3d& o, const Vec3d& d, const Vec3d& q0, const Vec3d& q1,
                        const Vec3d& q2) {
  const double inf = std::numeric_limits<double>::infinity();
  const Vec3d e1 = q1 - q0, e2 = q2 - q0, p = d.cross(e2);
  const double det = e1.dot(p);
  if (!(std::abs(det) > 1e-18)) return {inf, 0, 0};
  const Vec3d s = o - q0;
  const double s1 = s.dot(p) / det;
  const Vec3d q = s.cross(e1);
  const double s2 = d.dot(q) / det;
  const double t = e2.dot(q) / det;
  if (!(s1 >= 0.0 && s2 >= 0.0 && s1 + s2 <= 1.0 && t > 0.0)) return {inf, 0, 0};
  return {t, s1, s2};
}

// Node k moved to the nearest interior node (one row in from every border).
int interiorNode(int k, int nx, int ny) {
  const int i = std::clamp(k / (ny + 1), 1, nx - 1);
  const int j = std::clamp(k % (ny + 1), 1, ny - 1);
  return i * (ny + 1) + j;
}

}  // namespace

int pickPageNode(const view::Ray& ray, const Eigen::Vector3f* nodes, int nx, int ny) {
  const int best = nearestNode(ray, nodes, nx, ny);
  return best < 0 ? -1 : interiorNode(best, nx, ny);
}

PagePoint pickPagePoint(const view::Ray& ray, const Eigen::Vector3f* nodes, int nx, int ny) {
  PagePoint out;
  const int best = nearestNode(ray, nodes, nx, ny);  // unclamped: its cells hold the hit
  if (best < 0) return out;
  out.node = interiorNode(best, nx, ny);
  if (nx < 3 || ny < 3) return out;
  const Vec3d o = ray.origin.cast<double>();
  const Vec3d d = ray.dir.cast<double>().normalized();
  const int bi = best / (ny + 1), bj = best % (ny + 1);
  double u = bi, v = bj, t_best = std::numeric_limits<double>::infinity();
  auto node = [&](int i, int j) { return nodes[i * (ny + 1) + j].cast<double>(); };
  for (int ci = std::max(0, bi - 1); ci <= std::min(nx - 1, bi); ++ci)
    for (int cj = std::max(0, bj - 1); cj <= std::min(ny - 1, bj); ++cj) {
      const Vec3d p00 = node(ci, cj), p10 = node(ci + 1, cj), p01 = node(ci, cj + 1),
                  p11 = node(ci + 1, cj + 1);
      if (!(p00.allFinite() && p10.allFinite() && p01.allFinite() && p11.allFinite())) continue;
      // Triangles (p00, p10, p11): (a, b) = (s1 + s2, s2); (p00, p11, p01): (s1, s1 + s2).
      const TriangleHit h1 = hitTriangle(o, d, p00, p10, p11);
      if (h1.t < t_best) t_best = h1.t, u = ci + h1.s1 + h1.s2, v = cj + h1.s2;
      const TriangleHit h2 = hitTriangle(o, d, p00, p11, p01);
      if (h2.t < t_best) t_best = h2.t, u = ci + h2.s1, v = cj + h2.s1 + h2.s2;
    }
  const double mu = std::max(1.0, nx * double(kHeldMarginAcross));
  const double mv = std::max(1.0, ny * double(kHeldMarginAlong));
  u = std::clamp(u, mu, nx - mu);
  v = std::clamp(v, mv, ny - mv);
  // The cell of interior corners that holds (u, v): i in [1, nx - 2], a = u - i in [0, 1].
  const int i = std::clamp(int(std::floor(u)), 1, nx - 2);
  const int j = std::clamp(int(std::floor(v)), 1, ny - 2);
  out.node = i * (ny + 1) + j;
  out.a = float(std::clamp(u - i, 0.0, 1.0));
  out.b = float(std::clamp(v - j, 0.0, 1.0));
  return out;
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
