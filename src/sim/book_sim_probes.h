#pragma once
// BookSim: read-outs and probes for tests and reports; part of book_sim.h, which includes it.
#include <cmath>

namespace folio::sim {

template <class S, int QX, int QY>
FrameMetrics BookSim<S, QX, QY>::metrics() const {
  FrameMetrics m;
  if (!page_active_) return m;
  m.has_page = true;
  double sum = 0;
  for (const Edge& e : edges_) {
    const double s = double((x_[e.i] - x_[e.j]).norm() / e.l0) - 1.0;
    m.stretch_max = std::max(m.stretch_max, std::abs(s));
    sum += s * s;
  }
  m.stretch_rms = std::sqrt(sum / double(edges_.size()));
  for (const Row& row : cur().rows) {
    if (row.kind != RowKind::Dog) continue;
    auto angle = [&](int a, int b) {
      const Eigen::Vector3d p = x_[row.node[0]].template cast<double>();
      const double c = (p - x_[row.node[a]].template cast<double>())
                           .normalized()
                           .dot((p - x_[row.node[b]].template cast<double>()).normalized());
      return std::acos(std::clamp(c, -1.0, 1.0));
    };
    m.dog_residual = std::max(m.dog_residual, std::abs(angle(row.a, row.b) - angle(row.c, row.d)));
  }
  if (!p_.sheet) {
    // Depth of page nodes and edge midpoints inside a block (same slab test as the collisions).
    Surface tops[2];
    const int counts[2] = {topSurface(Side::Left, tops[0]), topSurface(Side::Right, tops[1])};
    auto depth = [&](const Eigen::Vector2d& p) {
      return std::max(0.0, -double(surfaceGap(p.cast<S>(), tops, counts)));
    };
    for (int i = 1; i < kNx; ++i)
      for (int j = 0; j < kNy; ++j) {
        const Eigen::Vector2d p = x_[pageIndex(i, j)].template head<2>().template cast<double>();
        m.penetration = std::max(m.penetration, depth(p));
        const Eigen::Vector2d q = x_[pageIndex(i - 1, j)].template head<2>().template cast<double>();
        if (i > 1) m.penetration = std::max(m.penetration, depth(0.5 * (p + q)));
      }
  }
  return m;
}

template <class S, int QX, int QY>
std::size_t BookSim<S, QX, QY>::stateBytes() const {
  std::size_t bytes = sizeof(*this);
  bytes += stencils_.capacity() * sizeof(Stencil) + edges_.capacity() * sizeof(Edge);
  bytes += (seg_l0_.capacity() + scratch_.capacity() + lambda_.capacity()) * sizeof(S);
  for (const System& s : sys_) {
    bytes += s.rows.capacity() * sizeof(Row) + s.free_nodes.capacity() * sizeof(std::int16_t);
    bytes += (s.rhs.capacity() + s.grad.capacity() + s.cval.capacity() + s.mu.capacity()) * sizeof(S);
    bytes += s.ldlt.storageBytes();
    bytes += (s.hessian_slots.capacity() + s.constraint_slots.capacity() + s.contact_slots.capacity()) *
             sizeof(std::int32_t);
  }
  return bytes;
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::freeCoords(double* q) const {
  const System& sys = cur();
  for (std::int16_t n : sys.free_nodes)
    for (int c = 0; c < 3; ++c)
      if (sys.dof[n][c] >= 0) q[sys.dof[n][c]] = double(x_[n][c]);
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::setFreeCoords(const double* q) {
  const System& sys = cur();
  for (std::int16_t n : sys.free_nodes)
    for (int c = 0; c < 3; ++c)
      if (sys.dof[n][c] >= 0) x_[n][c] = S(q[sys.dof[n][c]]);
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::energyGradient(double* g) {
  System& sys = cur();
  std::vector<S> grad(sys.nprimal, S(0));
  evalPotentials<detail::NullSink<S>>(x_.data(), &sys, grad.data(), nullptr);
  if (contactsInStep()) evalContacts<detail::NullSink<S>>(x_.data(), sys, grad.data(), nullptr);
  for (int i = 0; i < sys.nprimal; ++i) g[i] = double(grad[i]);
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::constraintValues(double* c) const {
  const System& sys = cur();
  std::vector<S> cv(sys.rows.size());
  constraintValuesAt(x_.data(), sys, cv.data());
  for (int r = 0; r < int(sys.rows.size()); ++r) c[r] = double(cv[r]);
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::denseBlocks(Eigen::MatrixXd& h, Eigen::MatrixXd& j, const double* lambda) {
  System& sys = cur();
  const int np = sys.nprimal, nr = int(sys.rows.size());
  Eigen::MatrixXd full = Eigen::MatrixXd::Zero(np + nr, np + nr);
  detail::DenseSink<S> sink{&full};
  std::vector<S> grad(np, S(0)), cv(nr, S(0)), lam(nr, S(0));
  if (lambda)
    for (int r = 0; r < nr; ++r) lam[r] = S(lambda[r]);
  evalPotentials(x_.data(), &sys, grad.data(), &sink);
  if (contactsInStep()) evalContacts(x_.data(), sys, grad.data(), &sink);
  evalConstraints(x_.data(), sys, cv.data(), &sink, lambda != nullptr, lam.data(), &sink);
  h = full.topLeftCorner(np, np);
  j = full.bottomLeftCorner(nr, np);
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::multipliers(double* lambda) const {
  for (int r = 0; r < int(cur().rows.size()); ++r) lambda[r] = double(lambda_[r]);
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::assembleStepSystem(std::vector<double>& rhs, Assembly how) {
  System& sys = cur();
  const auto prev = xprev_, pred = xpred_;
  for (std::int16_t n : sys.free_nodes) {
    xprev_[n] = x_[n];
    xpred_[n] = x_[n] + h_ * vel_[n];
  }
  findContacts();
  assembleNewtonSystem(sys, how);
  const int np = sys.nprimal, nr = int(sys.rows.size());
  rhs.assign(np + nr, 0.0);
  for (int i = 0; i < np; ++i) rhs[i] = -double(sys.grad[i]);
  for (int r = 0; r < nr; ++r) rhs[np + r] = -double(sys.cval[r]);
  xprev_ = prev;
  xpred_ = pred;
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::freezeVelocities() {
  for (int n = 0; n < kMaxNodes; ++n) {
    xprev_[n] = x_[n];
    xpred_[n] = x_[n];
    vel_[n].setZero();
  }
  findContacts();
}

}  // namespace folio::sim
