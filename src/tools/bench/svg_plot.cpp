#include "tools/bench/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace folio::bench {

namespace {

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else o += c;
  }
  return o;
}

bool usable(const PlotPoint& p) { return p.x > 0 && p.y > 0 && std::isfinite(p.x) && std::isfinite(p.y); }

}  // namespace

std::vector<int> paretoFront(const std::vector<PlotPoint>& points) {
  std::vector<int> front;
  for (int i = 0; i < int(points.size()); ++i) {
    if (!usable(points[i])) continue;
    bool dominated = false;
    for (int j = 0; j < int(points.size()) && !dominated; ++j) {
      if (j == i || !usable(points[j])) continue;
      const auto &a = points[j], &b = points[i];
      dominated = a.x <= b.x && a.y <= b.y && (a.x < b.x || a.y < b.y);
    }
    if (!dominated) front.push_back(i);
  }
  std::sort(front.begin(), front.end(), [&](int a, int b) { return points[a].x < points[b].x; });
  return front;
}

void writeLogLogSvg(const std::string& path, const std::string& title, const std::string& x_label,
                    const std::string& y_label, const std::vector<PlotPoint>& points) {
  double x0 = 1e300, x1 = 0, y0 = 1e300, y1 = 0;
  for (const auto& p : points)
    if (usable(p)) {
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
      y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    }
  if (x1 <= 0) x0 = 0.1, x1 = 10, y0 = 0.1, y1 = 10;
  // Whole decades around the data.
  const double lx0 = std::floor(std::log10(x0)), lx1 = std::max(lx0 + 1, std::ceil(std::log10(x1)));
  const double ly0 = std::floor(std::log10(y0)), ly1 = std::max(ly0 + 1, std::ceil(std::log10(y1)));
  const double W = 900, H = 600, L = 90, R = 30, T = 50, B = 70;
  auto px = [&](double x) { return L + (std::log10(x) - lx0) / (lx1 - lx0) * (W - L - R); };
  auto py = [&](double y) { return H - B - (std::log10(y) - ly0) / (ly1 - ly0) * (H - T - B); };

  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" viewBox=\"0 0 " << W << ' ' << H << "\" font-family=\"DejaVu Sans, sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << W / 2 << "\" y=\"28\" text-anchor=\"middle\" font-size=\"16\">" << escape(title) << "</text>\n";
  for (double d = lx0; d <= lx1 + 1e-9; ++d) {
    for (int m = 1; m < 10 && d + std::log10(m) <= lx1 + 1e-9; ++m) {
      const double x = px(std::pow(10.0, d) * m);
      s << "<line x1=\"" << x << "\" y1=\"" << T << "\" x2=\"" << x << "\" y2=\"" << H - B
        << "\" stroke=\"" << (m == 1 ? "#bbb" : "#eee") << "\"/>\n";
    }
    s << "<text x=\"" << px(std::pow(10.0, d)) << "\" y=\"" << H - B + 18 << "\" text-anchor=\"middle\">"
      << std::pow(10.0, d) << "</text>\n";
  }
  for (double d = ly0; d <= ly1 + 1e-9; ++d) {
    for (int m = 1; m < 10 && d + std::log10(m) <= ly1 + 1e-9; ++m) {
      const double y = py(std::pow(10.0, d) * m);
      s << "<line x1=\"" << L << "\" y1=\"" << y << "\" x2=\"" << W - R << "\" y2=\"" << y
        << "\" stroke=\"" << (m == 1 ? "#bbb" : "#eee") << "\"/>\n";
    }
    s << "<text x=\"" << L - 8 << "\" y=\"" << py(std::pow(10.0, d)) + 4 << "\" text-anchor=\"end\">"
      << std::pow(10.0, d) << "</text>\n";
  }
  s << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W - L - R << "\" height=\"" << H - T - B
    << "\" fill=\"none\" stroke=\"black\"/>\n"
    << "<text x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 25 << "\" text-anchor=\"middle\">" << escape(x_label) << "</text>\n"
    << "<text transform=\"translate(22 " << (T + H - B) / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
    << escape(y_label) << "</text>\n";
  const std::vector<int> front = paretoFront(points);
  if (front.size() > 1) {
    s << "<polyline fill=\"none\" stroke=\"#4a90d9\" stroke-dasharray=\"5 4\" points=\"";
    for (std::size_t k = 0; k < front.size(); ++k) {
      const auto& p = points[front[k]];
      if (k > 0) s << px(p.x) << ',' << py(points[front[k - 1]].y) << ' ';
      s << px(p.x) << ',' << py(p.y) << ' ';
    }
    s << "\"/>\n";
  }
  for (const auto& p : points) {
    if (!usable(p)) continue;
    s << "<circle cx=\"" << px(p.x) << "\" cy=\"" << py(p.y) << "\" r=\"" << (p.marked ? 7 : 4)
      << "\" fill=\"" << (p.marked ? "#d0021b" : "#333") << "\"/>\n"
      << "<text x=\"" << px(p.x) + 8 << "\" y=\"" << py(p.y) - 6 << "\" font-size=\"" << (p.marked ? 13 : 11)
      << "\"" << (p.marked ? " font-weight=\"bold\" fill=\"#d0021b\"" : "") << ">" << escape(p.label) << "</text>\n";
  }
  s << "<text x=\"" << W - R << "\" y=\"" << T - 8 << "\" text-anchor=\"end\" fill=\"#4a90d9\">"
    << "dashed: Pareto front; red: default configuration</text>\n</svg>\n";
  std::ofstream out(path);
  out << s.str();
  if (!out) throw std::runtime_error(path + ": cannot write the plot");
}

}  // namespace folio::bench
