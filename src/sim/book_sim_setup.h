#pragma once
// BookSim: set-up of the scene, its terms and its two KKT systems;
// part of book_sim.h, which includes it.
#include <algorithm>

namespace folio::sim {

namespace detail {
// s: a block's glue rises to a merged leaf's share over this long (presettle's ramp is 4 s).
constexpr double kGlueRampSeconds = 0.5;
}  // namespace detail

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
  // Page bending. Physical: (B/2) sum_v A_v |D2x p + D2y p|^2 with central second differences,
  // A_v the vertex's area, which converges to (B/2) int (k1 + k2)^2 dA. On a free edge the
  // difference across it is the inward neighbour's (one-sided), in a square of its own: without it
  // the edges' half cells stored no curvature across the edge and the energy was first order (-1/QX
  // on a roll); summed with the along-edge difference it would mix two points in one |D2x + D2y|
  // and let an anticlastic edge cancel itself (a cantilever ~2 % too soft). The split drops the
  // cross term 2 p_xx . p_yy on the half cells: exact for rolls along the grid, first order (small)
  // for twisted ones. Seed: w sum over inner vertices of |sum_n (p - p_n) / l0|^2 (the DOG
  // Laplacian of Rabinovich et al.).
  const bool clamped = p_.sheet && p_.clamp == book::Clamp::X0;
  for (int i = 0; i < kNx; ++i)
    for (int j = 0; j < kNy; ++j) {
      const bool ix = i > 0 && i < QX, iy = j > 0 && j < QY;
      const int c = pageIndex(i, j);
      Stencil st;
      st.owner = 0;
      auto put = [&](int n, S coef) {
        for (int k = 0; k < st.count; ++k)
          if (st.node[k] == n) {
            st.coef[k] += coef;
            return;
          }
        st.node[st.count] = std::int16_t(n);
        st.coef[st.count++] = coef;
      };
      if (p_.seed_model) {
        if (!(ix && iy)) continue;
        put(c, S(2) / hx_ + S(2) / hy_);
        put(pageIndex(i + 1, j), -S(1) / hx_);
        put(pageIndex(i - 1, j), -S(1) / hx_);
        put(pageIndex(i, j + 1), -S(1) / hy_);
        put(pageIndex(i, j - 1), -S(1) / hy_);
        st.weight = 1;
        stencils_.push_back(st);
        continue;
      }
      if (clamped && i == 0) continue;  // behind the clamp (column 1)
      // At a clamped column (i = 1 of a clamped sheet) the clamp fixes the slope: a mirrored
      // ghost node doubles the second difference over half the vertex's area, which puts the
      // clamp at column 1 to second order (a plain stencil would clamp at column 1/2).
      const bool clamp_edge = clamped && i == 1;
      const S kx = (clamp_edge ? S(2) : S(1)) / (hx_ * hx_), ky = S(1) / (hy_ * hy_);
      const S area = hx_ * hy_ * (i == 0 || i == QX || clamp_edge ? S(0.5) : S(1)) *
                     (j == 0 || j == QY ? S(0.5) : S(1));
      // Second differences along x centred on column ci of row j, along y on row cj of column i.
      auto dxx = [&](int ci) {
        put(pageIndex(ci, j), -2 * kx);
        put(pageIndex(ci + 1, j), kx);
        put(pageIndex(ci - 1, j), kx);
      };
      auto dyy = [&](int cj) {
        put(pageIndex(i, cj), -2 * ky);
        put(pageIndex(i, cj + 1), ky);
        put(pageIndex(i, cj - 1), ky);
      };
      auto push = [&] {
        st.weight = S(0.5) * area;
        stencils_.push_back(st);
        st = Stencil{};
        st.owner = 0;
      };
      if (ix) dxx(i);
      if (iy) dyy(j);
      push();
      // A book's binding column (i = 0) is no free edge: it hangs on the binding, whose glue and
      // blocks hold the gutter. A term there made a 1000x stiff upright page fight the collision
      // projection at the gutter (stability AllWeightsX1000: residual 1.18, 27 mm deep).
      if (!ix && (p_.sheet || i == QX)) {
        dxx(i == 0 ? 1 : QX - 1);
        push();
      }
      if (!iy) {
        dyy(j == 0 ? 1 : QY - 1);
        push();
      }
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
  // The pull 2 w r at the reach r is grab_weights leaf weights a held leaf, as pos_w_ is pos.
  const double pull = p_.grab_weights * leaf * p_.gravity;
  grab_reach_ = S(pull > 0 && p_.pos > 0 ? pull / (2 * p_.pos) : 0.0);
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
    // A lost leaf takes its glue at once; a gained one is ramped in by step() (rampGlue).
    glue_w_[s] = std::min(glue_w_[s], glueTarget(s));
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
  evalPotentials(x_.data(), &sys, scratch_grad.data(), &sink);
  evalConstraints(x_.data(), sys, scratch_c.data(), &sink, p_.constraint_hessian, zero_l.data(),
                  &sink);
  if (with_page) {
    // A grab on a point of a cell (setGrabPoint) couples the cell's four corners: every interior
    // cell's, wherever a finger lands later (the bending's stars hold these pairs already).
    for (int i = 1; i + 1 <= QX - 1; ++i)
      for (int j = 1; j + 1 <= QY - 1; ++j) {
        const int corner[4] = {pageIndex(i, j), pageIndex(i + 1, j), pageIndex(i, j + 1),
                               pageIndex(i + 1, j + 1)};
        for (int k = 0; k < 4; ++k)
          for (int l = k + 1; l < 4; ++l)
            for (int r = 0; r < 3; ++r)
              for (int c = 0; c < 3; ++c)
                if (sys.dof[corner[k]][r] >= 0 && sys.dof[corner[l]][c] >= 0)
                  pattern.entries.emplace_back(sys.dof[corner[k]][r], sys.dof[corner[l]][c]);
      }
  }
  sys.ldlt.analyze(pattern);
  recordSlots(sys);
  sys.rhs.assign(pattern.n, 0);
  sys.grad.assign(sys.nprimal, 0);
  sys.cval.assign(sys.rows.size(), 0);
  sys.mu.assign(sys.rows.size(), 0);
  if (int(scratch_.size()) < pattern.n) scratch_.assign(pattern.n, 0);
  lambda_.assign(std::max(lambda_.size(), sys.rows.size()), 0);
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::presettle() {
  // Let the blocks find their rest shape before the first frame (start-up work, not a frame).
  // The glue is ramped in so the flat start rises smoothly instead of flipping over.
  const std::array<S, 2> glue = {glueTarget(0), glueTarget(1)};
  glue_ramp_ = false;
  constexpr int kRamp = 240;
  for (int k = 0; k < 4000 && (k < kRamp || !resting_); ++k) {
    const S ramp = std::min(S(1), S(k + 1) / S(kRamp));
    glue_w_ = {glue[0] * ramp, glue[1] * ramp};
    resting_ = false;
    step();
  }
  glue_w_ = glue;
  glue_ramp_ = true;
  for (int n = 0; n < kMaxNodes; ++n) vel_[n].setZero();
}

template <class S, int QX, int QY>
S BookSim<S, QX, QY>::glueTarget(int side) const {
  // Glue per leaf the block holds: an empty block is its cover alone, with no leaf glued to the
  // spine (its token mass and stiffness only keep the midline well posed). A token glue made the
  // empty cover of a 1-leaf book stand up at 1000x glue, and the hand pulled the page through it.
  if (p_.seed_model) return S(p_.glue);
  return S(p_.glue * double(side == 0 ? left_ : right_));
}

template <class S, int QX, int QY>
bool BookSim<S, QX, QY>::rampGlue() {
  // A leaf merged into a block brings its glue in over kGlueRampSeconds instead of at once:
  // a 1-leaf block gains all of its glue in one merge, which at 1000x glue threw the block up
  // from the table in one Newton step (its segment rows 9.7 mm off).
  if (!glue_ramp_) return false;
  bool ramping = false;
  for (int s = 0; s < 2; ++s) {
    const S target = glueTarget(s);
    if (!(glue_w_[s] < target)) continue;
    glue_w_[s] = std::min(target, glue_w_[s] + target * h_ / S(detail::kGlueRampSeconds));
    ramping = true;
  }
  return ramping;
}

}  // namespace folio::sim
