// The page's bending term is calibrated in physical units: on a sheet bent isometrically (the
// continuum map of the flat sheet onto a cylinder, sampled at the grid nodes) its energy approaches
// the plate energy (B/2) int k^2 dA, and it does so at second order in the grid spacing. The free
// edges' half cells must carry curvature too: without them the error is -1/QX (first order).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "sim/book_sim.h"

namespace folio::sim {
namespace {

constexpr double kW = 0.148, kH = 0.21, kB = 3.3e-4;

// A curve of arc length `length` with tangent angle theta(s) = k0 s + k1 s^2 / 2 (curvature
// k0 + k1 s), by composite Simpson on cos/sin theta: the independent, isometric placement.
struct Curve {
  double k0, k1;
  double theta(double s) const { return k0 * s + 0.5 * k1 * s * s; }
  void at(double s, double& x, double& y) const {
    const int n = 2000;  // even
    const double d = s / n;
    double sx = 0, sy = 0;
    for (int k = 0; k <= n; ++k) {
      const double w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
      sx += w * std::cos(theta(k * d));
      sy += w * std::sin(theta(k * d));
    }
    x = sx * d / 3;
    y = sy * d / 3;
  }
  // int_0^L k(s)^2 ds
  double curvatureSquared(double length) const {
    const double L = length;
    return k0 * k0 * L + k0 * k1 * L * L + k1 * k1 * L * L * L / 3;
  }
};

// Relative error of the sheet's bending energy against (B/2) * int k^2 dA. along_x: the sheet
// bends across its width (generators along z, the free edges i = 0, QX carry the curvature);
// otherwise across its height (the edges j = 0, QY). chords: nodes on a circle with chords equal
// to the grid spacing (a discrete isometry of the net; only for a constant curvature).
template <int QX, int QY>
double relativeBendingError(const Curve& curve, bool along_x, bool chords = false) {
  SimParams p;
  p.sheet = true;
  p.clamp = book::Clamp::None;
  p.width = kW;
  p.height = kH;
  p.grid_x = QX;
  p.grid_y = QY;
  p.bending_stiffness = p.bend3d = kB;
  // Bending alone: the sampled continuum isometry shortens the chords by O(h^2), which the
  // membrane term would charge; inertia, damping and gravity vanish below.
  p.iso3d = 0;
  p.gravity = 0;
  p.air_damping = 0;
  BookSim<double, QX, QY> sim(p);
  const int nb = along_x ? QX : QY;          // cells along the bent direction
  const double len = along_x ? kW : kH, other = along_x ? kH : kW;
  const double h = len / nb;
  std::vector<double> bx(nb + 1), by(nb + 1);
  for (int k = 0; k <= nb; ++k) {
    if (chords) {
      const double r = 1 / curve.k0, phi = 2 * std::asin(h / (2 * r));
      bx[k] = r * std::sin(k * phi);
      by[k] = r * (1 - std::cos(k * phi));
    } else {
      curve.at(k * h, bx[k], by[k]);
    }
  }
  std::vector<double> q(sim.numPrimal());
  for (int i = 0; i <= QX; ++i)
    for (int j = 0; j <= QY; ++j) {
      const int n = BookSim<double, QX, QY>::pageIndex(i, j);
      const int k = along_x ? i : j;
      const double straight = along_x ? j * kH / QY : i * kW / QX;
      // along x: (x, y) is the bent profile, z the straight generator; along z: the profile in
      // (z, y), the generator along x.
      q[3 * n + 0] = along_x ? bx[k] : straight;
      q[3 * n + 1] = by[k];
      q[3 * n + 2] = along_x ? straight : bx[k];
    }
  sim.setFreeCoords(q.data());
  sim.freezeVelocities();  // inertia and damping terms vanish: E is the bending energy
  const double exact = 0.5 * kB * other * curve.curvatureSquared(len);
  return sim.incrementalEnergy() / exact - 1.0;
}

using ErrorFn = std::function<double(const Curve&, bool, bool)>;

struct Grid {
  int qx, qy;
  ErrorFn fn;
};

const Grid kGrids[5] = {
    {5, 4, relativeBendingError<5, 4>},     {8, 6, relativeBendingError<8, 6>},
    {11, 8, relativeBendingError<11, 8>},   {16, 12, relativeBendingError<16, 12>},
    {22, 16, relativeBendingError<22, 16>},
};

// Runs the five grids, prints the errors and the observed orders, and asserts second order:
// between consecutive grids the error falls like h^2 (order 2 +- 0.4; the old first-order
// -1/QX behaviour shows order ~1), and |e| / (h k)^2 stays below cmax (kmax the largest
// curvature; the old stencil gave 1.5 on the coarsest grid and grew like 1/h).
void expectSecondOrder(const char* what, const Curve& curve, bool along_x, double kmax,
                       double cmax) {
  double e[5], hs[5];
  for (int g = 0; g < 5; ++g) {
    e[g] = kGrids[g].fn(curve, along_x, false);
    hs[g] = along_x ? kW / kGrids[g].qx : kH / kGrids[g].qy;
  }
  for (int g = 0; g < 5; ++g) {
    const double order =
        g == 0 ? 0.0 : std::log(std::abs(e[g - 1] / e[g])) / std::log(hs[g - 1] / hs[g]);
    const double c = std::abs(e[g]) / ((hs[g] * kmax) * (hs[g] * kmax));
    std::printf("%s grid %2dx%-2d h %.4f m: relative error %+.3e  order %.2f  |e|/(h k)^2 %.3f\n",
                what, kGrids[g].qx, kGrids[g].qy, hs[g], e[g], order, c);
    EXPECT_LT(c, cmax) << what << " grid " << kGrids[g].qx;
    if (g > 0) {
      EXPECT_NEAR(order, 2.0, 0.4) << what << " grid " << kGrids[g - 1].qx << " -> " << kGrids[g].qx;
      EXPECT_GT(std::abs(e[g - 1] / e[g]), 1.6) << what;  // ~ (h ratio)^2, 2.0-2.6 here
    }
  }
  EXPECT_LT(std::abs(e[4]), 0.01) << what;
}

TEST(BendingCalibration, CylinderAcrossTheWidthConvergesAtSecondOrder) {
  const double r = 0.08;
  // Sampled arcs: each second difference is (1 - (h/R)^2/12) / R, so e -> -(h/R)^2 / 6.
  expectSecondOrder("cylinder x, R 80 mm:", Curve{1 / r, 0}, true, 1 / r, 0.25);
}

TEST(BendingCalibration, CylinderAcrossTheHeightConvergesAtSecondOrder) {
  const double r = 0.15;
  expectSecondOrder("cylinder z, R 150 mm:", Curve{1 / r, 0}, false, 1 / r, 0.25);
}

TEST(BendingCalibration, VaryingCurvatureConvergesAtSecondOrder) {
  // Curvature from 2 to 14 1/m across the width: the edges' curvature differs from the inner
  // columns', so the boundary term's own accuracy shows.
  const Curve c{2.0, 12.0 / kW};
  expectSecondOrder("k(s) = 2 + 81 s:", c, true, 14.0, 0.6);
}

TEST(BendingCalibration, EqualChordRollIsExact) {
  // Nodes on a circle with chords equal to the grid spacing (no edge changes length): every
  // second difference is exactly 1/R, so the energy is (B/2) W H / R^2 to rounding; the old
  // stencil without the free-edge term gave exactly -1/QX here.
  const double r = 0.08;
  for (const Grid& g : kGrids) {
    const double e = g.fn(Curve{1 / r, 0}, true, true);
    std::printf("equal chords grid %2dx%-2d: relative error %+.3e\n", g.qx, g.qy, e);
    EXPECT_LT(std::abs(e), 1e-9) << g.qx;
  }
}

}  // namespace
}  // namespace folio::sim
