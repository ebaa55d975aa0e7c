#pragma once
// A pixel rectangle: the changed area of a frame (damage) and what e-ink and KMS commit.
// Origin at the top-left of the display, x right, y down; empty when w or h <= 0.
#include <algorithm>

namespace folio {

struct Rect {
  int x = 0, y = 0, w = 0, h = 0;

  bool empty() const { return w <= 0 || h <= 0; }
  int right() const { return x + w; }   // one past the last column
  int bottom() const { return y + h; }  // one past the last row
  long long area() const { return empty() ? 0 : static_cast<long long>(w) * h; }

  // The smallest rectangle holding both (an empty one adds nothing).
  Rect united(const Rect& o) const {
    if (empty()) return o;
    if (o.empty()) return *this;
    const int x0 = std::min(x, o.x), y0 = std::min(y, o.y);
    return {x0, y0, std::max(right(), o.right()) - x0, std::max(bottom(), o.bottom()) - y0};
  }
  Rect intersected(const Rect& o) const {
    const int x0 = std::max(x, o.x), y0 = std::max(y, o.y);
    const int x1 = std::min(right(), o.right()), y1 = std::min(bottom(), o.bottom());
    if (x1 <= x0 || y1 <= y0) return {};
    return {x0, y0, x1 - x0, y1 - y0};
  }
  bool operator==(const Rect&) const = default;
};

}  // namespace folio
