#pragma once
// Local math of every constraint and potential: value, gradient and Hessian with respect to the
// few node coordinates a term touches. The assembler (system.h) scatters them into the KKT
// matrix. All functions are templates on the scalar type and allocate nothing.
#include <Eigen/Core>
#include <cmath>

namespace folio::sim {

template <class S, int D>
using Vec = Eigen::Matrix<S, D, 1>;
template <class S, int D>
using Mat = Eigen::Matrix<S, D, D>;

// f(e1, e2) = unit(e1)^T M unit(e2), for a constant matrix M (identity: the cosine of the angle
// between two edges; a 90-degree rotation in 2D: the sine). Derivatives with respect to e1, e2.
template <class S, int D>
struct UnitBilinear {
  S value;
  Vec<S, D> g1, g2;          // df/de1, df/de2
  Mat<S, D> h11, h12, h22;   // d2f/de1de1, d2f/de1de2, d2f/de2de2

  // The value alone, as eval computes it (the line search needs no derivatives).
  static S valueOf(const Vec<S, D>& e1, const Vec<S, D>& e2, const Mat<S, D>& m) {
    const Vec<S, D> u1 = e1 / e1.norm(), u2 = e2 / e2.norm();
    const Vec<S, D> mu2 = m * u2;
    return u1.dot(mu2);
  }

  static UnitBilinear eval(const Vec<S, D>& e1, const Vec<S, D>& e2, const Mat<S, D>& m,
                           bool want_hessian) {
    UnitBilinear r;
    const S r1 = e1.norm(), r2 = e2.norm();
    const Vec<S, D> u1 = e1 / r1, u2 = e2 / r2;
    const Vec<S, D> mu2 = m * u2, mtu1 = m.transpose() * u1;
    r.value = u1.dot(mu2);
    r.g1 = (mu2 - r.value * u1) / r1;
    r.g2 = (mtu1 - r.value * u2) / r2;
    if (want_hessian) {
      const Mat<S, D> id = Mat<S, D>::Identity();
      const Mat<S, D> p1 = id - u1 * u1.transpose(), p2 = id - u2 * u2.transpose();
      r.h11 = -(u1 * r.g1.transpose() + r.g1 * u1.transpose() + (r.value / r1) * p1) / r1;
      r.h22 = -(u2 * r.g2.transpose() + r.g2 * u2.transpose() + (r.value / r2) * p2) / r2;
      r.h12 = (m * p2 / r2 - u1 * r.g2.transpose()) / r1;
    }
    return r;
  }

  // M = identity (the cosine): the same formulas without the products by M (for finite nonzero
  // components M u = u exactly; only the sign of a zero can differ).
  static S valueOf(const Vec<S, D>& e1, const Vec<S, D>& e2) {
    const Vec<S, D> u1 = e1 / e1.norm(), u2 = e2 / e2.norm();
    return u1.dot(u2);
  }

  static UnitBilinear eval(const Vec<S, D>& e1, const Vec<S, D>& e2, bool want_hessian) {
    UnitBilinear r;
    const S r1 = e1.norm(), r2 = e2.norm();
    const Vec<S, D> u1 = e1 / r1, u2 = e2 / r2;
    r.value = u1.dot(u2);
    r.g1 = (u2 - r.value * u1) / r1;
    r.g2 = (u1 - r.value * u2) / r2;
    if (want_hessian) {
      const Mat<S, D> id = Mat<S, D>::Identity();
      const Mat<S, D> p1 = id - u1 * u1.transpose(), p2 = id - u2 * u2.transpose();
      r.h11 = -(u1 * r.g1.transpose() + r.g1 * u1.transpose() + (r.value / r1) * p1) / r1;
      r.h22 = -(u2 * r.g2.transpose() + r.g2 * u2.transpose() + (r.value / r2) * p2) / r2;
      r.h12 = (p2 / r2 - u1 * r.g2.transpose()) / r1;
    }
    return r;
  }
};

// Cosine of the angle at p between edges to a and b: c = unit(p - a) . unit(p - b), with its
// gradient and Hessian over the three points (p, a, b), each block D x D.
template <class S, int D>
struct VertexCosine {
  S value;
  Vec<S, D> grad[3];     // p, a, b
  Mat<S, D> hess[3][3];  // [row point][col point]

  static S valueOf(const Vec<S, D>& p, const Vec<S, D>& a, const Vec<S, D>& b) {
    return UnitBilinear<S, D>::valueOf(p - a, p - b);
  }

  static VertexCosine eval(const Vec<S, D>& p, const Vec<S, D>& a, const Vec<S, D>& b,
                           bool want_hessian) {
    VertexCosine c;
    const auto f = UnitBilinear<S, D>::eval(p - a, p - b, want_hessian);
    c.value = f.value;
    // e1 = p - a, e2 = p - b: d/dp = g1 + g2, d/da = -g1, d/db = -g2.
    c.grad[0] = f.g1 + f.g2;
    c.grad[1] = -f.g1;
    c.grad[2] = -f.g2;
    if (want_hessian) {
      const Mat<S, D> h21 = f.h12.transpose();
      c.hess[0][0] = f.h11 + f.h12 + h21 + f.h22;
      c.hess[0][1] = -(f.h11 + h21);
      c.hess[0][2] = -(f.h12 + f.h22);
      c.hess[1][1] = f.h11;
      c.hess[1][2] = f.h12;
      c.hess[2][2] = f.h22;
      c.hess[1][0] = c.hess[0][1].transpose();
      c.hess[2][0] = c.hess[0][2].transpose();
      c.hess[2][1] = c.hess[1][2].transpose();
    }
    return c;
  }
};

// A DOG angle-equality row: cos(angle(p; a, b)) - cos(angle(p; c, d)). Points are given as
// indices into a local star (0 = centre, 1..4 = neighbours); the row touches at most 5 points.
template <class S>
struct DogRow {
  static constexpr int kStar = 5;
  S value;
  Vec<S, 3> grad[kStar];
  Mat<S, 3> hess[kStar][kStar];

  static S valueOf(const Vec<S, 3>* star, int a, int b, int c, int d) {
    return VertexCosine<S, 3>::valueOf(star[0], star[a], star[b]) -
           VertexCosine<S, 3>::valueOf(star[0], star[c], star[d]);
  }

  // star[0] is the centre. (a, b) and (c, d) index the neighbours of the two angles.
  static DogRow eval(const Vec<S, 3>* star, int a, int b, int c, int d, bool want_hessian) {
    return fromCosines(VertexCosine<S, 3>::eval(star[0], star[a], star[b], want_hessian),
                       VertexCosine<S, 3>::eval(star[0], star[c], star[d], want_hessian), a, b, c,
                       d, want_hessian);
  }

  // The row from its two angles' cosines, c1 at (a, b) and c2 at (c, d) (a vertex's three rows
  // share four angles: the assembly evaluates each once).
  static DogRow fromCosines(const VertexCosine<S, 3>& c1, const VertexCosine<S, 3>& c2, int a,
                            int b, int c, int d, bool want_hessian) {
    DogRow r;
    for (int i = 0; i < kStar; ++i) {
      r.grad[i].setZero();
      if (want_hessian)
        for (int j = 0; j < kStar; ++j) r.hess[i][j].setZero();
    }
    r.value = c1.value - c2.value;
    const int i1[3] = {0, a, b}, i2[3] = {0, c, d};
    for (int i = 0; i < 3; ++i) {
      r.grad[i1[i]] += c1.grad[i];
      r.grad[i2[i]] -= c2.grad[i];
    }
    if (want_hessian)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          r.hess[i1[i]][i1[j]] += c1.hess[i][j];
          r.hess[i2[i]][i2[j]] -= c2.hess[i][j];
        }
    return r;
  }
};

// Squared-length difference of an edge: |xi - xj|^2 - l0^2 (the 2D length constraint and the
// core of the 3D isometry potential). Gradient with respect to e = xi - xj is 2e; Hessian 2I.
template <class S, int D>
inline S squaredLengthDefect(const Vec<S, D>& e, S l0) {
  return e.squaredNorm() - l0 * l0;
}

// Isometry potential of one edge: w (|e|^2 - l0^2)^2 with e = xi - xj.
// Gradient over e: 4 w s e; Hessian over e: 4 w (2 e e^T + s I); xi gets +, xj gets -.
template <class S>
struct IsoEdge {
  S energy;
  Vec<S, 3> grad_e;
  Mat<S, 3> hess_e;
  // project: drop the negative part of the Hessian (s < 0, a compressed edge), which keeps the
  // Newton matrix positive semi-definite; the exact Hessian otherwise.
  static IsoEdge eval(const Vec<S, 3>& e, S l0, S w, bool project = false) {
    IsoEdge r;
    const S s = squaredLengthDefect<S, 3>(e, l0);
    r.energy = w * s * s;
    r.grad_e = (4 * w * s) * e;
    const S sh = project && s < 0 ? S(0) : s;
    r.hess_e = (4 * w) * (2 * e * e.transpose() + sh * Mat<S, 3>::Identity());
    return r;
  }
};

// The reader's grab: a spring w |d|^2 (d = node - target) up to the reach r, beyond it the pull
// of a finger sliding on paper, a constant force 2 w r along d (energy w r (2 |d| - r), the Huber
// function: continuous in value and gradient). r <= 0: the spring at any distance. Beyond r the
// Hessian is 2 w r / |d| (I - u u^T), u = d / |d|: positive semi-definite, stiff only across the
// pull.
template <class S>
struct GrabTerm {
  S energy;
  Vec<S, 3> grad;
  Mat<S, 3> hess;
  static GrabTerm eval(const Vec<S, 3>& d, S w, S reach) {
    GrabTerm t;
    const S len = d.norm();
    if (!(reach > S(0)) || len <= reach) {
      t.energy = w * d.squaredNorm();
      t.grad = 2 * w * d;
      t.hess = 2 * w * Mat<S, 3>::Identity();
    } else {
      const Vec<S, 3> u = d / len;
      t.energy = w * reach * (2 * len - reach);
      t.grad = (2 * w * reach) * u;
      t.hess = (2 * w * reach / len) * (Mat<S, 3>::Identity() - u * u.transpose());
    }
    return t;
  }
};

// Glue at the binding (seed Eq. 11): w (<n, d> - 1)^2 where n is the normal of the binding edge
// t = b2 - b1 rotated by +90 degrees and d = unit(outer - binding node). <n, d> equals the 2D cross
// product of unit(t) and d, i.e. UnitBilinear with M = [[0, 1], [-1, 0]].
// Points: 0 = b1, 1 = b2, 2 = binding node of this side (b1 or b2), 3 = its outer neighbour.
template <class S>
struct GlueSide {
  S energy;
  S alignment;           // <n, d>, 1 when the block leaves the binding upright
  Vec<S, 2> grad[4];
  Mat<S, 2> hess[4][4];

  // project: Gauss-Newton Hessian 2w g g^T (positive semi-definite) instead of the exact one.
  static GlueSide eval(const Vec<S, 2>& b1, const Vec<S, 2>& b2, const Vec<S, 2>& node,
                       const Vec<S, 2>& outer, S w, bool want_hessian, bool project = false) {
    GlueSide r;
    Mat<S, 2> rot;
    rot << 0, 1, -1, 0;
    const auto f = UnitBilinear<S, 2>::eval(b2 - b1, outer - node, rot, want_hessian);
    r.alignment = f.value;
    const S k = f.value - 1;
    r.energy = w * k * k;
    // e1 = b2 - b1 (point 1 +, point 0 -), e2 = outer - node (point 3 +, point 2 -).
    Vec<S, 2> ge[2] = {f.g1, f.g2};
    const int pt[2][2] = {{1, 0}, {3, 2}};  // (plus, minus) point of each edge
    for (auto& g : r.grad) g.setZero();
    for (int e = 0; e < 2; ++e) {
      r.grad[pt[e][0]] += 2 * w * k * ge[e];
      r.grad[pt[e][1]] -= 2 * w * k * ge[e];
    }
    if (want_hessian) {
      for (auto& row : r.hess)
        for (auto& h : row) h.setZero();
      // d2E/de_a de_b = 2w (g_a g_b^T + k h_ab)
      const Mat<S, 2> hab[2][2] = {{f.h11, f.h12}, {f.h12.transpose(), f.h22}};
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) {
          const S kk = project ? S(0) : k;
          const Mat<S, 2> h = 2 * w * (ge[a] * ge[b].transpose() + kk * hab[a][b]);
          for (int sa = 0; sa < 2; ++sa)
            for (int sb = 0; sb < 2; ++sb) {
              const S sign = (sa == sb) ? S(1) : S(-1);
              r.hess[pt[a][sa]][pt[b][sb]] += sign * h;
            }
        }
    }
    return r;
  }
};

}  // namespace folio::sim
