#include "tools/typeset/figures.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <string>
#include <vector>

namespace folio::typeset {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A page turning over the binding, in the side view: the page's angle along its length s in
// 0..1 is pi * w, with w = t + sin(pi t) (s - 1/2) / 2: flat on the right block at t = 0, bent
// most at t = 1/2 with its free edge ahead, flat on the left block at t = 1.
std::vector<Point> turningPage(double t, int n) {
  std::vector<Point> pts;
  double x = 0, y = 0;
  pts.push_back({x, y});
  for (int i = 0; i < n; ++i) {
    const double s = (i + 0.5) / n;
    const double th = kPi * (t + std::sin(kPi * t) * (s - 0.5) * 0.5);
    x += std::cos(th) / n;
    y += std::sin(th) / n;
    pts.push_back({x, y});
  }
  return pts;
}

// The heavy elastica of a clamped sheet: theta'' = alpha (1 - s) cos theta, theta(0) = 0,
// theta'(1) = 0 (free end), alpha = q L^3 / B. Shooting on theta'(0) by bisection.
std::vector<Point> heavyElastica(double alpha, int n) {
  auto shoot = [&](double k0, std::vector<Point>* out) {
    double th = 0, k = k0, x = 0, y = 0;
    const double h = 1.0 / n;
    if (out) out->push_back({0, 0});
    auto f = [&](double s, double theta) { return alpha * (1 - s) * std::cos(theta); };
    for (int i = 0; i < n; ++i) {
      const double s = i * h;
      // RK4 on (theta, k = theta'), positions by the midpoint angle.
      const double a1 = k, b1 = f(s, th);
      const double a2 = k + h / 2 * b1, b2 = f(s + h / 2, th + h / 2 * a1);
      const double a3 = k + h / 2 * b2, b3 = f(s + h / 2, th + h / 2 * a2);
      const double a4 = k + h * b3, b4 = f(s + h, th + h * a3);
      const double mid = th + h / 2 * a1;
      th += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
      k += h / 6 * (b1 + 2 * b2 + 2 * b3 + b4);
      x += h * std::cos(mid);
      y += h * std::sin(mid);
      if (out) out->push_back({x, y});
    }
    return k;  // theta'(1), zero at the solution
  };
  double lo = -alpha, hi = 0;  // theta'(0) in [-alpha, 0]: the sheet bends down
  for (int it = 0; it < 80; ++it) {
    const double mid = (lo + hi) / 2;
    (shoot(mid, nullptr) > 0 ? hi : lo) = mid;
  }
  std::vector<Point> pts;
  shoot((lo + hi) / 2, &pts);
  return pts;
}

struct Vec3 {
  double x, y, z;
};

// The dog figure: a page of the 11x8 grid lifted from the right block and curling back over the
// binding: a generalized cylinder, whose grid lines are orthogonal geodesics.
void drawDog(Canvas& c, Box b, double t) {
  constexpr int nx = 11, ny = 8;
  const double width = 1.0, height = 1.35;
  std::array<std::array<Vec3, ny + 1>, nx + 1> node{};
  const std::vector<Point> profile = turningPage(t, nx);
  for (int i = 0; i <= nx; ++i)
    for (int j = 0; j <= ny; ++j)
      node[i][j] = {profile[i].x * width, profile[i].y * width, j * height / ny};
  // View: rotate about the vertical axis, then tilt toward the viewer; orthographic.
  const double yaw = 0.3, pitch = 0.6;
  auto project = [&](Vec3 p) {
    const double x1 = p.x * std::cos(yaw) + p.z * std::sin(yaw);
    const double z1 = -p.x * std::sin(yaw) + p.z * std::cos(yaw);
    const double y1 = p.y * std::cos(pitch) - z1 * std::sin(pitch);
    return Point{x1, -y1};
  };
  // Fit the projection of the page over the whole turn and the blocks into the box, so the
  // pictures of one turn share one scale.
  std::vector<Point> all;
  for (int k = 0; k <= 10; ++k)
    for (const Point& p : turningPage(k / 10.0, nx))
      for (double z : {0.0, height}) all.push_back(project({p.x * width, p.y * width, z}));
  for (double x : {-1.0, 1.0})
    for (double z : {0.0, height}) all.push_back(project({x, -0.06, z}));
  double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
  for (const Point& p : all) xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x), ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
  const double scale = std::min(b.w / (xmax - xmin), b.h / (ymax - ymin)) * 0.92;
  const double ox = b.x + b.w / 2 - scale * (xmin + xmax) / 2, oy = b.y + b.h / 2 - scale * (ymin + ymax) / 2;
  auto screen = [&](Vec3 p) {
    const Point q = project(p);
    return Point{ox + scale * q.x, oy + scale * q.y};
  };
  // The two blocks' top pages, flat, under the lifted page.
  for (double side : {-1.0, 1.0}) {
    c.fillPolygon({screen({0, 0, 0}), screen({side, 0, 0}), screen({side, 0, height}), screen({0, 0, height})}, 0.93);
    c.polyline({screen({0, 0, 0}), screen({side, 0, 0}), screen({side, 0, height}), screen({0, 0, height})}, 1.2, 0.45);
  }
  // Quads back to front (by depth of their centre), shaded by the light's angle to the normal.
  struct Quad {
    double depth;
    int i, j;
  };
  std::vector<Quad> quads;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const Vec3 m{(node[i][j].x + node[i + 1][j + 1].x) / 2, (node[i][j].y + node[i + 1][j + 1].y) / 2,
                   (node[i][j].z + node[i + 1][j + 1].z) / 2};
      const double depth = -m.x * std::sin(yaw) + m.z * std::cos(yaw);
      quads.push_back({m.y * std::sin(pitch) + depth * std::cos(pitch), i, j});
    }
  std::sort(quads.begin(), quads.end(), [](const Quad& a, const Quad& q) { return a.depth < q.depth; });
  for (const Quad& q : quads) {
    const Vec3 a = node[q.i][q.j], d = node[q.i + 1][q.j];
    const double nxv = -(d.y - a.y), nyv = d.x - a.x;  // normal of the profile segment
    const double len = std::hypot(nxv, nyv);
    const double light = std::clamp(0.55 + 0.45 * (0.3 * nxv + 0.95 * nyv) / len, 0.0, 1.0);
    const std::vector<Point> poly = {screen(node[q.i][q.j]), screen(node[q.i + 1][q.j]),
                                     screen(node[q.i + 1][q.j + 1]), screen(node[q.i][q.j + 1])};
    c.fillPolygon(poly, 0.55 + 0.43 * light);
    c.polyline({poly[0], poly[1], poly[2], poly[3], poly[0]}, 1.3, 0.15);
  }
  // Nodes as dots, so the grid reads as a net of points.
  for (auto& col : node)
    for (const Vec3& p : col) {
      const Point s = screen(p);
      c.line(s, s, 5.0, 0.05);
    }
}

void drawElastica(Canvas& c, Box b) {
  const double alphas[] = {1, 3, 10, 30, 100};
  const double clampw = b.w * 0.06;
  const double L = std::min((b.w - clampw) * 0.92, b.h * 0.84);
  const Point o{b.x + clampw, b.y + b.h * 0.12};
  // The clamp: a block with hatching.
  c.fillRect(b.x, o.y - b.h * 0.1, o.x, o.y + b.h * 0.1, 0.75);
  for (int k = 0; k < 8; ++k) {
    const double y0 = o.y - b.h * 0.1 + k * b.h * 0.2 / 8;
    c.line({b.x, y0 + b.h * 0.025}, {o.x, y0}, 1.5, 0.3);
  }
  // Unloaded sheet, dashed.
  for (int k = 0; k < 30; k += 2) c.line({o.x + L * k / 30, o.y}, {o.x + L * (k + 1) / 30, o.y}, 1.5, 0.5);
  int index = 0;
  for (double a : alphas) {
    std::vector<Point> pts = heavyElastica(a, 200);
    for (Point& p : pts) p = {o.x + L * p.x, o.y - L * p.y};
    const double g = 0.05 + 0.12 * index++;
    c.polyline(pts, 3.2, g);
    c.line(pts.back(), pts.back(), 9, g);
  }
}

void drawTurn(Canvas& c, Box b) {
  const double half = b.w * 0.46, cx = b.x + b.w / 2;
  const double block = b.h * 0.12, top = b.y + b.h * 0.86;
  // The table and two blocks (their tops at the binding's height).
  c.fillRect(b.x, top + block, b.x + b.w, top + block + 3, 0.3);
  c.fillRect(cx - half, top, cx - 4, top + block, 0.82);
  c.fillRect(cx + 4, top, cx + half, top + block, 0.82);
  for (int k = 1; k < 6; ++k) {  // page edges
    const double y = top + block * k / 6;
    c.line({cx - half, y}, {cx - 6, y}, 1, 0.6);
    c.line({cx + 6, y}, {cx + half, y}, 1, 0.6);
  }
  const double ts[] = {0.0, 0.12, 0.28, 0.45, 0.6, 0.78, 1.0};
  for (double t : ts) {
    std::vector<Point> pts = turningPage(t, 60);
    for (Point& p : pts) p = {cx + half * p.x, top - half * p.y};
    const bool key = t == 0.45;
    c.polyline(pts, key ? 3.5 : 2.0, key ? 0.05 : 0.55);
    if (key) c.line(pts.back(), pts.back(), 14, 0.3);  // the finger holding the fore-edge
  }
}

void drawEink(Canvas& c, Box b) {
  const double row = b.h / 3.4;
  for (int k = 0; k < 16; ++k) {  // 16 grays
    c.fillRect(b.x + b.w * k / 16, b.y, b.x + b.w * (k + 1) / 16, b.y + row, k / 15.0);
  }
  c.fillRect(b.x, b.y + row * 1.2, b.x + b.w, b.y + row * 1.2 + 1, 0.2);
  const double y1 = b.y + row * 1.2, y2 = b.y + row * 2.4;
  for (int x = int(b.x); x < int(b.x + b.w); ++x) {  // a smooth ramp
    c.fillRect(x, y1 + 4, x + 1, y1 + row, (x - b.x) / b.w);
  }
  // The same ramp, ordered dithering with an 8x8 Bayer matrix to two levels: what a fast
  // 2-level panel update shows.
  static constexpr int kBayer[8][8] = {
      {0, 32, 8, 40, 2, 34, 10, 42},  {48, 16, 56, 24, 50, 18, 58, 26},
      {12, 44, 4, 36, 14, 46, 6, 38}, {60, 28, 52, 20, 62, 30, 54, 22},
      {3, 35, 11, 43, 1, 33, 9, 41},  {51, 19, 59, 27, 49, 17, 57, 25},
      {15, 47, 7, 39, 13, 45, 5, 37}, {63, 31, 55, 23, 61, 29, 53, 21}};
  for (int y = int(y2); y < int(y2 + row); ++y) {
    for (int x = int(b.x); x < int(b.x + b.w); ++x) {
      const double v = (x - b.x) / b.w;
      c.blend(x, y, v * 64 > kBayer[y & 7][x & 7] + 0.5 ? 1.0 : 0.0, 1.0);
    }
  }
}

// An open book from the reader's side: two page blocks, the pages curving into the binding.
void drawBook(Canvas& c, Box b) {
  const double cx = b.x + b.w / 2, base = b.y + b.h * 0.92, w = b.w * 0.46, hgt = b.h * 0.75;
  for (double side : {-1.0, 1.0}) {
    std::vector<Point> page;
    const int n = 40;
    for (int i = 0; i <= n; ++i) {  // the top edge of the page: curving down into the binding
      const double s = double(i) / n;
      page.push_back({cx + side * w * s, base - hgt + hgt * 0.06 * std::pow(1 - s, 3) - hgt * 0.03 * s});
    }
    std::vector<Point> poly = page;
    poly.push_back({cx + side * w, base});
    poly.push_back({cx, base + hgt * 0.04});
    c.fillPolygon(poly, 0.97);
    c.polyline(poly, 2.0, 0.25);
    c.line(poly.back(), page.front(), 2.0, 0.25);
    // Lines of text, following the page's top curve.
    for (int l = 0; l < 14; ++l) {
      const double y = base - hgt * 0.86 + l * hgt * 0.058;
      const double len = (l % 5 == 4) ? 0.5 : 0.9;
      c.line({cx + side * w * 0.12, y + hgt * 0.012}, {cx + side * w * (0.12 + 0.8 * len), y}, 3.0, 0.6);
    }
  }
}

}  // namespace

bool drawFigure(Canvas& c, const std::string& spec, Box box) {
  // "name" or "name:parameter"
  const std::size_t colon = spec.find(':');
  const std::string name = spec.substr(0, colon);
  double param = -1;
  if (colon != std::string::npos) {
    try {
      param = std::stod(spec.substr(colon + 1));
    } catch (const std::exception&) {
      return false;
    }
    if (!(param >= 0 && param <= 1)) return false;
  }
  if (name == "dog") drawDog(c, box, param < 0 ? 0.22 : param);
  else if (name == "elastica") drawElastica(c, box);
  else if (name == "turn") drawTurn(c, box);
  else if (name == "eink") drawEink(c, box);
  else if (name == "book") drawBook(c, box);
  else return false;
  return true;
}

bool isFigure(const std::string& spec) {
  Canvas probe(1, 1);
  return drawFigure(probe, spec, {0, 0, 1, 1});
}

void drawFlipCorner(Canvas& c, Box b, double t) {
  const double cx = b.x + b.w / 2, base = b.y + b.h * 0.8, half = b.w * 0.45;
  c.fillRect(cx - half, base, cx + half, base + b.h * 0.08, 0.7);
  std::vector<Point> pts = turningPage(t, 24);
  for (Point& p : pts) p = {cx + half * p.x, base - half * p.y};
  c.polyline(pts, 2.0, 0.2);
}

}  // namespace folio::typeset
