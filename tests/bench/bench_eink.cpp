// E-ink CPU costs, printed as medians (not a test): the update policy per frame, damageRect per
// box, and the CPU dither reference over a 1404x1872 frame (what a software fallback would cost).
// Also the committed area per frame of a synthetic turn (a page-sized box sweeping across) as the
// policy decides it. Build and run:
//   cmake --build build/host --target bench_eink && build/host/tests/unit/eink/bench_eink
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "eink/eink.h"
#include "view/camera.h"

namespace {

using Clock = std::chrono::steady_clock;

double medianNs(int reps, int inner, const std::function<void()>& body) {
  std::vector<double> t(reps);
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    for (int i = 0; i < inner; ++i) body();
    t[r] = std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / inner;
  }
  std::nth_element(t.begin(), t.begin() + reps / 2, t.end());
  return t[reps / 2];
}

}  // namespace

int main() {
  using namespace folio;
  const int w = 1404, h = 1872;
  const view::Camera cam = view::Camera::fitBook(0.15f, 0.2f, float(w) / h, view::Camera::kDefaultElevationDeg);

  // A turn: the page's box rotates about the binding (X = 0) from the right block to the left.
  std::vector<Rect> turn;
  for (int f = 0; f <= 60; ++f) {
    const float a = 3.14159265f * f / 60.0f, c = std::cos(a), s = std::sin(a);
    const Eigen::Vector3f lo(std::min(0.0f, 0.15f * c), 0.0f, 0.0f), hi(std::max(0.0f, 0.15f * c), 0.15f * s + 0.01f, 0.2f);
    turn.push_back(eink::damageRect(lo, hi, cam.viewProjection(), w, h, {2, 8}));
  }

  eink::PolicyOptions po;
  po.width = w;
  po.height = h;
  volatile long long sink = 0;
  const double policy_ns = medianNs(21, 2000, [&] {
    static eink::UpdatePolicy p(po);
    static int f = 0;
    const eink::Update u = p.next({f % 70 < 61, turn[f % 61], f % 70 == 60, false});
    sink = sink + u.region.area();
    ++f;
  });
  const double damage_ns = medianNs(21, 2000, [&] {
    sink = sink + eink::damageRect({-0.01f, 0.0f, 0.0f}, {0.12f, 0.1f, 0.2f}, cam.viewProjection(), w, h).area();
  });
  std::vector<std::uint8_t> gray(w * h), out(w * h);
  for (int i = 0; i < w * h; ++i) gray[i] = static_cast<std::uint8_t>(i * 7 % 256);
  const double dither_ms = medianNs(7, 1, [&] {
    eink::ditherImage(gray.data(), w, h, w, eink::Levels::kGray16, out.data(), w);
  }) * 1e-6;

  eink::UpdatePolicy p(po);
  p.next({});  // the first full refresh
  std::vector<long long> areas;
  for (std::size_t f = 0; f < turn.size(); ++f) {
    const eink::Update u = p.next({true, turn[f], f + 1 == turn.size(), false});
    areas.push_back(u.draw ? u.region.area() : 0);
  }
  const eink::Update rest = p.next({});
  std::vector<long long> sorted = areas;
  std::sort(sorted.begin(), sorted.end());
  std::printf("eink bench at %dx%d\n", w, h);
  std::printf("  UpdatePolicy::next        %8.1f ns/frame (median)\n", policy_ns);
  std::printf("  damageRect                %8.1f ns/box (median)\n", damage_ns);
  std::printf("  ditherImage (CPU, 16 gray) %7.2f ms/frame (median)\n", dither_ms);
  std::printf("  synthetic turn, %zu fast frames: committed area median %.1f%%, max %.1f%% of the display; "
              "rest update %.1f%%\n",
              areas.size(), 100.0 * sorted[sorted.size() / 2] / (double(w) * h),
              100.0 * sorted.back() / (double(w) * h), 100.0 * rest.region.area() / (double(w) * h));
  return sink == 42 ? 1 : 0;
}
