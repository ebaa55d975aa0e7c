// BookMesh::update() timings on the sample book: the bundled turn gesture replayed through the
// gesture driver, one simulation step and one mesh update per 1/60 s frame, 600 frames. Prints
// the median and p90 update time with and without an active page, the vertex bytes a frame
// rewrites, and how many frames changed and how wide their damage box was. Not a test. Build and run:
//   cmake --build build/host --target bench_mesh && build/host/tests/unit/mesh/bench_mesh
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "book/book_file.h"
#include "input/gesture_driver.h"
#include "mesh/book_mesh.h"
#include "reader/turn_lifecycle.h"
#include "sim/simulation_probe.h"

namespace {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::size_t(q * double(v.size() - 1))];
}

}  // namespace

int main() {
  using namespace folio;
  const std::string dir = FOLIO_SOURCE_DIR;
  auto sim = sim::createSimulationProbe(book::loadSceneFile(dir + "/assets/sample/book.ini"));
  input::GestureDriver driver(*sim, input::GestureDriver::flatSpreadCamera(*sim, 1404.0f / 1872.0f));
  const auto events = input::loadGestureFile(dir + "/assets/sample/turn.gesture");
  mesh::BookMesh mesh(*sim);
  std::vector<double> with_page, without_page, bytes, damage_x;
  int changed_frames = 0;
  const double dt_ms = sim->params().dt * 1e3;
  std::size_t next = 0;
  reader::TurnLifecycle turns;
  for (int f = 0; f < 600; ++f) {
    while (next < events.size() && events[next].t_ms <= f * dt_ms) driver.apply(events[next++]);
    driver.follow();
    turns.step(*sim);
    const auto t0 = std::chrono::steady_clock::now();
    changed_frames += mesh.update(*sim);
    const auto t1 = std::chrono::steady_clock::now();
    const double us = std::chrono::duration<double, std::micro>(t1 - t0).count();
    (sim->hasActivePage() ? with_page : without_page).push_back(us);
    double b = 0;
    for (const auto& s : mesh.changedSpans()) b += double(s.count) * sizeof(mesh::Vertex);
    bytes.push_back(b);
    // Damage across the book (X extent of the changed box over the book's), for e-ink.
    const auto& d = mesh.changedBox();
    const auto& book = mesh.bookBox();
    damage_x.push_back(d.isEmpty() ? 0.0 : double(d.sizes()[0] / book.sizes()[0]));
  }
  std::printf("sample book: %d vertices (%zu bytes), %d indices, grid %dx%d, midline %d\n",
              mesh.vertexCount(), std::size_t(mesh.vertexCount()) * sizeof(mesh::Vertex), mesh.indexCount(),
              sim->gridX(), sim->gridY(), sim->midlineCount());
  std::printf("update() with active page:    %4zu frames, median %.1f us, p90 %.1f us\n", with_page.size(),
              percentile(with_page, 0.5), percentile(with_page, 0.9));
  std::printf("update() without active page: %4zu frames, median %.1f us, p90 %.1f us\n", without_page.size(),
              percentile(without_page, 0.5), percentile(without_page, 0.9));
  std::printf("vertex bytes rewritten per frame: median %.0f, max %.0f\n", percentile(bytes, 0.5),
              percentile(bytes, 1.0));
  std::vector<double> damaged;
  for (double x : damage_x)
    if (x > 0) damaged.push_back(x);
  std::printf("frames changed: %d of 600; damage X extent / book width on those: median %.2f, max %.2f\n",
              changed_frames, percentile(damaged, 0.5), percentile(damaged, 1.0));
  return 0;
}
