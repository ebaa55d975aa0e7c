// Every local gradient and Hessian of sim/terms.h against central finite differences (double).
#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "sim/terms.h"

namespace folio::sim {
namespace {

using Vx = Eigen::VectorXd;
using Mx = Eigen::MatrixXd;

// Central differences of a scalar function of a flat vector.
Vx fdGradient(const std::function<double(const Vx&)>& f, const Vx& x, double h = 1e-6) {
  Vx g(x.size());
  for (int i = 0; i < x.size(); ++i) {
    Vx a = x, b = x;
    a[i] += h;
    b[i] -= h;
    g[i] = (f(a) - f(b)) / (2 * h);
  }
  return g;
}

Mx fdJacobian(const std::function<Vx(const Vx&)>& f, const Vx& x, double h = 1e-6) {
  const Vx f0 = f(x);
  Mx j(f0.size(), x.size());
  for (int i = 0; i < x.size(); ++i) {
    Vx a = x, b = x;
    a[i] += h;
    b[i] -= h;
    j.col(i) = (f(a) - f(b)) / (2 * h);
  }
  return j;
}

double relErr(const Mx& a, const Mx& b) { return (a - b).norm() / std::max(1.0, b.norm()); }

class TermsTest : public ::testing::Test {
 protected:
  std::mt19937 rng{12345};
  Vx random(int n, double scale = 1.0) {
    std::uniform_real_distribution<double> u(-scale, scale);
    Vx v(n);
    for (int i = 0; i < n; ++i) v[i] = u(rng);
    return v;
  }
};

TEST_F(TermsTest, UnitBilinear3DCosineAndGeneralMatrix) {
  for (int trial = 0; trial < 20; ++trial) {
    Mat<double, 3> m = trial % 2 ? Mat<double, 3>::Identity() : Mat<double, 3>(random(9).data());
    const Vx x0 = random(6);
    auto f = [&](const Vx& x) {
      return UnitBilinear<double, 3>::eval(x.head<3>(), x.tail<3>(), m, false).value;
    };
    auto grad = [&](const Vx& x) {
      const auto r = UnitBilinear<double, 3>::eval(x.head<3>(), x.tail<3>(), m, false);
      Vx g(6);
      g << r.g1, r.g2;
      return g;
    };
    const auto r = UnitBilinear<double, 3>::eval(x0.head<3>(), x0.tail<3>(), m, true);
    Mx h(6, 6);
    h << r.h11, r.h12, r.h12.transpose(), r.h22;
    EXPECT_LT(relErr(grad(x0), fdGradient(f, x0)), 1e-7);
    EXPECT_LT(relErr(h, fdJacobian(grad, x0)), 1e-6);
  }
}

// The identity overloads (the cosine, what VertexCosine uses) are the general term with M = I: the
// same value, derivatives and Hessian bit for bit on edges with no zero component, float and
// double.
template <class S>
void expectIdentityOverloadMatches(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.1, 2.0), sign(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    Vec<S, 3> e1, e2;
    for (int i = 0; i < 3; ++i) {
      e1[i] = S(u(rng) * (sign(rng) < 0 ? -1 : 1));
      e2[i] = S(u(rng) * (sign(rng) < 0 ? -1 : 1));
    }
    const auto g = UnitBilinear<S, 3>::eval(e1, e2, Mat<S, 3>::Identity(), true);
    const auto i = UnitBilinear<S, 3>::eval(e1, e2, true);
    ASSERT_EQ(g.value, i.value);
    const Mat<S, 3> id = Mat<S, 3>::Identity();
    const S general = UnitBilinear<S, 3>::valueOf(e1, e2, id);
    const S identity = UnitBilinear<S, 3>::valueOf(e1, e2);
    ASSERT_EQ(general, identity);  // (valueOf and eval may round apart where FMA contracts)
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(g.g1[k], i.g1[k]);
      ASSERT_EQ(g.g2[k], i.g2[k]);
      for (int l = 0; l < 3; ++l) {
        ASSERT_EQ(g.h11(k, l), i.h11(k, l));
        ASSERT_EQ(g.h12(k, l), i.h12(k, l));
        ASSERT_EQ(g.h22(k, l), i.h22(k, l));
      }
    }
  }
}

TEST_F(TermsTest, UnitBilinearIdentityOverloadIsTheGeneralTermWithTheIdentity) {
  std::mt19937 gen(11);
  expectIdentityOverloadMatches<float>(gen);
  expectIdentityOverloadMatches<double>(gen);
}

TEST_F(TermsTest, DogRowInnerAndBoundary) {
  // Rows of both kinds: inner (2,1,3,2), (3,2,3,4), (3,4,1,4) and boundary (1,3,2,3).
  const int rows[4][4] = {{2, 1, 3, 2}, {3, 2, 3, 4}, {3, 4, 1, 4}, {1, 3, 2, 3}};
  for (int trial = 0; trial < 12; ++trial) {
    // A perturbed star around the origin so no edge is degenerate.
    Vx x0(15);
    const double base[15] = {0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0};
    for (int i = 0; i < 15; ++i) x0[i] = base[i];
    x0 += random(15, 0.3);
    const int* r = rows[trial % 4];
    auto star = [](const Vx& x, Vec<double, 3>* s) {
      for (int k = 0; k < 5; ++k) s[k] = x.segment<3>(3 * k);
    };
    auto f = [&](const Vx& x) {
      Vec<double, 3> s[5];
      star(x, s);
      return DogRow<double>::eval(s, r[0], r[1], r[2], r[3], false).value;
    };
    auto grad = [&](const Vx& x) {
      Vec<double, 3> s[5];
      star(x, s);
      const auto t = DogRow<double>::eval(s, r[0], r[1], r[2], r[3], false);
      Vx g(15);
      for (int k = 0; k < 5; ++k) g.segment<3>(3 * k) = t.grad[k];
      return g;
    };
    Vec<double, 3> s[5];
    star(x0, s);
    const auto t = DogRow<double>::eval(s, r[0], r[1], r[2], r[3], true);
    Mx h(15, 15);
    for (int a = 0; a < 5; ++a)
      for (int b = 0; b < 5; ++b) h.block<3, 3>(3 * a, 3 * b) = t.hess[a][b];
    EXPECT_LT(relErr(grad(x0), fdGradient(f, x0)), 1e-7) << "row " << trial % 4;
    EXPECT_LT(relErr(h, fdJacobian(grad, x0)), 1e-6) << "row " << trial % 4;
    EXPECT_LT((h - h.transpose()).norm(), 1e-12);
  }
}

TEST_F(TermsTest, DogRowVanishesOnFlatAndCylindricalGrids) {
  // An orthogonal grid bent into a cylinder along x satisfies every angle equality.
  auto p = [](double u, double v) {
    const double r = 2.0;
    return Vec<double, 3>(r * std::sin(u / r), r * (1 - std::cos(u / r)), v);
  };
  Vec<double, 3> star[5] = {p(0, 0), p(0.3, 0), p(0, 0.5), p(-0.3, 0), p(0, -0.5)};
  EXPECT_NEAR(DogRow<double>::eval(star, 2, 1, 3, 2, false).value, 0.0, 1e-14);
  EXPECT_NEAR(DogRow<double>::eval(star, 3, 2, 3, 4, false).value, 0.0, 1e-14);
  // A sheared star does not.
  star[1] = Vec<double, 3>(0.3, 0.0, 0.1);
  EXPECT_GT(std::abs(DogRow<double>::eval(star, 2, 1, 3, 2, false).value), 1e-3);
}

TEST_F(TermsTest, IsoEdge) {
  for (int trial = 0; trial < 10; ++trial) {
    const Vx e0 = random(3);
    const double l0 = 0.7, w = 3.0;
    auto f = [&](const Vx& e) { return IsoEdge<double>::eval(e, l0, w).energy; };
    auto grad = [&](const Vx& e) -> Vx { return IsoEdge<double>::eval(e, l0, w).grad_e; };
    EXPECT_LT(relErr(grad(e0), fdGradient(f, e0)), 1e-7);
    EXPECT_LT(relErr(IsoEdge<double>::eval(e0, l0, w).hess_e, fdJacobian(grad, e0)), 1e-6);
  }
}

TEST_F(TermsTest, GrabTermSpringAndSlidingPull) {
  const double w = 2.0;
  for (int trial = 0; trial < 20; ++trial) {
    const Vx d0 = random(3, 0.1);
    // Both sides of the reach: the spring (reach past |d|), the sliding pull (reach short of
    // it), and no bound (reach 0).
    const double reach = trial % 3 == 0 ? 0.0 : (trial % 3 == 1 ? 2.0 * d0.norm() : 0.5 * d0.norm());
    auto f = [&](const Vx& d) { return GrabTerm<double>::eval(d, w, reach).energy; };
    auto grad = [&](const Vx& d) -> Vx { return GrabTerm<double>::eval(d, w, reach).grad; };
    EXPECT_LT(relErr(grad(d0), fdGradient(f, d0)), 1e-7) << "reach " << reach;
    EXPECT_LT(relErr(GrabTerm<double>::eval(d0, w, reach).hess, fdJacobian(grad, d0)), 1e-6);
    if (trial % 3 == 2) {
      // Sliding: the pull is 2 w reach whatever the distance, and nothing resists along it.
      const Eigen::Vector3d d3(d0[0], d0[1], d0[2]), u = d3.normalized();
      const GrabTerm<double> t = GrabTerm<double>::eval(d3, w, reach);
      EXPECT_NEAR(t.grad.norm(), 2 * w * reach, 1e-12);
      EXPECT_NEAR(u.dot(t.hess * u), 0.0, 1e-12);
    }
  }
  // Continuous at the reach (value and pull).
  const Eigen::Vector3d d = Eigen::Vector3d::Constant(0.03);
  const double r = d.norm();
  const GrabTerm<double> in = GrabTerm<double>::eval(d * (1 - 1e-9), w, r);
  const GrabTerm<double> out = GrabTerm<double>::eval(d * (1 + 1e-9), w, r);
  EXPECT_NEAR(in.energy, out.energy, 1e-9);
  EXPECT_NEAR(in.grad.norm(), out.grad.norm(), 1e-8);
}

TEST_F(TermsTest, GlueSide) {
  for (int trial = 0; trial < 10; ++trial) {
    Vx x0(8);
    x0 << -0.5, 0, 0.5, 0, -0.5, 0, -0.8, 0.9;
    x0 += random(8, 0.2);
    const double w = 2.5;
    auto pts = [](const Vx& x, int k) { return Vec<double, 2>(x.segment<2>(2 * k)); };
    auto f = [&](const Vx& x) {
      return GlueSide<double>::eval(pts(x, 0), pts(x, 1), pts(x, 2), pts(x, 3), w, false).energy;
    };
    auto grad = [&](const Vx& x) {
      const auto t = GlueSide<double>::eval(pts(x, 0), pts(x, 1), pts(x, 2), pts(x, 3), w, false);
      Vx g(8);
      for (int k = 0; k < 4; ++k) g.segment<2>(2 * k) = t.grad[k];
      return g;
    };
    const auto t = GlueSide<double>::eval(pts(x0, 0), pts(x0, 1), pts(x0, 2), pts(x0, 3), w, true);
    Mx h(8, 8);
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) h.block<2, 2>(2 * a, 2 * b) = t.hess[a][b];
    EXPECT_LT(relErr(grad(x0), fdGradient(f, x0)), 1e-7);
    EXPECT_LT(relErr(h, fdJacobian(grad, x0)), 1e-6);
  }
  // Upright leaves (d along the binding normal) cost nothing.
  const auto up = GlueSide<double>::eval({-1, 0}, {1, 0}, {-1, 0}, {-1, 2}, 1.0, false);
  EXPECT_NEAR(up.alignment, 1.0, 1e-15);
  EXPECT_NEAR(up.energy, 0.0, 1e-15);
}

}  // namespace
}  // namespace folio::sim
