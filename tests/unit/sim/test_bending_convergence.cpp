// The page's bending term is calibrated in physical units: on a sheet rolled isometrically into a
// cylinder of radius R its energy approaches (B/2) W H / R^2 as the grid is refined.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim/book_sim.h"

namespace folio::sim {
namespace {

template <int QX, int QY>
double relativeBendingError(double radius) {
  SimParams p;
  p.sheet = true;
  p.clamp = book::Clamp::None;
  p.width = 0.148;
  p.height = 0.21;
  p.grid_x = QX;
  p.grid_y = QY;
  p.bending_stiffness = p.bend3d = 3.3e-4;
  p.iso3d = 2e3;
  p.gravity = 0;      // bending alone
  p.air_damping = 0;
  BookSim<double, QX, QY> sim(p);
  // Nodes on the circle with chords equal to the grid spacing: no edge changes length.
  const double h = p.width / QX, phi = 2 * std::asin(h / (2 * radius));
  std::vector<double> q(sim.numPrimal());
  for (int i = 0; i <= QX; ++i)
    for (int j = 0; j <= QY; ++j) {
      const int n = BookSim<double, QX, QY>::pageIndex(i, j);
      const double a = i * phi;
      q[3 * n + 0] = radius * std::sin(a);
      q[3 * n + 1] = radius * (1 - std::cos(a));
      q[3 * n + 2] = j * p.height / QY;
    }
  sim.setFreeCoords(q.data());
  sim.freezeVelocities();  // inertia and damping terms vanish: E is the bending energy
  const double exact = 0.5 * p.bending_stiffness * p.width * p.height / (radius * radius);
  return sim.incrementalEnergy() / exact - 1.0;
}

TEST(BendingCalibration, CylinderEnergyConvergesToPlateEnergy) {
  const double r = 0.08;
  const double e[5] = {relativeBendingError<5, 4>(r), relativeBendingError<8, 6>(r),
                       relativeBendingError<11, 8>(r), relativeBendingError<16, 12>(r),
                       relativeBendingError<22, 16>(r)};
  const int qx[5] = {5, 8, 11, 16, 22};
  for (int k = 0; k < 5; ++k) std::printf("grid %2d quads across: relative error %+.4f\n", qx[k], e[k]);
  for (int k = 1; k < 5; ++k) EXPECT_LT(std::abs(e[k]), std::abs(e[k - 1]));
  // First order: the free edges' half cells carry no curvature term, so the error is about -1/QX.
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(e[k], -1.0 / qx[k], 0.35 / qx[k]);
  EXPECT_LT(std::abs(e[4]), 0.06);
}

}  // namespace
}  // namespace folio::sim
