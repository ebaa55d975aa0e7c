#pragma once
// A grayscale drawing surface for the typesetter: 1 = white paper, 0 = black ink, with
// antialiased lines, rectangles and polygons composited over what is there.
#include <cstdint>
#include <vector>

#include "image/image.h"

namespace folio::typeset {

struct Point {
  double x = 0, y = 0;
};

class Canvas {
 public:
  Canvas(int w, int h);
  int width() const { return w_; }
  int height() const { return h_; }

  // Blends gray `g` (0 black .. 1 white) into pixel (x, y) with coverage a in 0..1.
  void blend(int x, int y, double g, double a);
  void fillRect(double x0, double y0, double x1, double y1, double g);
  // A line of the given width with round caps; coverage from the distance to the segment.
  void line(Point a, Point b, double width, double g);
  void polyline(const std::vector<Point>& pts, double width, double g);
  // Even-odd fill, 4x4 samples a pixel.
  void fillPolygon(const std::vector<Point>& pts, double g);

  // 8-bit gray, quantized to 16 levels (what an e-ink panel shows; also compresses better).
  Image toImage() const;

 private:
  int w_, h_;
  std::vector<float> px_;
};

}  // namespace folio::typeset
