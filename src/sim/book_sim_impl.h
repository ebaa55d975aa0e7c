#pragma once
// Implementation of BookSim (included by book_sim.h; instantiated in book_sim_*.cpp).
#include <limits>
#include <stdexcept>

namespace folio::sim {

namespace detail {

// Adds KKT entries to the solver.
template <class S>
struct SolverSink {
  solver::SkylineLdlt<S>* ldlt;
  void add(int i, int j, S v) { ldlt->add(i, j, v); }
};

// Records the structure (values ignored) at start-up.
template <class S>
struct PatternSink {
  std::vector<std::pair<int, int>>* entries;
  void add(int i, int j, S) { entries->emplace_back(i, j); }
};

// Dense symmetric accumulation, for tests.
template <class S>
struct DenseSink {
  Eigen::MatrixXd* m;
  void add(int i, int j, S v) {
    (*m)(i, j) += double(v);
    if (i != j) (*m)(j, i) += double(v);
  }
};

template <class S>
struct NullSink {
  void add(int, int, S) {}
};

inline double seconds(std::chrono::steady_clock::time_point a,
                      std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

constexpr double kRestSpeed = 2e-4;   // m/s: below this for kRestFrames the scene is at rest
constexpr int kRestFrames = 5;
constexpr int kMaxHalvings = 10;
// m: how far below a block's top surface a page node is still pushed out. Below a block is under
// the book, where the page never belongs, so this can be generous; only the segment's own span
// (projection parameter in [0, 1]) limits which segment acts.
constexpr double kSlabMargin = 0.03;
constexpr double kLyingGap = 0.003;   // m: a fore-edge this close to a surface lies on it

}  // namespace detail

// ---------------------------------------------------------------- set-up

template <class S, int QX, int QY>
BookSim<S, QX, QY>::BookSim(const SimParams& params) : p_(params) {
  h_ = S(p_.dt);
  hx_ = S(p_.width / QX);
  hy_ = S(p_.height / QY);
  thick_ = S(p_.leaf_thickness);
  for (int n = 0; n < kMaxNodes; ++n) {
    x_[n].setZero();
    fixed_[n] = {false, false, false};
  }
  if (p_.sheet)
    setupSheet();
  else
    setupBook();
  for (int n = 0; n < kMaxNodes; ++n) {
    xprev_[n] = x_[n];
    vel_[n].setZero();
    xpred_[n] = x_[n];
  }
  if (!p_.sheet) presettle();
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::setupSheet() {
  nm_ = 0;
  nc_ = 0;
  held_ = 1;
  base_ = 0;
  page_active_ = true;
  const S c = S(std::cos(p_.clamp_angle)), s = S(std::sin(p_.clamp_angle));
  for (int i = 0; i < kNx; ++i)
    for (int j = 0; j < kNy; ++j) {
      const S r = S(i) * hx_;
      x_[pageIndex(i, j)] = V3(r * c, r * s, S(j) * hy_);
      if (p_.clamp == book::Clamp::X0 && i <= 1) fixed_[pageIndex(i, j)] = {true, true, true};
    }
  buildStencils();
  updateMassesAndWeights();
  buildSystem(sys_[kWithPage], true);
  sys_[kBlocksOnly].nprimal = 0;
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::setupBook() {
  nm_ = std::clamp(p_.midline_nodes, 5, kMaxMidline);
  b1_ = nm_ / 2 - 1;
  b2_ = nm_ / 2;
  nc_ = p_.cover == book::CoverType::Hard ? 2 : 0;
  left_ = p_.left_leaves;
  right_ = p_.leaves - p_.left_leaves;
  base_ = p_.cover == book::CoverType::None ? S(0) : S(p_.cover_thickness);
  const S W = S(p_.width);
  const S half_spine = S(0.5) * S(p_.leaves) * thick_;

  // The binding edge lies on the table (or the boards); the blocks start flat and settle under
  // glue, bending and gravity in presettle().
  const int left_segments = b1_, right_segments = nm_ - 1 - b2_;
  for (int k = 0; k < nm_; ++k) {
    S x;
    if (k <= b1_)
      x = -half_spine - S(b1_ - k) * W / S(left_segments);
    else
      x = half_spine + S(k - b2_) * W / S(right_segments);
    x_[mid(k)] = V3(x, base_, 0);
    fixed_[mid(k)] = {false, false, true};
  }
  // The spine lies on the table (the covers hold it there): the binding nodes keep their height,
  // so the binding edge cannot roll and glue cannot lever a block over it.
  fixed_[mid(b1_)][1] = true;
  fixed_[mid(b2_)][1] = true;
  fix_point_ = V2(0, base_);
  if (nc_ == 2) {
    const S reach = W + S(p_.cover_overhang);
    const S yc = S(0.5) * base_;
    x_[cov(0)] = V3(-half_spine - reach, yc, 0);
    x_[cov(1)] = V3(half_spine + reach, yc, 0);
    fixed_[cov(0)] = {false, false, true};
    fixed_[cov(1)] = {false, false, true};
  }
  seg_l0_.assign(nm_ - 1 + nc_, 0);
  for (int k = 0; k + 1 < nm_; ++k)
    seg_l0_[k] = (x_[mid(k + 1)] - x_[mid(k)]).norm();
  if (nc_ == 2) {
    seg_l0_[nm_ - 1] = (x_[cov(0)] - x_[mid(b1_)]).norm();
    seg_l0_[nm_] = (x_[cov(1)] - x_[mid(b2_)]).norm();
  }
  // The page's binding column: its Z is fixed and its XY bound to the binding edge.
  for (int j = 0; j < kNy; ++j) fixed_[pageIndex(0, j)] = {false, false, true};
  for (int i = 0; i < kNx; ++i)
    for (int j = 0; j < kNy; ++j) x_[pageIndex(i, j)] = V3(S(i) * hx_, base_, S(j) * hy_);

  buildStencils();
  updateMassesAndWeights();
  buildSystem(sys_[kBlocksOnly], false);
  buildSystem(sys_[kWithPage], true);
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::buildStencils() {
  stencils_.clear();
  edges_.clear();
  // Page bending. Physical: (B/2) sum_v A_v |D2x p + D2y p|^2 with central second differences
  // where both neighbours exist (a free edge carries no moment), A_v the vertex's area. It
  // converges to (B/2) int (k1 + k2)^2 dA. Seed: w sum over inner vertices of
  // |sum_n (p - p_n) / l0|^2 (the DOG Laplacian of Rabinovich et al.).
  for (int i = 0; i < kNx; ++i)
    for (int j = 0; j < kNy; ++j) {
      const bool ix = i > 0 && i < QX, iy = j > 0 && j < QY;
      Stencil st;
      st.owner = 0;
      auto put = [&](int n, S c) {
        for (int k = 0; k < st.count; ++k)
          if (st.node[k] == n) {
            st.coef[k] += c;
            return;
          }
        st.node[st.count] = std::int16_t(n);
        st.coef[st.count++] = c;
      };
      const int c = pageIndex(i, j);
      if (p_.seed_model) {
        if (!(ix && iy)) continue;
        put(c, S(2) / hx_ + S(2) / hy_);
        put(pageIndex(i + 1, j), -S(1) / hx_);
        put(pageIndex(i - 1, j), -S(1) / hx_);
        put(pageIndex(i, j + 1), -S(1) / hy_);
        put(pageIndex(i, j - 1), -S(1) / hy_);
        st.weight = 1;
      } else {
        if (!ix && !iy) continue;
        // At a clamped column (i = 1 of a clamped sheet) the clamp fixes the slope: a mirrored
        // ghost node doubles the second difference over half the vertex's area, which puts the
        // clamp at column 1 to second order (a plain stencil would clamp at column 1/2).
        const bool clamp_edge = p_.sheet && p_.clamp == book::Clamp::X0 && i == 1;
        if (ix) {
          const S k = (clamp_edge ? S(2) : S(1)) / (hx_ * hx_);
          put(c, -2 * k);
          put(pageIndex(i + 1, j), k);
          put(pageIndex(i - 1, j), k);
        }
        if (iy) {
          const S k = S(1) / (hy_ * hy_);
          put(c, -2 * k);
          put(pageIndex(i, j + 1), k);
          put(pageIndex(i, j - 1), k);
        }
        const S area = hx_ * hy_ * (i == 0 || i == QX || clamp_edge ? S(0.5) : S(1)) *
                       (j == 0 || j == QY ? S(0.5) : S(1));
        st.weight = S(0.5) * area;
      }
      stencils_.push_back(st);
    }
  // Block bending: the turning vector L_i = (x_{i+1} - x_i)/l_b - (x_i - x_{i-1})/l_a at inner
  // nodes of each chain. Physical: (B_block H / 2) sum |L_i|^2 / lbar, i.e. (B H/2) int k^2 ds.
  if (!p_.sheet) {
    auto chainStencil = [&](int prev, int n, int next, std::int8_t owner) {
      const S la = (x_[mid(n)] - x_[mid(prev)]).norm(), lb = (x_[mid(next)] - x_[mid(n)]).norm();
      Stencil st;
      st.owner = owner;
      st.count = 3;
      st.node[0] = std::int16_t(mid(prev));
      st.node[1] = std::int16_t(mid(n));
      st.node[2] = std::int16_t(mid(next));
      st.coef[0] = S(1) / la;
      st.coef[1] = -(S(1) / la + S(1) / lb);
      st.coef[2] = S(1) / lb;
      st.weight = p_.seed_model ? S(1) : S(p_.height) / (la + lb);
      stencils_.push_back(st);
    };
    for (int k = 1; k < b1_; ++k) chainStencil(k - 1, k, k + 1, 1);
    for (int k = b2_ + 1; k + 1 < nm_; ++k) chainStencil(k - 1, k, k + 1, 2);
  }
  // Soft isometry edges of the page grid. Physical: k_m * A_e / (8 l0^4) per edge so that a
  // strain e costs (k_m / 2) e^2 per unit area; boundary edges own half the area.
  for (int i = 0; i < kNx; ++i)
    for (int j = 0; j < kNy; ++j) {
      auto edge = [&](int a, int b, S l0, bool boundary) {
        Edge e;
        e.i = std::int16_t(a);
        e.j = std::int16_t(b);
        e.l0 = l0;
        if (p_.seed_model)
          e.w = S(p_.iso3d);
        else
          e.w = S(p_.iso3d) * hx_ * hy_ * (boundary ? S(0.5) : S(1)) / (8 * l0 * l0 * l0 * l0);
        edges_.push_back(e);
      };
      if (i < QX) edge(pageIndex(i, j), pageIndex(i + 1, j), hx_, j == 0 || j == QY);
      if (j < QY) edge(pageIndex(i, j), pageIndex(i, j + 1), hy_, i == 0 || i == QX);
    }
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::updateMassesAndWeights() {
  const double leaf = p_.leaf_mass();
  // Page: lumped by area (corners 1/4, edges 1/2 of an inner node) or, seed, uniformly.
  for (int i = 0; i < kNx; ++i)
    for (int j = 0; j < kNy; ++j) {
      double share;
      if (p_.uniform_mass)
        share = 1.0 / kPage;
      else
        share = (i == 0 || i == QX ? 0.5 : 1.0) * (j == 0 || j == QY ? 0.5 : 1.0) / (QX * QY);
      mass_[pageIndex(i, j)] = S(leaf * held_ * share);
    }
  stencil_scale_[0] = S(p_.bend3d * held_);
  pos_w_ = S(p_.pos * held_);
  if (p_.sheet) return;

  const bool soft = p_.cover == book::CoverType::Soft;
  const double cover_mass_each = p_.cover_areal_density * p_.width * p_.height;
  for (int k = 0; k < nm_ + nc_; ++k) mass_[kPage + k] = 0;
  for (int s = 0; s < 2; ++s) {
    const Side side = s == 0 ? Side::Left : Side::Right;
    const int leaves = s == 0 ? left_ : right_;
    // An empty block keeps a token mass and stiffness so its midline stays well posed.
    const double eff = std::max(double(leaves), 0.1);
    double block_mass = eff * leaf + (soft ? cover_mass_each : 0.0);
    const int len = chainLength(side);
    double total = 0;
    for (int k = 0; k + 1 < len; ++k) total += double((x_[chainNode(side, k + 1)] - x_[chainNode(side, k)]).norm());
    for (int k = 0; k + 1 < len; ++k) {
      const double l = double((x_[chainNode(side, k + 1)] - x_[chainNode(side, k)]).norm());
      const S m = S(0.5 * block_mass * l / total);
      mass_[chainNode(side, k)] += m;
      mass_[chainNode(side, k + 1)] += m;
    }
    const double stiff = p_.seed_model ? p_.bend2d
                                       : p_.bend2d * eff + (soft ? p_.cover_bending_stiffness : 0.0);
    stencil_scale_[1 + s] = S(stiff);
    glue_w_[s] = S(p_.seed_model ? p_.glue : p_.glue * eff);
  }
  if (nc_ == 2) {
    const double board = p_.cover_areal_density * (p_.width + p_.cover_overhang) * p_.height;
    mass_[cov(0)] = S(0.5 * board);
    mass_[cov(1)] = S(0.5 * board);
    mass_[mid(b1_)] += S(0.5 * board);
    mass_[mid(b2_)] += S(0.5 * board);
  }
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::addPageRows(System& sys) {
  auto dog = [&](std::initializer_list<int> star, int a, int b, int c, int d) {
    Row r;
    r.kind = RowKind::Dog;
    int k = 0;
    for (int n : star) r.node[k++] = std::int16_t(n);
    r.a = std::int8_t(a);
    r.b = std::int8_t(b);
    r.c = std::int8_t(c);
    r.d = std::int8_t(d);
    bool any_free = false;
    for (int q = 0; q < 5; ++q)
      if (r.node[q] >= 0)
        for (int cc = 0; cc < 3; ++cc) any_free |= !fixed_[r.node[q]][cc];
    if (any_free) sys.rows.push_back(r);
  };
  for (int i = 0; i < kNx; ++i)
    for (int j = 0; j < kNy; ++j) {
      const int c = pageIndex(i, j);
      const bool ix = i > 0 && i < QX, iy = j > 0 && j < QY;
      if (ix && iy) {
        // Star: 1 = x+, 2 = y+, 3 = x-, 4 = y-. Consecutive angles equal:
        // c(y+,x+) = c(x-,y+) = c(x-,y-) = c(x+,y-).
        const auto star = {c, pageIndex(i + 1, j), pageIndex(i, j + 1), pageIndex(i - 1, j),
                           pageIndex(i, j - 1)};
        dog(star, 2, 1, 3, 2);
        dog(star, 3, 2, 3, 4);
        dog(star, 3, 4, 1, 4);
      } else if (ix) {  // bottom or top edge: the inward edge makes equal angles with both sides
        dog({c, pageIndex(i + 1, j), pageIndex(i - 1, j), pageIndex(i, j == 0 ? 1 : QY - 1)}, 1, 3,
            2, 3);
      } else if (iy) {  // binding/clamped or free edge
        dog({c, pageIndex(i, j + 1), pageIndex(i, j - 1), pageIndex(i == 0 ? 1 : QX - 1, j)}, 1, 3,
            2, 3);
      }
    }
  if (!p_.sheet)
    for (int j = 0; j < kNy; ++j)
      for (RowKind k : {RowKind::BindX, RowKind::BindY}) {
        Row r;
        r.kind = k;
        r.node[0] = std::int16_t(pageIndex(0, j));
        r.node[1] = std::int16_t(mid(b1_));
        r.node[2] = std::int16_t(mid(b2_));
        sys.rows.push_back(r);
      }
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::addBlockRows(System& sys) {
  for (int k = 0; k + 1 < nm_; ++k) {
    Row r;
    r.kind = RowKind::Iso2D;
    r.node[0] = std::int16_t(mid(k));
    r.node[1] = std::int16_t(mid(k + 1));
    r.l0 = seg_l0_[k];
    sys.rows.push_back(r);
  }
  for (int c = 0; c < nc_; ++c) {
    Row r;
    r.kind = RowKind::Iso2D;
    r.node[0] = std::int16_t(mid(c == 0 ? b1_ : b2_));
    r.node[1] = std::int16_t(cov(c));
    r.l0 = seg_l0_[nm_ - 1 + c];
    sys.rows.push_back(r);
  }
  for (RowKind k : {RowKind::FixX}) {  // Y of the binding nodes is fixed outright (setupBook)
    Row r;
    r.kind = k;
    r.node[0] = std::int16_t(mid(b1_));
    r.node[1] = std::int16_t(mid(b2_));
    sys.rows.push_back(r);
  }
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::buildSystem(System& sys, bool with_page) {
  sys.with_page = with_page;
  for (auto& d : sys.dof) d = {-1, -1, -1};
  sys.free_nodes.clear();
  int next = 0;
  auto number = [&](int n) {
    bool any = false;
    for (int c = 0; c < 3; ++c)
      if (!fixed_[n][c]) {
        sys.dof[n][c] = next++;
        any = true;
      }
    if (any) sys.free_nodes.push_back(std::int16_t(n));
  };
  for (int k = 0; k < nm_ + nc_; ++k) number(kPage + k);
  if (with_page)
    for (int n = 0; n < kPage; ++n) number(n);
  sys.nprimal = next;
  sys.rows.clear();
  if (nm_ > 0) addBlockRows(sys);
  if (with_page) addPageRows(sys);

  // The pattern: every entry the assembly can touch, found by assembling once.
  solver::KktPattern pattern;
  pattern.num_primal = sys.nprimal;
  pattern.n = sys.nprimal + int(sys.rows.size());
  detail::PatternSink<S> sink{&pattern.entries};
  std::vector<S> scratch_grad(sys.nprimal), scratch_c(sys.rows.size()), zero_l(sys.rows.size(), S(0));
  evalPotentials(x_.data(), &sys, scratch_grad.data(), &sink, nullptr);
  evalConstraints(x_.data(), sys, scratch_c.data(), &sink, p_.constraint_hessian, zero_l.data(),
                  &sink);
  sys.ldlt.analyze(pattern);
  sys.rhs.assign(pattern.n, 0);
  sys.grad.assign(sys.nprimal, 0);
  sys.cval.assign(sys.rows.size(), 0);
  sys.mu.assign(sys.rows.size(), 0);
  if (int(dx_.size()) < pattern.n) dx_.assign(pattern.n, 0);
  lambda_.assign(std::max(lambda_.size(), sys.rows.size()), 0);
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::presettle() {
  // Let the blocks find their rest shape before the first frame (start-up work, not a frame).
  // The glue is ramped in so the flat start rises smoothly instead of flipping over.
  const std::array<S, 2> glue = glue_w_;
  constexpr int kRamp = 240;
  for (int k = 0; k < 4000 && (k < kRamp || !resting_); ++k) {
    const S ramp = std::min(S(1), S(k + 1) / S(kRamp));
    glue_w_ = {glue[0] * ramp, glue[1] * ramp};
    resting_ = false;
    step();
  }
  glue_w_ = glue;
  for (int n = 0; n < kMaxNodes; ++n) vel_[n].setZero();
}

// ---------------------------------------------------------------- potentials and constraints

template <class S, int QX, int QY>
template <class Sink>
S BookSim<S, QX, QY>::evalPotentials(const V3* x, System* sys, S* grad, Sink* hess,
                                     const S*) const {
  const auto& dof = sys->dof;
  auto addG = [&](int n, int c, S v) {
    const int d = dof[n][c];
    if (grad && d >= 0) grad[d] += v;
  };
  auto addH = [&](int a, int b, const auto& block, int dims) {
    if (!hess) return;
    for (int r = 0; r < dims; ++r)
      for (int c = (a == b ? r : 0); c < dims; ++c) {
        const int i = dof[a][r], j = dof[b][c];
        if (i >= 0 && j >= 0) hess->add(i, j, block(r, c));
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
    // The reader's grab: w |x_i - p|^2.
    for (int s = 0; s < kMaxGrabs; ++s) {
      const int n = grabs_[s].node;
      if (n < 0) continue;
      const V3 d = x[n] - grab_target_[s];
      energy += pos_w_ * d.squaredNorm();
      for (int c = 0; c < 3; ++c) addG(n, c, 2 * pos_w_ * d[c]);
      const M3 hh = 2 * pos_w_ * M3::Identity();
      addH(n, n, hh, 3);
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
  return evalPotentials<detail::NullSink<S>>(x, const_cast<System*>(&cur()), nullptr, nullptr,
                                             nullptr);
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
  for (int r = 0; r < int(sys.rows.size()); ++r) {
    const Row& row = sys.rows[r];
    auto J = [&](int n, int c, S v) {
      const int d = dof[n][c];
      if (jac && d >= 0) jac->add(np + r, d, v);
    };
    const S lam = lambda ? lambda[r] : S(0);
    const bool wh = with_hessian && hess != nullptr;
    switch (row.kind) {
      case RowKind::Dog: {
        V3 star[5];
        for (int k = 0; k < 5; ++k) star[k] = x[row.node[k] >= 0 ? row.node[k] : row.node[0]];
        const auto t = DogRow<S>::eval(star, row.a, row.b, row.c, row.d, wh);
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
                  if (i >= 0 && j >= 0) hess->add(i, j, lam * t.hess[k][l](a, b));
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
      case RowKind::FixX:
      case RowKind::FixY: {
        const int c = row.kind == RowKind::FixX ? 0 : 1;
        cval[r] = S(0.5) * (x[row.node[0]][c] + x[row.node[1]][c]) - fix_point_[c];
        J(row.node[0], c, S(0.5));
        J(row.node[1], c, S(0.5));
        break;
      }
    }
  }
}

template <class S, int QX, int QY>
S BookSim<S, QX, QY>::rowValue(const V3* x, const Row& row) const {
  switch (row.kind) {
    case RowKind::Dog: {
      auto cosAt = [&](int a, int b) {
        const V3 p = x[row.node[0]];
        return (p - x[row.node[a]]).normalized().dot((p - x[row.node[b]]).normalized());
      };
      return cosAt(row.a, row.b) - cosAt(row.c, row.d);
    }
    case RowKind::Iso2D:
      return squaredLengthDefect<S, 2>((x[row.node[0]] - x[row.node[1]]).template head<2>(),
                                       row.l0);
    case RowKind::BindX:
    case RowKind::BindY: {
      const int c = row.kind == RowKind::BindX ? 0 : 1;
      const S q = bindingQ();
      return x[row.node[0]][c] - ((1 - q) * x[row.node[1]][c] + q * x[row.node[2]][c]);
    }
    case RowKind::FixX:
    case RowKind::FixY: {
      const int c = row.kind == RowKind::FixX ? 0 : 1;
      return S(0.5) * (x[row.node[0]][c] + x[row.node[1]][c]) - fix_point_[c];
    }
  }
  return 0;
}

template <class S, int QX, int QY>
S BookSim<S, QX, QY>::meritPenalty(const V3* x, const System& sys) const {
  S sum = 0;
  for (int r = 0; r < int(sys.rows.size()); ++r) sum += sys.mu[r] * std::abs(rowValue(x, sys.rows[r]));
  return sum;
}

// ---------------------------------------------------------------- the step

template <class S, int QX, int QY>
StepInfo BookSim<S, QX, QY>::step() {
  using clock = std::chrono::steady_clock;
  StepInfo info;
  info.dt = double(h_);
  if (resting_) {  // nothing moves: a book at rest costs nothing
    info.at_rest = true;
    return info;
  }
  info.solved = true;
  System& sys = cur();
  const int np = sys.nprimal, nr = int(sys.rows.size());
  for (std::int16_t n : sys.free_nodes) {
    xprev_[n] = x_[n];
    xpred_[n] = x_[n] + h_ * vel_[n];
    xstart_[n] = x_[n];
  }
  xtrial_ = x_;  // fixed nodes (a clamp) take part in the trial energies as they are
  keepGrabTargetsOutOfBlocks();
  detail::SolverSink<S> sink{&sys.ldlt};
  const bool ch = p_.constraint_hessian;
  for (int it = 0; it < p_.newton_iterations; ++it) {
    const auto t0 = clock::now();
    sys.ldlt.setZero();
    std::fill(sys.grad.begin(), sys.grad.end(), S(0));
    const S e0 = evalPotentials(x_.data(), &sys, sys.grad.data(), &sink, nullptr);
    evalConstraints(x_.data(), sys, sys.cval.data(), &sink, ch, lambda_.data(), &sink);
    for (int i = 0; i < np; ++i) sys.rhs[i] = -sys.grad[i];
    for (int r = 0; r < nr; ++r) sys.rhs[np + r] = -sys.cval[r];
    const auto t1 = clock::now();
    info.t_assembly += detail::seconds(t0, t1);
    bool ok = false;
    if (ext_ == nullptr) {
      ok = sys.ldlt.factor();
      const auto t2 = clock::now();
      sys.ldlt.solve(sys.rhs.data());
      info.t_factor += detail::seconds(t1, t2);
      info.t_solve += detail::seconds(t2, clock::now());
      info.inertia_corrections += sys.ldlt.stats().inertia_corrections;
      info.kkt_residual = sys.ldlt.stats().relative_residual;
    } else {
      ok = solveOutside(sys, info);
    }
    const auto t3 = clock::now();
    ++info.newton_iterations;
    bool finite = ok;
    for (int i = 0; i < np + nr && finite; ++i) finite = std::isfinite(sys.rhs[i]);
    if (!finite) {
      info.finite = false;
      break;
    }
    // Merit: phi = E + sum mu_r |C_r| with mu_r >= |lambda_r| (Nocedal & Wright 18.32).
    S dphi = 0, pen0 = 0;
    for (int i = 0; i < np; ++i) dphi += sys.grad[i] * sys.rhs[i];
    for (int r = 0; r < nr; ++r) {
      const S lam = sys.rhs[np + r];
      lambda_[r] = lam;
      sys.mu[r] = S(1.1) * std::abs(lam);
      pen0 += sys.mu[r] * std::abs(sys.cval[r]);
    }
    dphi -= pen0;
    const S phi0 = e0 + pen0;
    S alpha = 1;
    S step_max = 0;
    for (int ls = 0; ls <= detail::kMaxHalvings; ++ls) {
      for (std::int16_t n : sys.free_nodes)
        for (int c = 0; c < 3; ++c) {
          const int d = sys.dof[n][c];
          xtrial_[n][c] = d >= 0 ? x_[n][c] + alpha * sys.rhs[d] : x_[n][c];
        }
      const S phi = energy(xtrial_.data()) + meritPenalty(xtrial_.data(), sys);
      if (phi <= phi0 + S(1e-4) * alpha * std::min(dphi, S(0)) || ls == detail::kMaxHalvings) break;
      alpha *= S(0.5);
      ++info.line_search_halvings;
    }
    for (std::int16_t n : sys.free_nodes) {
      step_max = std::max(step_max, (xtrial_[n] - x_[n]).cwiseAbs().maxCoeff());
      x_[n] = xtrial_[n];
    }
    info.t_line_search += detail::seconds(t3, clock::now());
    if (p_.newton_iterations > 1 && step_max < S(1e-7)) break;  // converged (0.1 um)
  }
  if (!info.finite || !allFinite()) {
    // Never let a bad solve into the state: keep the start of the step and stop the motion.
    info.finite = false;
    for (std::int16_t n : sys.free_nodes) {
      x_[n] = xstart_[n];
      vel_[n].setZero();
    }
    std::fill(lambda_.begin(), lambda_.end(), S(0));
  }
  const auto tc = clock::now();
  if (!p_.sheet) collide();
  info.t_collisions = detail::seconds(tc, clock::now());

  S vmax = 0, vpage = 0;
  for (std::int16_t n : sys.free_nodes) {
    vel_[n] = (x_[n] - xprev_[n]) / h_;
    const S v = vel_[n].norm();
    vmax = std::max(vmax, v);
    if (isPage(n)) vpage = std::max(vpage, v);
  }
  S cres = 0;
  for (int r = 0; r < nr; ++r) cres = std::max(cres, std::abs(rowValue(x_.data(), sys.rows[r])));
  info.constraint_residual = double(cres);
  info.max_speed = double(vmax);

  if (page_active_ && !p_.sheet) {
    // When the page has come to rest is the turn lifecycle's decision (src/reader): it gets the
    // facts. The fore-edge test walks the block surfaces, so it runs only while nothing holds
    // the page.
    info.page_speed = double(vpage);
    info.fore_edge_lying = !grabbed() && foreEdgeLying();
  } else if (!grabbed()) {
    rest_frames_ = vmax < S(detail::kRestSpeed) ? rest_frames_ + 1 : 0;
    if (rest_frames_ >= detail::kRestFrames) resting_ = true;
  }
  info.at_rest = resting_;
  return info;
}

template <class S, int QX, int QY>
bool BookSim<S, QX, QY>::solveOutside(System& sys, StepInfo& info) {
  const int n = sys.ldlt.size();
  ext_entries_.clear();
  sys.ldlt.exportLower(ext_entries_);
  ext_rhs_.assign(sys.rhs.begin(), sys.rhs.begin() + n);
  double tf = 0, ts = 0, res = 1;
  const bool ok = ext_->solve(sys.with_page ? kWithPage : kBlocksOnly, n, sys.nprimal,
                              ext_entries_, ext_rhs_, tf, ts, res);
  for (int i = 0; i < n; ++i) sys.rhs[i] = S(ext_rhs_[i]);
  info.t_factor += tf;
  info.t_solve += ts;
  info.kkt_residual = res;
  return ok;
}

// State layout: a header of counts that must match, then the per-node arrays, then the rest.
template <class S, int QX, int QY>
void BookSim<S, QX, QY>::saveState(std::vector<double>& out) const {
  out.clear();
  out.push_back(double(QX));
  out.push_back(double(QY));
  out.push_back(double(nm_));
  out.push_back(double(nc_));
  out.push_back(double(lambda_.size()));
  for (const auto* a : {&x_, &xprev_, &vel_})
    for (const V3& v : *a)
      for (int c = 0; c < 3; ++c) out.push_back(double(v[c]));
  for (S l : lambda_) out.push_back(double(l));
  for (S m : mass_) out.push_back(double(m));
  for (S w : stencil_scale_) out.push_back(double(w));
  for (S w : glue_w_) out.push_back(double(w));
  out.push_back(double(pos_w_));
  for (int v : {left_, right_, held_, int(page_active_), int(resting_), rest_frames_,
                int(source_)})
    out.push_back(double(v));
  for (int g = 0; g < kMaxGrabs; ++g) {
    out.push_back(double(grabs_[g].node));
    for (int c = 0; c < 3; ++c) out.push_back(grabs_[g].target[c]);
    for (int c = 0; c < 3; ++c) out.push_back(double(grab_target_[g][c]));
  }
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::loadState(const std::vector<double>& in) {
  const std::size_t need =
      5 + 3 * 3 * std::size_t(kMaxNodes) + lambda_.size() + kMaxNodes + 3 + 2 + 1 + 7 + 7 * kMaxGrabs;
  if (in.size() != need || in[0] != QX || in[1] != QY || in[2] != nm_ || in[3] != nc_ ||
      in[4] != double(lambda_.size()))
    throw std::invalid_argument("BookSim::loadState: the state is of another scene or grid");
  std::size_t k = 5;
  for (auto* a : {&x_, &xprev_, &vel_})
    for (V3& v : *a)
      for (int c = 0; c < 3; ++c) v[c] = S(in[k++]);
  for (S& l : lambda_) l = S(in[k++]);
  for (S& m : mass_) m = S(in[k++]);
  for (S& w : stencil_scale_) w = S(in[k++]);
  for (S& w : glue_w_) w = S(in[k++]);
  pos_w_ = S(in[k++]);
  left_ = int(in[k++]);
  right_ = int(in[k++]);
  held_ = int(in[k++]);
  page_active_ = in[k++] != 0;
  resting_ = in[k++] != 0;
  rest_frames_ = int(in[k++]);
  source_ = in[k++] != 0 ? Side::Right : Side::Left;
  for (int g = 0; g < kMaxGrabs; ++g) {
    grabs_[g].node = int(in[k++]);
    for (int c = 0; c < 3; ++c) grabs_[g].target[c] = in[k++];
    for (int c = 0; c < 3; ++c) grab_target_[g][c] = S(in[k++]);
  }
}

template <class S, int QX, int QY>
int BookSim<S, QX, QY>::topSurface(Side side, Surface& pts) const {
  // The block's top leaf is glued to the binding edge next to the active page (the left block
  // fills [0, L] of the edge, the page [L, L + n], the right block the rest); from there the
  // surface follows the midline nodes offset by the block's thickness along their normals. Near
  // the binding this gives the sheared profile of a real block.
  const S held = page_active_ ? S(held_) : S(0);
  const S q = (S(left_) + (side == Side::Right ? held : S(0))) / S(std::max(p_.leaves, 1));
  pts[0] = (1 - q) * x_[mid(b1_)].template head<2>() + q * x_[mid(b2_)].template head<2>();
  const S t = blockT(side);
  const int len = chainLength(side);
  for (int k = 1; k < len; ++k) {
    V2 n = chainNormal(side, k - 1);
    if (k + 1 < len) n = (n + chainNormal(side, k)).normalized();
    pts[k] = x_[chainNode(side, k)].template head<2>() + t * n;
  }
  return len;
}

template <class S, int QX, int QY>
S BookSim<S, QX, QY>::surfaceGap(const V2& p, const Surface* tops, const int* counts) const {
  // Smallest clearance of p above the table or a block's top surface, for a page of this
  // thickness; only segments whose span contains p count, down to kSlabMargin below the block.
  const S half_page = S(0.5) * S(held_) * thick_;
  S gap = p[1] - (base_ + half_page);
  for (int s = 0; s < 2; ++s) {
    const S depth = blockT(s == 0 ? Side::Left : Side::Right) + S(detail::kSlabMargin);
    for (int k = 0; k + 1 < counts[s]; ++k) {
      const V2 a = tops[s][k], b = tops[s][k + 1];
      const S len2 = (b - a).squaredNorm();
      if (len2 <= S(0)) continue;
      const S t = (p - a).dot(b - a) / len2;
      if (t < 0 || t > 1) continue;
      const V2 d = (b - a) / std::sqrt(len2);
      const V2 n = s == 0 ? V2(d[1], -d[0]) : V2(-d[1], d[0]);
      const S h = (p - a).dot(n);
      if (h >= -depth) gap = std::min(gap, h - half_page);
    }
  }
  return gap;
}

template <class S, int QX, int QY>
bool BookSim<S, QX, QY>::foreEdgeLying() const {
  Surface tops[2];
  const int counts[2] = {topSurface(Side::Left, tops[0]), topSurface(Side::Right, tops[1])};
  for (int j = 0; j < kNy; ++j)
    if (surfaceGap(x_[pageIndex(QX, j)].template head<2>(), tops, counts) > S(detail::kLyingGap))
      return false;
  return true;
}

template <class S, int QX, int QY>
bool BookSim<S, QX, QY>::allFinite() const {
  for (std::int16_t n : cur().free_nodes)
    if (!x_[n].allFinite()) return false;
  return true;
}

// ---------------------------------------------------------------- collisions (Sec. 3.4)

template <class S, int QX, int QY>
typename BookSim<S, QX, QY>::V2 BookSim<S, QX, QY>::chainNormal(Side side, int k) const {
  const V2 a = x_[chainNode(side, k)].template head<2>(), b = x_[chainNode(side, k + 1)].template head<2>();
  const V2 d = (b - a).normalized();
  // Leaves stack towards the middle of the book: the page side of the left chain (walked from
  // the binding outwards) is on its right, of the right chain on its left.
  return side == Side::Left ? V2(d[1], -d[0]) : V2(-d[1], d[0]);
}

template <class S, int QX, int QY>
bool BookSim<S, QX, QY>::pushOut(V2& p, const V2& a, const V2& b, const V2& n, S need, S depth) {
  // Pushes p, lying between `depth` below and `need` above segment (a, b), out along the
  // segment's normal n to `need` above it; only where p projects onto the segment.
  const V2 ab = b - a;
  const S len2 = ab.squaredNorm();
  if (len2 <= S(0)) return false;
  const S t = (p - a).dot(ab) / len2;
  if (t < 0 || t > 1) return false;
  const S d = (p - a).dot(n);
  if (d >= need || d < -depth) return false;
  p += (need - d) * n;
  return true;
}

template <class S, int QX, int QY>
bool BookSim<S, QX, QY>::pushOutOfBlocks(V2& p, const Surface* tops, const int* counts, S need) const {
  // Lifts p to `need` above both blocks' top surfaces, down to kSlabMargin below a block.
  bool moved = false;
  for (int s = 0; s < 2; ++s) {
    const S depth = blockT(s == 0 ? Side::Left : Side::Right) + S(detail::kSlabMargin);
    for (int k = 0; k + 1 < counts[s]; ++k) {
      const V2 a = tops[s][k], b = tops[s][k + 1];
      const V2 d = (b - a).normalized();
      moved |= pushOut(p, a, b, s == 0 ? V2(d[1], -d[0]) : V2(-d[1], d[0]), need, depth);
    }
  }
  return moved;
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::collide() {
  const S half_page = S(0.5) * S(held_) * thick_;
  for (int pass = 0; pass < 3; ++pass) {
    bool moved = false;
    if (page_active_) {
      Surface tops[2];
      const int counts[2] = {topSurface(Side::Left, tops[0]), topSurface(Side::Right, tops[1])};
      for (int i = 1; i < kNx; ++i)
        for (int j = 0; j < kNy; ++j) {
          V3& x = x_[pageIndex(i, j)];
          V2 p = x.template head<2>();
          moved |= pushOutOfBlocks(p, tops, counts, half_page);
          if (p[1] < base_ + half_page) {
            p[1] = base_ + half_page;
            moved = true;
          }
          x.template head<2>() = p;
        }
      // The reverse test (seed Sec. 3.4): a convex corner of a block's top surface must not poke
      // through a page edge between two nodes. Measured along the block's normal at the corner;
      // the edge's two nodes share the correction so the edge point over the corner clears it.
      for (int s = 0; s < 2; ++s)
        for (int k = 1; k + 1 < counts[s]; ++k) {
          const V2 q = tops[s][k];
          const V2 d0 = (tops[s][k] - tops[s][k - 1]).normalized(), d1 = (tops[s][k + 1] - tops[s][k]).normalized();
          V2 n = s == 0 ? V2(d0[1] + d1[1], -d0[0] - d1[0]) : V2(-d0[1] - d1[1], d0[0] + d1[0]);
          if (n.squaredNorm() <= S(0)) continue;
          n.normalize();
          for (int i = 1; i + 1 < kNx; ++i)
            for (int j = 0; j < kNy; ++j) {
              V3& xa = x_[pageIndex(i, j)];
              V3& xb = x_[pageIndex(i + 1, j)];
              const V2 a = xa.template head<2>(), e = xb.template head<2>() - a;
              // q + mu n = a + lambda e
              const S det = e[0] * n[1] - e[1] * n[0];
              if (std::abs(det) < S(1e-12)) continue;
              const V2 r = q - a;
              const S lambda = (r[0] * n[1] - r[1] * n[0]) / det;
              const S mu = (r[0] * e[1] - r[1] * e[0]) / det;
              if (lambda <= 0 || lambda >= 1) continue;
              if (mu >= half_page || mu < -(blockT(s == 0 ? Side::Left : Side::Right) + S(detail::kSlabMargin)))
                continue;
              const V2 delta = (half_page - mu) * n;
              const S w = S(1) / ((1 - lambda) * (1 - lambda) + lambda * lambda);
              xa.template head<2>() += w * (1 - lambda) * delta;
              xb.template head<2>() += w * lambda * delta;
              moved = true;
            }
        }
    }
    // Blocks against the boards, boards and blocks against the table.
    for (int c = 0; c < nc_; ++c) {
      const Side side = c == 0 ? Side::Left : Side::Right;
      const V2 a = x_[chainNode(side, 0)].template head<2>(), b = x_[cov(c)].template head<2>();
      const V2 d = (b - a).normalized();
      const V2 n = side == Side::Left ? V2(d[1], -d[0]) : V2(-d[1], d[0]);
      for (int k = 1; k < chainLength(side); ++k) {
        V2 p = x_[chainNode(side, k)].template head<2>();
        if (pushOut(p, a, b, n, S(0.5) * base_, S(0.5) * base_ + S(detail::kSlabMargin))) {
          x_[chainNode(side, k)].template head<2>() = p;
          moved = true;
        }
      }
      if (x_[cov(c)][1] < S(0.5) * base_) {
        x_[cov(c)][1] = S(0.5) * base_;
        moved = true;
      }
    }
    for (int k = 0; k < nm_; ++k)
      if (x_[mid(k)][1] < base_) {
        x_[mid(k)][1] = base_;
        moved = true;
      }
    // The blocks cannot pass each other: a block may stand upright at the binding but not fold
    // over it (strong glue on a light block would otherwise flip it onto the other one).
    if (nm_ > 0) {
      const V2 b1 = x_[mid(b1_)].template head<2>(), b2 = x_[mid(b2_)].template head<2>();
      const V2 t = (b2 - b1).normalized();
      for (int k = 0; k < nm_; ++k) {
        if (k == b1_ || k == b2_) continue;
        V2 p = x_[mid(k)].template head<2>();
        const S along = k < b1_ ? (p - b1).dot(t) : (p - b2).dot(t);
        if ((k < b1_ && along > 0) || (k > b2_ && along < 0)) {
          p -= along * t;
          x_[mid(k)].template head<2>() = p;
          moved = true;
        }
      }
    }
    if (!moved) break;
  }
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::keepGrabTargetsOutOfBlocks() {
  // The tent over the book keeps the reader's targets reachable; this is the simulation's own
  // guard for any target: never aim a grabbed node into a block, where the hand and the
  // collisions would fight every frame.
  if (!page_active_ || p_.sheet) return;
  Surface tops[2];
  const int counts[2] = {topSurface(Side::Left, tops[0]), topSurface(Side::Right, tops[1])};
  const S clearance = S(0.5) * S(held_) * thick_ + S(0.002);
  for (int g = 0; g < kMaxGrabs; ++g) {
    if (grabs_[g].node < 0) continue;
    V2 p = grab_target_[g].template head<2>();
    for (int pass = 0; pass < 2; ++pass) pushOutOfBlocks(p, tops, counts, clearance);
    p[1] = std::max(p[1], base_ + clearance);
    grab_target_[g].template head<2>() = p;
  }
}

// ---------------------------------------------------------------- the reader's hand

template <class S, int QX, int QY>
bool BookSim<S, QX, QY>::beginActivePage(Side side, int leaves) {
  if (p_.sheet || page_active_ || leaves < 1) return false;
  int& block = side == Side::Left ? left_ : right_;
  if (block < leaves) return false;
  block -= leaves;
  held_ = leaves;
  source_ = side;
  placePageOnBlock(side);
  page_active_ = true;
  updateMassesAndWeights();
  std::fill(lambda_.begin(), lambda_.end(), S(0));
  wake();
  return true;
}

template <class S, int QX, int QY>
bool BookSim<S, QX, QY>::setActiveLeaves(int leaves) {
  if (!page_active_ || p_.sheet || leaves < 1) return false;
  int& block = source_ == Side::Left ? left_ : right_;
  const int more = leaves - held_;
  if (more > block) return false;
  block -= more;
  held_ = leaves;
  updateMassesAndWeights();
  wake();
  return true;
}

template <class S, int QX, int QY>
Side BookSim<S, QX, QY>::mergeActivePage() {
  if (!page_active_ || p_.sheet) return Side::Left;
  // The page joins the block on whose side its fore-edge lies.
  S xs = 0;
  for (int j = 0; j < kNy; ++j) xs += x_[pageIndex(QX, j)][0];
  const Side side = xs / S(kNy) < fix_point_[0] ? Side::Left : Side::Right;
  (side == Side::Left ? left_ : right_) += held_;
  page_active_ = false;
  for (auto& g : grabs_) g.node = -1;
  updateMassesAndWeights();
  wake();
  return side;
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::placePageOnBlock(Side side) {
  // The page starts on the block's top surface: the midline offset by the block's thickness and
  // half the page's, walked from the binding outwards and sampled at the page's grid spacing.
  Surface path;
  const int count = topSurface(side, path);
  // Lift the surface by half the page's thickness; the first point is the page's own binding.
  const S half_page = S(0.5) * S(held_) * thick_;
  const S q = bindingQ();
  const V2 start = (1 - q) * x_[mid(b1_)].template head<2>() + q * x_[mid(b2_)].template head<2>();
  for (int k = 1; k < count; ++k) {
    const V2 d = (path[k] - path[k - 1]).normalized();
    path[k] += half_page * (side == Side::Left ? V2(d[1], -d[0]) : V2(-d[1], d[0]));
  }
  path[0] = start;
  int seg = 0;
  S walked = 0;  // arc length at path[seg]
  for (int i = 0; i < kNx; ++i) {
    const S s = S(i) * hx_;
    while (seg + 2 < count && walked + (path[seg + 1] - path[seg]).norm() < s) {
      walked += (path[seg + 1] - path[seg]).norm();
      ++seg;
    }
    const V2 dir = (path[seg + 1] - path[seg]).normalized();
    const V2 p = path[seg] + (s - walked) * dir;  // extrapolates past the block's end
    for (int j = 0; j < kNy; ++j) {
      const int n = pageIndex(i, j);
      x_[n] = V3(p[0], p[1], S(j) * hy_);
      xprev_[n] = x_[n];
      xpred_[n] = x_[n];
      vel_[n].setZero();
    }
  }
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::setGrab(int slot, int node, const Eigen::Vector3d& target) {
  if (slot < 0 || slot >= kMaxGrabs) return;
  if (!page_active_ || node < 0 || node >= kPage || !target.allFinite()) {
    grabs_[slot].node = -1;  // an unusable grab is no grab: the page stays safe
    return;
  }
  grabs_[slot].node = node;
  grabs_[slot].target = target;
  grab_target_[slot] = target.cast<S>();
  wake();
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::releaseGrab(int slot) {
  if (slot < 0 || slot >= kMaxGrabs) return;
  grabs_[slot].node = -1;
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::cancelGrab(int slot) {
  if (slot < 0 || slot >= kMaxGrabs || grabs_[slot].node < 0) return;
  grabs_[slot].node = -1;
  for (int n = 0; n < kPage; ++n) vel_[n].setZero();
  wake();
}

template <class S, int QX, int QY>
bool BookSim<S, QX, QY>::grabbed() const {
  for (const auto& g : grabs_)
    if (g.node >= 0) return true;
  return false;
}

// ---------------------------------------------------------------- read-outs and probes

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
  bytes += (seg_l0_.capacity() + dx_.capacity() + lambda_.capacity()) * sizeof(S);
  for (const System& s : sys_) {
    bytes += s.rows.capacity() * sizeof(Row) + s.free_nodes.capacity() * sizeof(std::int16_t);
    bytes += (s.rhs.capacity() + s.grad.capacity() + s.cval.capacity() + s.mu.capacity()) * sizeof(S);
    bytes += std::size_t(s.ldlt.envelopeSize()) * 2 * sizeof(S) + std::size_t(s.ldlt.size()) * 48;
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
  evalPotentials<detail::NullSink<S>>(x_.data(), &sys, grad.data(), nullptr, nullptr);
  for (int i = 0; i < sys.nprimal; ++i) g[i] = double(grad[i]);
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::constraintValues(double* c) const {
  const System& sys = cur();
  for (int r = 0; r < int(sys.rows.size()); ++r) c[r] = double(rowValue(x_.data(), sys.rows[r]));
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
  evalPotentials(x_.data(), &sys, grad.data(), &sink, nullptr);
  evalConstraints(x_.data(), sys, cv.data(), &sink, lambda != nullptr, lam.data(), &sink);
  h = full.topLeftCorner(np, np);
  j = full.bottomLeftCorner(nr, np);
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::assembleStepSystem(std::vector<double>& rhs) {
  System& sys = cur();
  const auto prev = xprev_, pred = xpred_;
  for (std::int16_t n : sys.free_nodes) {
    xprev_[n] = x_[n];
    xpred_[n] = x_[n] + h_ * vel_[n];
  }
  detail::SolverSink<S> sink{&sys.ldlt};
  sys.ldlt.setZero();
  std::fill(sys.grad.begin(), sys.grad.end(), S(0));
  evalPotentials(x_.data(), &sys, sys.grad.data(), &sink, nullptr);
  evalConstraints(x_.data(), sys, sys.cval.data(), &sink, p_.constraint_hessian, lambda_.data(), &sink);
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
}

}  // namespace folio::sim
