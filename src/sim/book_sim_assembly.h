#pragma once
// BookSim: the potentials and constraints the Newton system is assembled from (part of
// book_sim.h, which includes it).
#include <cassert>
#include <cstdint>
#include <vector>

namespace folio::sim {

namespace detail {

// The sinks an assembly pass adds its KKT entries to. add(i, j, v) is an entry whose place is fixed
// for the life of the scene; addLookedUp(i, j, v) one whose place moves at runtime (the grab's
// node), which the slot lists leave out and the frame path looks up every time.

// Adds KKT entries to the solver through SkylineLdlt::add (a lookup per entry).
template <class S>
struct SolverSink {
  solver::SkylineLdlt<S>* ldlt;
  void add(int i, int j, S v) { ldlt->add(i, j, v); }
  void addLookedUp(int i, int j, S v) { ldlt->add(i, j, v); }
};

// Start-up: the slot of every add() of one pass, in the order the pass makes them.
template <class S>
struct SlotRecorder {
  const solver::SkylineLdlt<S>* ldlt;
  std::vector<std::int32_t>* slots;
  void add(int i, int j, S) { slots->push_back(ldlt->slot(i, j)); }
  void addLookedUp(int, int, S) {}
};

// The frame path: the k-th add() of the pass goes to the k-th recorded slot; the indices are not
// looked at. The pass must make the same adds in the same order as when it was recorded.
template <class S>
struct SlotSink {
  solver::SkylineLdlt<S>* ldlt;
  const std::int32_t* next;
  const std::int32_t* end;
  S* buffer;  // the values of the adds since the last flush, as long as the slot list
  const std::int32_t* flushed = next;  // buffer[k] goes to flushed[k]
  void add(int, int, S v) {
    assert(next < end && "SlotSink: more adds than recorded");
    buffer[next++ - flushed] = v;
  }
  // A looked-up add lands after the buffered ones, as it did when each add went straight in.
  void addLookedUp(int i, int j, S v) {
    flush();
    ldlt->add(i, j, v);
  }
  // The buffered adds into the matrix in their order (one call instead of one an add).
  void flush() {
    ldlt->addAt(flushed, buffer, int(next - flushed));
    flushed = next;
  }
};

// Records the structure (values ignored) at start-up.
template <class S>
struct PatternSink {
  std::vector<std::pair<int, int>>* entries;
  void add(int i, int j, S) { entries->emplace_back(i, j); }
  void addLookedUp(int i, int j, S) { entries->emplace_back(i, j); }
};

// Dense symmetric accumulation, for tests.
template <class S>
struct DenseSink {
  Eigen::MatrixXd* m;
  void add(int i, int j, S v) {
    (*m)(i, j) += double(v);
    if (i != j) (*m)(j, i) += double(v);
  }
  void addLookedUp(int i, int j, S v) { add(i, j, v); }
};

template <class S>
struct NullSink {
  void add(int, int, S) {}
  void addLookedUp(int, int, S) {}
};

}  // namespace detail

template <class S, int QX, int QY>
template <class Sink>
S BookSim<S, QX, QY>::evalPotentials(const V3* x, System* sys, S* grad, Sink* hess) const {
  const auto& dof = sys->dof;
  auto addG = [&](int n, int c, S v) {
    const int d = dof[n][c];
    if (grad && d >= 0) grad[d] += v;
  };
  auto addH = [&](int a, int b, const auto& block, int dims, bool moving = false) {
    if (!hess) return;
    for (int r = 0; r < dims; ++r)
      for (int c = (a == b ? r : 0); c < dims; ++c) {
        const int i = dof[a][r], j = dof[b][c];
        if (i < 0 || j < 0) continue;
        if (moving)
          hess->addLookedUp(i, j, block(r, c));
        else
          hess->add(i, j, block(r, c));
      }
  };
  S energy = 0;
  const S g = S(p_.gravity);
  const S inertia = S(1) / (h_ * h_), damping = S(p_.air_damping) / h_;
  // Inertia, air damping and gravity, node by node.
  for (std::int16_t n : sys->free_nodes) {
    const S m = mass_[n];
    for (int c = 0; c < 3; ++c) {
      if (dof[n][c] < 0) continue;
      const S d = x[n][c] - xpred_[n][c], e = x[n][c] - xprev_[n][c];
      energy += S(0.5) * m * (inertia * d * d + damping * e * e);
      addG(n, c, m * (inertia * d + damping * e));
      if (hess) hess->add(dof[n][c], dof[n][c], m * (inertia + damping));
    }
    energy += m * g * x[n][1];
    addG(n, 1, m * g);
  }
  // Bending stencils: weight * scale * |sum c_k x_k|^2.
  for (const Stencil& st : stencils_) {
    if (st.owner == 0 && !sys->with_page) continue;
    const S w = st.weight * stencil_scale_[st.owner];
    V3 r = V3::Zero();
    for (int k = 0; k < st.count; ++k) r += st.coef[k] * x[st.node[k]];
    energy += w * r.squaredNorm();
    for (int k = 0; k < st.count; ++k)
      for (int c = 0; c < 3; ++c) addG(st.node[k], c, 2 * w * st.coef[k] * r[c]);
    if (hess)
      for (int k = 0; k < st.count; ++k)
        for (int l = k; l < st.count; ++l)
          for (int c = 0; c < 3; ++c) {
            const int i = dof[st.node[k]][c], j = dof[st.node[l]][c];
            if (i >= 0 && j >= 0) hess->add(i, j, 2 * w * st.coef[k] * st.coef[l]);
          }
  }
  if (sys->with_page) {
    // Soft isometry of the page.
    for (const Edge& e : edges_) {
      const auto t = IsoEdge<S>::eval(x[e.i] - x[e.j], e.l0, e.w * S(held_), p_.project_hessian);
      energy += t.energy;
      for (int c = 0; c < 3; ++c) {
        addG(e.i, c, t.grad_e[c]);
        addG(e.j, c, -t.grad_e[c]);
      }
      addH(e.i, e.i, t.hess_e, 3);
      addH(e.j, e.j, t.hess_e, 3);
      const M3 neg = -t.hess_e;
      addH(e.i, e.j, neg, 3);
    }
    // The reader's grab: w |x_i - p|^2, a pull no stronger than a finger's friction beyond
    // grab_reach_ (GrabTerm). Within the reach the spring is written out here: GrabTerm's spring
    // is the same sum, but aarch64 fuses its multiply-adds differently, and two stability cases
    // near a bound (JumpingTarget, SampleBookGlueX1000: dog residual 0.02-0.04) moved to 0.28.
    for (int s = 0; s < kMaxGrabs; ++s) {
      const int n = grabs_[s].node;
      if (n < 0) continue;
      if (grabs_[s].a != 0.0 || grabs_[s].b != 0.0) {
        // A point of a cell (the finger's, on any grid): the same term on the bilinear point
        // P = sum_k w_k x_k, so node k gets w_k of its gradient and w_k w_l of its Hessian.
        const S a = S(grabs_[s].a), b = S(grabs_[s].b);
        const int corner[4] = {n, n + kNy, n + 1, n + kNy + 1};
        const S w[4] = {(1 - a) * (1 - b), a * (1 - b), (1 - a) * b, a * b};
        V3 point = V3::Zero();
        for (int k = 0; k < 4; ++k) point += w[k] * x[corner[k]];
        const auto t = GrabTerm<S>::eval(point - grab_target_[s], pos_w_, grab_reach_);
        energy += t.energy;
        for (int k = 0; k < 4; ++k) {
          if (w[k] == S(0)) continue;
          for (int c = 0; c < 3; ++c) addG(corner[k], c, w[k] * t.grad[c]);
          for (int l = k; l < 4; ++l)
            if (w[l] != S(0))
              addH(corner[k], corner[l], M3(w[k] * w[l] * t.hess), 3, /*moving=*/true);
        }
        continue;
      }
      const V3 d = x[n] - grab_target_[s];
      if (!(grab_reach_ > S(0)) || d.squaredNorm() <= grab_reach_ * grab_reach_) {
        energy += pos_w_ * d.squaredNorm();
        for (int c = 0; c < 3; ++c) addG(n, c, 2 * pos_w_ * d[c]);
        const M3 hh = 2 * pos_w_ * M3::Identity();
        addH(n, n, hh, 3, /*moving=*/true);  // the grab moves between nodes: not in the slot lists
        continue;
      }
      const auto t = GrabTerm<S>::eval(d, pos_w_, grab_reach_);
      energy += t.energy;
      for (int c = 0; c < 3; ++c) addG(n, c, t.grad[c]);
      addH(n, n, t.hess, 3, /*moving=*/true);
    }
  }
  if (nm_ > 0) {
    // Glue at the binding, one term per block.
    for (int s = 0; s < 2; ++s) {
      const int node = s == 0 ? mid(b1_) : mid(b2_);
      const int outer = s == 0 ? mid(b1_ - 1) : mid(b2_ + 1);
      const int pts[4] = {mid(b1_), mid(b2_), node, outer};
      const auto t = GlueSide<S>::eval(x[pts[0]].template head<2>(), x[pts[1]].template head<2>(),
                                       x[pts[2]].template head<2>(), x[pts[3]].template head<2>(),
                                       glue_w_[s], hess != nullptr, p_.project_hessian);
      energy += t.energy;
      // pts[2] coincides with pts[0] or pts[1]: merge its derivatives there.
      const int alias = s == 0 ? 0 : 1;
      Vec<S, 2> gr[3] = {t.grad[0], t.grad[1], t.grad[3]};
      gr[alias] += t.grad[2];
      const int nodes3[3] = {pts[0], pts[1], pts[3]};
      for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 2; ++c) addG(nodes3[k], c, gr[k][c]);
      if (hess) {
        auto map = [&](int q) { return q == 2 ? alias : (q == 3 ? 2 : q); };
        Mat<S, 2> hh[3][3];
        for (auto& row : hh)
          for (auto& b : row) b.setZero();
        for (int a = 0; a < 4; ++a)
          for (int b = 0; b < 4; ++b) hh[map(a)][map(b)] += t.hess[a][b];
        for (int a = 0; a < 3; ++a)
          for (int b = a; b < 3; ++b) addH(nodes3[a], nodes3[b], hh[a][b], 2);
      }
    }
  }
  return energy;
}

template <class S, int QX, int QY>
S BookSim<S, QX, QY>::energy(const V3* x) const {
  S e = evalPotentials<detail::NullSink<S>>(x, const_cast<System*>(&cur()), nullptr, nullptr);
  if (contactsInStep()) e += evalContacts<detail::NullSink<S>>(x, cur(), nullptr, nullptr);
  return e;
}

template <class S, int QX, int QY>
S BookSim<S, QX, QY>::bindingQ() const {
  return (S(left_) + S(0.5) * S(held_)) / S(std::max(p_.leaves, 1));
}

template <class S, int QX, int QY>
template <class Sink>
void BookSim<S, QX, QY>::evalConstraints(const V3* x, const System& sys, S* cval, Sink* jac,
                                         bool with_hessian, const S* lambda, Sink* hess) const {
  const auto& dof = sys.dof;
  const int np = sys.nprimal;
  const S q = bindingQ();
  // A vertex's DOG rows (consecutive, one star) share its angles: each cosine once per star.
  struct Angle {
    int a = -1, b = -1;
    S value = 0;
    VertexCosine<S, 3> cosine;
  };
  std::array<Angle, 6> angles;  // a star's four, and room for a row's two new ones
  int angle_count = 0;
  const std::int16_t* star_nodes = nullptr;
  for (int r = 0; r < int(sys.rows.size()); ++r) {
    const Row& row = sys.rows[r];
    auto J = [&](int n, int c, S v) {
      const int d = dof[n][c];
      if (jac && d >= 0) jac->add(np + r, d, v);
    };
    const S lam = lambda ? lambda[r] : S(0);
    const bool wh = with_hessian && hess != nullptr;
    const bool weighted = wh && lambda != nullptr;  // else the Hessian's entries are added as 0
    switch (row.kind) {
      case RowKind::Dog: {
        V3 star[5];
        for (int k = 0; k < 5; ++k) star[k] = x[row.node[k] >= 0 ? row.node[k] : row.node[0]];
        if (star_nodes == nullptr || !std::equal(row.node, row.node + 5, star_nodes) ||
            angle_count > 4) {
          star_nodes = row.node;
          angle_count = 0;
        }
        const bool values_only = !jac && !wh;  // the line search: no derivatives
        auto angle = [&](int a, int b) -> const Angle& {
          for (int k = 0; k < angle_count; ++k)
            if (angles[k].a == a && angles[k].b == b) return angles[k];
          Angle& n = angles[angle_count++];
          n.a = a;
          n.b = b;
          if (values_only)
            n.value = VertexCosine<S, 3>::valueOf(star[0], star[a], star[b]);
          else
            n.cosine = VertexCosine<S, 3>::eval(star[0], star[a], star[b], weighted);
          return n;
        };
        const Angle& first = angle(row.a, row.b);
        const Angle& second = angle(row.c, row.d);
        if (values_only) {
          cval[r] = first.value - second.value;
          break;
        }
        const auto t = DogRow<S>::fromCosines(first.cosine, second.cosine, row.a, row.b, row.c,
                                              row.d, weighted);
        cval[r] = t.value;
        for (int k = 0; k < 5; ++k)
          if (row.node[k] >= 0)
            for (int c = 0; c < 3; ++c) J(row.node[k], c, t.grad[k][c]);
        if (wh)
          for (int k = 0; k < 5; ++k)
            for (int l = k; l < 5; ++l) {
              if (row.node[k] < 0 || row.node[l] < 0) continue;
              for (int a = 0; a < 3; ++a)
                for (int b = (k == l ? a : 0); b < 3; ++b) {
                  const int i = dof[row.node[k]][a], j = dof[row.node[l]][b];
                  if (i >= 0 && j >= 0) hess->add(i, j, weighted ? lam * t.hess[k][l](a, b) : S(0));
                }
            }
        break;
      }
      case RowKind::Iso2D: {
        const int a = row.node[0], b = row.node[1];
        const V2 e = (x[a] - x[b]).template head<2>();
        cval[r] = squaredLengthDefect<S, 2>(e, row.l0);
        for (int c = 0; c < 2; ++c) {
          J(a, c, 2 * e[c]);
          J(b, c, -2 * e[c]);
        }
        if (wh)
          for (int c = 0; c < 2; ++c) {
            const int ia = dof[a][c], ib = dof[b][c];
            if (ia >= 0) hess->add(ia, ia, 2 * lam);
            if (ib >= 0) hess->add(ib, ib, 2 * lam);
            if (ia >= 0 && ib >= 0) hess->add(ia, ib, -2 * lam);
          }
        break;
      }
      case RowKind::BindX:
      case RowKind::BindY: {
        const int c = row.kind == RowKind::BindX ? 0 : 1;
        cval[r] = x[row.node[0]][c] - ((1 - q) * x[row.node[1]][c] + q * x[row.node[2]][c]);
        J(row.node[0], c, 1);
        J(row.node[1], c, -(1 - q));
        J(row.node[2], c, -q);
        break;
      }
      case RowKind::FixX: {  // the binding edge's middle stays put in X (Y is fixed outright)
        cval[r] = S(0.5) * (x[row.node[0]][0] + x[row.node[1]][0]) - fix_point_[0];
        J(row.node[0], 0, S(0.5));
        J(row.node[1], 0, S(0.5));
        break;
      }
    }
  }
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::constraintValuesAt(const V3* x, const System& sys, S* cval) const {
  evalConstraints<detail::NullSink<S>>(x, sys, cval, nullptr, false, nullptr, nullptr);
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::recordSlots(System& sys) {
  // The same two passes the step makes (the values do not matter, only which adds happen).
  std::vector<S> grad(sys.nprimal), cval(sys.rows.size()), lambda(sys.rows.size(), S(0));
  sys.hessian_slots.clear();
  sys.constraint_slots.clear();
  sys.contact_slots.clear();
  detail::SlotRecorder<S> potentials{&sys.ldlt, &sys.hessian_slots};
  evalPotentials(x_.data(), &sys, grad.data(), &potentials);
  detail::SlotRecorder<S> contacts{&sys.ldlt, &sys.contact_slots};
  evalContacts(x_.data(), sys, grad.data(), &contacts);
  detail::SlotRecorder<S> constraints{&sys.ldlt, &sys.constraint_slots};
  evalConstraints(x_.data(), sys, cval.data(), &constraints, p_.constraint_hessian, lambda.data(),
                  &constraints);
  sys.slot_values.assign(std::max({sys.hessian_slots.size(), sys.contact_slots.size(),
                                   sys.constraint_slots.size()}),
                         S(0));
}

template <class S, int QX, int QY>
S BookSim<S, QX, QY>::assembleNewtonSystem(System& sys, Assembly how, bool with_multipliers) {
  sys.ldlt.setZero();
  std::fill(sys.grad.begin(), sys.grad.end(), S(0));
  const bool ch = p_.constraint_hessian;
  const S* lam = with_multipliers ? lambda_.data() : nullptr;
  if (how == Assembly::Lookups) {
    detail::SolverSink<S> sink{&sys.ldlt};
    S e = evalPotentials(x_.data(), &sys, sys.grad.data(), &sink);
    if (contactsInStep()) e += evalContacts(x_.data(), sys, sys.grad.data(), &sink);
    evalConstraints(x_.data(), sys, sys.cval.data(), &sink, ch, lam, &sink);
    return e;
  }
  S* buffer = sys.slot_values.data();
  const auto& hs = sys.hessian_slots;
  detail::SlotSink<S> potentials{&sys.ldlt, hs.data(), hs.data() + hs.size(), buffer};
  S e = evalPotentials(x_.data(), &sys, sys.grad.data(), &potentials);
  potentials.flush();
  assert(potentials.next == potentials.end && "SlotSink: fewer adds than recorded");
  if (contactsInStep()) {
    const auto& ks = sys.contact_slots;
    detail::SlotSink<S> contacts{&sys.ldlt, ks.data(), ks.data() + ks.size(), buffer};
    e += evalContacts(x_.data(), sys, sys.grad.data(), &contacts);
    contacts.flush();
    assert(contacts.next == contacts.end && "SlotSink: fewer adds than recorded");
  }
  const auto& cs = sys.constraint_slots;
  detail::SlotSink<S> constraints{&sys.ldlt, cs.data(), cs.data() + cs.size(), buffer};
  evalConstraints(x_.data(), sys, sys.cval.data(), &constraints, ch, lam, &constraints);
  constraints.flush();
  assert(constraints.next == constraints.end && "SlotSink: fewer adds than recorded");
  return e;
}

// The constraint Hessian sum lambda_r Hess C_r makes the Newton matrix indefinite on the rows'
// tangent space away from a solution: on a light page the DOG rows' lambda Hess C (eigenvalues
// to -3e3 N/m there on the benchmark) dwarfs the page's own Hessian (0.06-0.13 N/m, about a
// node's inertia m/h^2), so a small error in x or lambda turns it. The solver's answer to a wrong inertia, a shift of the whole
// primal diagonal, must then be as large as lambda Hess C and damps the hand's pull with the
// rest: the page stops following the hand. So the matrix with the constraint Hessian gets one
// unshifted try; with a wrong inertia this iteration takes the matrix without it (the default's,
// which rarely needs a shift). A drop counts as one inertia correction (one more factorization).
template <class S, int QX, int QY>
bool BookSim<S, QX, QY>::factorNewtonSystem(System& sys, StepInfo& info, bool with_multipliers) {
  if (!p_.constraint_hessian || !with_multipliers) return sys.ldlt.factor();
  const double max_shift = sys.ldlt.max_shift;
  sys.ldlt.max_shift = 0;  // no shift: factor() fails on a wrong inertia
  const bool ok = sys.ldlt.factor();
  sys.ldlt.max_shift = max_shift;
  if (ok) return true;
  ++info.inertia_corrections;
  assembleNewtonSystem(sys, Assembly::Slots, false);  // the same gradient and rows: rhs stands
  return sys.ldlt.factor();
}

template <class S, int QX, int QY>
S BookSim<S, QX, QY>::meritPenalty(const V3* x, const System& sys) {
  constraintValuesAt(x, sys, scratch_.data());
  S sum = 0;
  for (int r = 0; r < int(sys.rows.size()); ++r) sum += sys.mu[r] * std::abs(scratch_[r]);
  return sum;
}

}  // namespace folio::sim
