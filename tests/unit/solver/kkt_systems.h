#pragma once
// Test systems for the solver: random quasi-definite KKT matrices and a KKT system shaped like a
// DOG page (quad grid, angle constraints on 5-point stars, a 2D binding polyline). Values are in
// double; each off-diagonal pair is listed once.
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <random>
#include <vector>

#include "solver/kkt_pattern.h"
#include "solver/skyline_ldlt.h"
#include "solver/supernodal_ldlt.h"

namespace folio::solver::test {

struct Entry {
  int i, j;
  double v;
};

struct KktSystem {
  KktPattern pattern;
  std::vector<Entry> entries;  // also the pattern (explicit zeros included)

  int numConstraints() const { return pattern.n - pattern.num_primal; }

  void add(int i, int j, double v) {
    entries.push_back({i, j, v});
    pattern.entries.emplace_back(i, j);
  }

  Eigen::MatrixXd dense() const {
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(pattern.n, pattern.n);
    for (const Entry& e : entries) {
      a(e.i, e.j) += e.v;
      if (e.i != e.j) a(e.j, e.i) += e.v;
    }
    return a;
  }

  template <class Solver>  // SkylineLdlt or SupernodalLdlt
  void load(Solver& solver) const {
    using Scalar = typename Solver::scalar_type;
    solver.setZero();
    for (const Entry& e : entries) solver.add(e.i, e.j, static_cast<Scalar>(e.v));
  }
};

// SPD H with a few couplings per row (diagonally dominant), J with `row_nnz` nonzeros per row.
// zero_rows / duplicate_rows make J rank-deficient (a duplicate copies an earlier row exactly).
inline KktSystem randomKkt(int num_primal, int num_constraints, unsigned seed, int row_nnz = 4,
                           int zero_rows = 0, int duplicate_rows = 0, double coupling = 0.3) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, num_primal - 1);
  KktSystem s;
  s.pattern.n = num_primal + num_constraints;
  s.pattern.num_primal = num_primal;
  std::vector<double> diag(num_primal, 0.0);
  for (int i = 0; i < num_primal; ++i) {
    for (int q = 0; q < 3; ++q) {
      const int j = pick(rng);
      if (j == i) continue;
      const double v = coupling * u(rng);
      s.add(i, j, v);
      diag[i] += std::abs(v);
      diag[j] += std::abs(v);
    }
  }
  for (int i = 0; i < num_primal; ++i) s.add(i, i, diag[i] + 0.5 + 0.5 * (u(rng) + 1.0));
  std::vector<std::vector<std::pair<int, double>>> rows(num_constraints);
  for (int c = 0; c < num_constraints; ++c) {
    const bool zero = c < zero_rows;
    const bool dup = !zero && c >= num_constraints - duplicate_rows && c > zero_rows;
    if (dup) {
      std::uniform_int_distribution<int> earlier(zero_rows, c - 1);
      rows[c] = rows[earlier(rng)];
    } else {
      for (int q = 0; q < row_nnz; ++q) {
        const int p = pick(rng);  // one draw per statement: argument order is unspecified
        const double v = u(rng) * 2.0;
        rows[c].emplace_back(p, zero ? 0.0 : v);
      }
    }
    for (const auto& [p, v] : rows[c]) s.add(num_primal + c, p, v);
  }
  return s;
}

// A DOG-page stand-in (cf. shared/notes/dog.md): nx x ny vertices x 3 coordinates stored
// coordinate-major (all x, then all y, then all z: the bad natural ordering), then a 2D polyline
// of `line_nodes` nodes. Constraints: 3 angle rows per inner vertex (its 5-point star), 1 per
// boundary vertex of valence 3, 2 binding rows per spine vertex, 2 fix rows per polyline end.
// Jacobian values are the real gradients of the cosine differences at the given geometry:
// `bend` = 0 is the flat page (rank-deficient J, zero z-gradients); bend > 0 rolls the page
// around a cylinder of radius 1/bend and adds a small out-of-plane noise.
struct GridKkt {
  KktSystem system;
  int nx = 0, ny = 0, line_nodes = 0;
  int vertex(int i, int j) const { return i * ny + j; }
  int coord(int v, int d) const { return d * nx * ny + v; }
};

inline GridKkt gridKkt(int nx = 12, int ny = 9, int line_nodes = 15, double bend = 0.0,
                       unsigned seed = 1) {
  GridKkt g;
  g.nx = nx;
  g.ny = ny;
  g.line_nodes = line_nodes;
  const int nv = nx * ny;
  const int page_unknowns = 3 * nv;
  const int num_primal = page_unknowns + 2 * line_nodes;
  const double l0 = 0.02, mass = 10.0, bending = 1.0, stretch = 100.0;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> noise(-1.0, 1.0);

  std::vector<Eigen::Vector3d> pos(nv);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const double s = i * l0, y = j * l0;
      Eigen::Vector3d p(s, y, 0.0);
      if (bend > 0.0) {
        const double r = 1.0 / bend;
        p = Eigen::Vector3d(r * std::sin(s / r), y,
                            r * (1.0 - std::cos(s / r)) + 1e-3 * l0 * noise(rng));
      }
      pos[g.vertex(i, j)] = p;
    }

  struct Row {
    std::vector<std::pair<int, double>> terms;
  };
  std::vector<Row> rows;
  auto coordOf = [&](int v, int d) { return g.coord(v, d); };
  // Gradient of c(a, b) = u_a . u_b, u_n = (p - p_n) / |p - p_n|, added with sign into `grad`.
  auto addCosGradient = [&](std::vector<std::pair<int, double>>& grad, int v, int a, int b,
                            double sign) {
    const Eigen::Vector3d da = pos[v] - pos[a], db = pos[v] - pos[b];
    const double la = da.norm(), lb = db.norm();
    const Eigen::Vector3d ua = da / la, ub = db / lb;
    const Eigen::Vector3d ga = (ub - ua * ua.dot(ub)) / la;  // d c / d p through u_a
    const Eigen::Vector3d gb = (ua - ub * ub.dot(ua)) / lb;  // d c / d p through u_b
    for (int d = 0; d < 3; ++d) {
      grad.emplace_back(coordOf(v, d), sign * (ga[d] + gb[d]));
      grad.emplace_back(coordOf(a, d), -sign * ga[d]);
      grad.emplace_back(coordOf(b, d), -sign * gb[d]);
    }
  };
  auto compress = [](std::vector<std::pair<int, double>> t) {
    std::sort(t.begin(), t.end(), [](auto& x, auto& y) { return x.first < y.first; });
    std::vector<std::pair<int, double>> out;
    for (const auto& e : t) {
      if (!out.empty() && out.back().first == e.first)
        out.back().second += e.second;
      else
        out.push_back(e);
    }
    return out;
  };
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const int v = g.vertex(i, j);
      const bool bx = i == 0 || i == nx - 1, by = j == 0 || j == ny - 1;
      if (!bx && !by) {
        const int xp = g.vertex(i + 1, j), xm = g.vertex(i - 1, j);
        const int yp = g.vertex(i, j + 1), ym = g.vertex(i, j - 1);
        const std::array<std::array<int, 4>, 3> pairs = {
            {{yp, xp, xm, yp}, {xm, yp, xm, ym}, {xm, ym, xp, ym}}};
        for (const auto& q : pairs) {
          std::vector<std::pair<int, double>> grad;
          addCosGradient(grad, v, q[0], q[1], 1.0);
          addCosGradient(grad, v, q[2], q[3], -1.0);
          rows.push_back({compress(grad)});
        }
      } else if (bx != by) {  // boundary, not a corner: x+/x- along the boundary, y+ inward
        int a, b, in;
        if (by) {
          a = g.vertex(i + 1, j);
          b = g.vertex(i - 1, j);
          in = g.vertex(i, j == 0 ? 1 : ny - 2);
        } else {
          a = g.vertex(i, j + 1);
          b = g.vertex(i, j - 1);
          in = g.vertex(i == 0 ? 1 : nx - 2, j);
        }
        std::vector<std::pair<int, double>> grad;
        addCosGradient(grad, v, a, in, 1.0);
        addCosGradient(grad, v, b, in, -1.0);
        rows.push_back({compress(grad)});
      }
    }
  // Binding: spine vertices (i = 0) follow polyline nodes spread over the line.
  auto lineCoord = [&](int k, int d) { return page_unknowns + 2 * k + d; };
  for (int j = 0; j < ny; ++j) {
    const int v = g.vertex(0, j);
    const int k = (j * (line_nodes - 1)) / std::max(1, ny - 1);
    rows.push_back({{{coordOf(v, 0), 1.0}, {lineCoord(k, 0), -1.0}}});
    rows.push_back({{{coordOf(v, 2), 1.0}, {lineCoord(k, 1), -1.0}}});
  }
  for (int k : {0, line_nodes - 1}) {
    rows.push_back({{{lineCoord(k, 0), 1.0}}});
    rows.push_back({{{lineCoord(k, 1), 1.0}}});
  }

  KktSystem& s = g.system;
  const int m = static_cast<int>(rows.size());
  s.pattern.n = num_primal + m;
  s.pattern.num_primal = num_primal;

  // Hessian: lumped mass, DOG Laplacian bending (per coordinate), edge stretching springs.
  std::vector<double> diag(num_primal, mass);
  std::vector<Entry> off;
  auto hess = [&](int a, int b, double v) {
    if (a == b)
      diag[a] += v;
    else
      off.push_back({std::max(a, b), std::min(a, b), v});
  };
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const int v = g.vertex(i, j);
      std::vector<std::pair<int, double>> stencil;  // delta = sum w_n p_n
      const bool bx = i == 0 || i == nx - 1, by = j == 0 || j == ny - 1;
      if (!bx && !by) {
        stencil = {{v, 4.0},
                   {g.vertex(i + 1, j), -1.0},
                   {g.vertex(i - 1, j), -1.0},
                   {g.vertex(i, j + 1), -1.0},
                   {g.vertex(i, j - 1), -1.0}};
      } else if (by && !bx) {
        stencil = {{v, 4.0}, {g.vertex(i + 1, j), -2.0}, {g.vertex(i - 1, j), -2.0}};
      } else if (bx && !by) {
        stencil = {{v, 4.0}, {g.vertex(i, j + 1), -2.0}, {g.vertex(i, j - 1), -2.0}};
      }
      for (int d = 0; d < 3; ++d)
        for (const auto& [a, wa] : stencil)
          for (const auto& [b, wb] : stencil)
            if (coordOf(a, d) >= coordOf(b, d))
              hess(coordOf(a, d), coordOf(b, d), bending * wa * wb);
    }
  auto spring = [&](int va, int vb) {
    const Eigen::Vector3d e = (pos[va] - pos[vb]).normalized();
    for (int d = 0; d < 3; ++d)
      for (int q = 0; q < 3; ++q) {
        const double k = stretch * e[d] * e[q];
        if (d >= q) {
          hess(coordOf(va, d), coordOf(va, q), k);
          hess(coordOf(vb, d), coordOf(vb, q), k);
        }
        hess(coordOf(va, d), coordOf(vb, q), -k);
      }
  };
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      if (i + 1 < nx) spring(g.vertex(i, j), g.vertex(i + 1, j));
      if (j + 1 < ny) spring(g.vertex(i, j), g.vertex(i, j + 1));
    }
  for (int k = 0; k + 1 < line_nodes; ++k)
    for (int d = 0; d < 2; ++d) {
      hess(lineCoord(k, d), lineCoord(k, d), stretch);
      hess(lineCoord(k + 1, d), lineCoord(k + 1, d), stretch);
      hess(lineCoord(k + 1, d), lineCoord(k, d), -stretch);
    }
  // Merge duplicates of the Hessian's off-diagonal part.
  std::sort(off.begin(), off.end(),
            [](const Entry& x, const Entry& y) { return x.i != y.i ? x.i < y.i : x.j < y.j; });
  for (std::size_t q = 0; q < off.size();) {
    std::size_t r = q;
    double v = 0.0;
    while (r < off.size() && off[r].i == off[q].i && off[r].j == off[q].j) v += off[r++].v;
    s.add(off[q].i, off[q].j, v);
    q = r;
  }
  for (int p = 0; p < num_primal; ++p) s.add(p, p, diag[p]);
  for (int c = 0; c < m; ++c)
    for (const auto& [p, v] : rows[c].terms) s.add(num_primal + c, p, v);
  return g;
}

// SupernodalLdlt with the unconstrained AMD ordering (see SupernodalLdlt::Ordering).
template <class Scalar>
struct SupernodalAmd : SupernodalLdlt<Scalar> {
  SupernodalAmd() { this->ordering = SupernodalLdlt<Scalar>::Ordering::Amd; }
};

// Identity permutation (the natural ordering).
inline std::vector<int> identity(int n) {
  std::vector<int> p(n);
  for (int i = 0; i < n; ++i) p[i] = i;
  return p;
}

}  // namespace folio::solver::test
