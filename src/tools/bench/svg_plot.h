#pragma once
// A log-log scatter plot as a standalone SVG: one labelled point per configuration, the marked one
// (the default configuration) drawn larger and in another colour, the Pareto front as a step line.
#include <string>
#include <vector>

namespace folio::bench {

struct PlotPoint {
  double x = 0, y = 0;  // both > 0 (log axes); others are left out and listed in the caption
  std::string label;
  bool marked = false;
};

// Throws std::runtime_error naming the file when it cannot be written.
void writeLogLogSvg(const std::string& path, const std::string& title, const std::string& x_label,
                    const std::string& y_label, const std::vector<PlotPoint>& points);

// Indices of the points on the lower-left Pareto front (no other point is both faster and at
// most as wrong), sorted by x.
std::vector<int> paretoFront(const std::vector<PlotPoint>& points);

}  // namespace folio::bench
