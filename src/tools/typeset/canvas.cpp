#include "tools/typeset/canvas.h"

#include <algorithm>
#include <cmath>

namespace folio::typeset {

Canvas::Canvas(int w, int h) : w_(w), h_(h), px_(std::size_t(w) * h, 1.0f) {}

void Canvas::blend(int x, int y, double g, double a) {
  if (x < 0 || y < 0 || x >= w_ || y >= h_ || a <= 0.0) return;
  float& p = px_[std::size_t(y) * w_ + x];
  a = std::min(a, 1.0);
  p = float(p * (1.0 - a) + g * a);
}

void Canvas::fillRect(double x0, double y0, double x1, double y1, double g) {
  // Partial coverage at the borders, so thin rules and boxes stay sharp at any position.
  for (int y = int(std::floor(y0)); y < int(std::ceil(y1)); ++y) {
    const double cy = std::min(y1, y + 1.0) - std::max(y0, double(y));
    for (int x = int(std::floor(x0)); x < int(std::ceil(x1)); ++x) {
      const double cx = std::min(x1, x + 1.0) - std::max(x0, double(x));
      blend(x, y, g, cx * cy);
    }
  }
}

void Canvas::line(Point a, Point b, double width, double g) {
  const double r = width / 2;
  const int x0 = int(std::floor(std::min(a.x, b.x) - r - 1)), x1 = int(std::ceil(std::max(a.x, b.x) + r + 1));
  const int y0 = int(std::floor(std::min(a.y, b.y) - r - 1)), y1 = int(std::ceil(std::max(a.y, b.y) + r + 1));
  const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  for (int y = std::max(0, y0); y <= std::min(h_ - 1, y1); ++y) {
    for (int x = std::max(0, x0); x <= std::min(w_ - 1, x1); ++x) {
      const double px = x + 0.5 - a.x, py = y + 0.5 - a.y;
      const double t = len2 > 0 ? std::clamp((px * dx + py * dy) / len2, 0.0, 1.0) : 0.0;
      const double d = std::hypot(px - t * dx, py - t * dy);
      blend(x, y, g, std::clamp(r + 0.5 - d, 0.0, 1.0));
    }
  }
}

void Canvas::polyline(const std::vector<Point>& pts, double width, double g) {
  for (std::size_t i = 1; i < pts.size(); ++i) line(pts[i - 1], pts[i], width, g);
}

void Canvas::fillPolygon(const std::vector<Point>& pts, double g) {
  if (pts.size() < 3) return;
  double xmin = pts[0].x, xmax = xmin, ymin = pts[0].y, ymax = ymin;
  for (const Point& p : pts) {
    xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x);
    ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
  }
  auto inside = [&](double sx, double sy) {
    bool in = false;
    for (std::size_t i = 0, j = pts.size() - 1; i < pts.size(); j = i++) {
      const Point& p = pts[i];
      const Point& q = pts[j];
      if ((p.y > sy) != (q.y > sy) && sx < (q.x - p.x) * (sy - p.y) / (q.y - p.y) + p.x) in = !in;
    }
    return in;
  };
  for (int y = std::max(0, int(ymin)); y <= std::min(h_ - 1, int(ymax)); ++y) {
    for (int x = std::max(0, int(xmin)); x <= std::min(w_ - 1, int(xmax)); ++x) {
      int hits = 0;
      for (int sy = 0; sy < 4; ++sy)
        for (int sx = 0; sx < 4; ++sx) hits += inside(x + (sx + 0.5) / 4, y + (sy + 0.5) / 4);
      blend(x, y, g, hits / 16.0);
    }
  }
}

Image Canvas::toImage() const {
  Image img{w_, h_, 1, std::vector<std::uint8_t>(px_.size())};
  for (std::size_t i = 0; i < px_.size(); ++i) {
    img.pixels[i] = std::uint8_t(17 * std::lround(std::clamp(px_[i], 0.0f, 1.0f) * 15.0f));
  }
  return img;
}

}  // namespace folio::typeset
