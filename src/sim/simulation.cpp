#include "sim/simulation_probe.h"

#include <string>

#include "core/error.h"
#include "sim/book_sim.h"

namespace folio::sim {

namespace {

template <int QX, int QY>
std::unique_ptr<SimulationProbe> make(const SimParams& p) {
  if (p.precision == book::Precision::Double) return std::make_unique<BookSim<double, QX, QY>>(p);
  return std::make_unique<BookSim<float, QX, QY>>(p);
}

}  // namespace

std::unique_ptr<SimulationProbe> createSimulationProbe(const SimParams& p) {
  const int gx = p.grid_x, gy = p.grid_y;
  if (gx == 5 && gy == 4) return make<5, 4>(p);
  if (gx == 8 && gy == 6) return make<8, 6>(p);
  if (gx == 11 && gy == 8) return make<11, 8>(p);
  if (gx == 16 && gy == 12) return make<16, 12>(p);
  if (gx == 22 && gy == 16) return make<22, 16>(p);
  return nullptr;
}

std::unique_ptr<SimulationProbe> createSimulationProbe(const book::SceneSpec& spec) {
  auto sim = createSimulationProbe(deriveParams(spec));
  if (!sim) {
    std::string names;
    for (const auto& g : book::kBuiltInGrids)
      names += (names.empty() ? "" : ", ") + std::to_string(g[0]) + "x" + std::to_string(g[1]);
    throw InputError(spec.source, 0,
                     "grid " + std::to_string(spec.sim.grid_x) + "x" +
                         std::to_string(spec.sim.grid_y) + " is not built in (built in: " + names + ")");
  }
  return sim;
}

std::unique_ptr<Simulation> createSimulation(const SimParams& params) {
  return createSimulationProbe(params);
}

std::unique_ptr<Simulation> createSimulation(const book::SceneSpec& spec) {
  return createSimulationProbe(spec);
}

}  // namespace folio::sim
