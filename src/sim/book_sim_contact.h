#pragma once
// BookSim: the block surfaces and the collisions against them (seed Sec. 3.4);
// part of book_sim.h, which includes it.
#include <cmath>

namespace folio::sim {

namespace detail {

// m: how far below a block's top surface a page node is still pushed out. Below a block is under
// the book, where the page never belongs, so this can be generous; only the segment's own span
// (projection parameter in [0, 1]) limits which segment acts.
constexpr double kSlabMargin = 0.03;
constexpr double kLyingGap = 0.003;   // m: a fore-edge this close to a surface lies on it
// The contacts inside the step (findContacts, evalContacts). A node's plane lies kContactSkin
// above the clearance the collisions keep, and its stiffness per unit of the node's mass
// (1/s^2) lets gravity press it only kContactSag into that skin: at rest a page lies
// kContactSkin - kContactSag above the surface and the collisions after the step have nothing
// to do. A node takes part when it is within kContactReach of a surface, plus twice what its
// velocity and gravity can move it in the step.
constexpr double kContactSkin = 5e-5;  // m
constexpr double kContactSag = 2.5e-5;  // m
constexpr double kContactStiffness = 9.81 / kContactSag;
constexpr double kContactReach = 2e-3;  // m

}  // namespace detail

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
void BookSim<S, QX, QY>::blockSurface(Side side, BlockSurface& out) const {
  // The mesh draws the surfaces the contacts use, so the page never shows sunk into a block.
  out.count = 0;
  out.thickness = double(blockT(side));
  if (nm_ == 0) return;
  Surface top;
  out.count = topSurface(side, top);
  for (int k = 0; k < out.count; ++k) {
    out.midline[k] = x_[chainNode(side, k)].template head<2>().template cast<double>();
    out.top[k] = top[k].template cast<double>();
  }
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
      const V2 n = sideNormal(s == 0 ? Side::Left : Side::Right, d);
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
typename BookSim<S, QX, QY>::V2 BookSim<S, QX, QY>::chainNormal(Side side, int k) const {
  const V2 a = x_[chainNode(side, k)].template head<2>(), b = x_[chainNode(side, k + 1)].template head<2>();
  return sideNormal(side, (b - a).normalized());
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
void BookSim<S, QX, QY>::topSegments(const Surface* tops, const int* counts,
                                     TopSegments& out) const {
  for (int s = 0; s < 2; ++s) {
    const Side side = s == 0 ? Side::Left : Side::Right;
    out.depth[s] = blockT(side) + S(detail::kSlabMargin);
    out.count[s] = std::max(counts[s] - 1, 0);
    for (int k = 0; k < out.count[s]; ++k) {
      typename TopSegments::Segment& g = out.seg[s * kMaxMidline + k];
      g.a = tops[s][k];
      g.ab = tops[s][k + 1] - g.a;
      g.len2 = g.ab.squaredNorm();
      g.normal = sideNormal(side, g.ab.normalized());
    }
  }
}

template <class S, int QX, int QY>
bool BookSim<S, QX, QY>::pushOutOfBlocks(V2& p, const TopSegments& segs, S need) {
  // Lifts p to `need` above both blocks' top surfaces, down to kSlabMargin below a block: as
  // pushOut, segment by segment, only where p projects onto the segment.
  bool moved = false;
  for (int s = 0; s < 2; ++s)
    for (int k = 0; k < segs.count[s]; ++k) {
      const typename TopSegments::Segment& g = segs.seg[s * kMaxMidline + k];
      if (g.len2 <= S(0)) continue;
      const S t = (p - g.a).dot(g.ab) / g.len2;
      if (t < 0 || t > 1) continue;
      const S d = (p - g.a).dot(g.normal);
      if (d >= need || d < -segs.depth[s]) continue;
      p += (need - d) * g.normal;
      moved = true;
    }
  return moved;
}

template <class S, int QX, int QY>
bool BookSim<S, QX, QY>::cornerNormal(Side side, const Surface& top, int k, V2& n) {
  // Along the bisector of the two segments at corner k (1 <= k < count - 1) of a top surface.
  const V2 d0 = (top[k] - top[k - 1]).normalized(), d1 = (top[k + 1] - top[k]).normalized();
  n = sideNormal(side, d0 + d1);
  if (n.squaredNorm() <= S(0)) return false;
  n.normalize();
  return true;
}

template <class S, int QX, int QY>
bool BookSim<S, QX, QY>::edgeOverCorner(const V2& q, const V2& n, const V2& a, const V2& e, S& lambda,
                                        S& mu) {
  // q + mu n = a + lambda e: where the line from corner q along n meets the edge from a along e.
  const S det = e[0] * n[1] - e[1] * n[0];
  if (std::abs(det) < S(1e-12)) return false;
  const V2 r = q - a;
  lambda = (r[0] * n[1] - r[1] * n[0]) / det;
  mu = (r[0] * e[1] - r[1] * e[0]) / det;
  return true;
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::findContacts() {
  // Each page node's nearest surface below it: the table, the top segment of a block whose span
  // holds the node (down to kSlabMargin below the block, as surfaceGap), or past a segment's end
  // its end point seen from the node (a block corner, rounded).
  for (Contact& c : contact_) c.active = false;
  for (auto& row : edge_contact_)
    for (EdgeContact& c : row) c.active = false;
  if (!page_active_ || p_.sheet || !contactsInStep()) return;
  Surface tops[2];
  const int counts[2] = {topSurface(Side::Left, tops[0]), topSurface(Side::Right, tops[1])};
  const S half_page = S(0.5) * S(held_) * thick_;
  const S lift = half_page + S(detail::kContactSkin);
  const S fall = S(p_.gravity) * h_ * h_;
  for (int i = 1; i < kNx; ++i)
    for (int j = 0; j < kNy; ++j) {
      const int node = pageIndex(i, j);
      const V2 p = x_[node].template head<2>();
      Contact c;
      c.point = V2(0, base_ + lift);
      S gap = p[1] - (base_ + half_page);
      for (int s = 0; s < 2; ++s) {
        const Side side = s == 0 ? Side::Left : Side::Right;
        const S depth = blockT(side) + S(detail::kSlabMargin);
        for (int k = 0; k + 1 < counts[s]; ++k) {
          const V2 a = tops[s][k], b = tops[s][k + 1];
          const S len2 = (b - a).squaredNorm();
          if (len2 <= S(0)) continue;
          const S t = (p - a).dot(b - a) / len2;
          const V2 n = sideNormal(side, (b - a) / std::sqrt(len2));
          V2 q = a, normal = n;
          S h;
          if (t >= 0 && t <= 1) {  // over the segment: its plane
            h = (p - a).dot(n);
            if (h < -depth) continue;
          } else {  // past its end: the end point, seen from p (a rounded corner)
            q = t < 0 ? a : b;
            const V2 v = p - q;
            h = v.norm();
            if (!(v.dot(n) > 0) || !(h > 0)) continue;
            normal = v / h;
          }
          if (h - half_page >= gap) continue;
          gap = h - half_page;
          c.point = q + lift * normal;
          c.normal = normal;
        }
      }
      const S reach = S(detail::kContactReach) + 2 * (h_ * vel_[node].template head<2>().norm() + fall);
      c.active = gap < reach;
      contact_[node] = c;
    }
  // The edges over a convex corner of a block's top (as collide's reverse test finds them),
  // measured along the block's normal at the corner; the nearest corner under each edge.
  for (int s = 0; s < 2; ++s) {
    const Side side = s == 0 ? Side::Left : Side::Right;
    const S depth = blockT(side) + S(detail::kSlabMargin);
    for (int k = 1; k + 1 < counts[s]; ++k) {
      const V2 q = tops[s][k];
      V2 n;
      if (!cornerNormal(side, tops[s], k, n)) continue;
      for (int i = 1; i < QX; ++i)
        for (int j = 0; j < kNy; ++j) {
          const int na = pageIndex(i, j), nb = pageIndex(i + 1, j);
          const V2 a = x_[na].template head<2>(), e = x_[nb].template head<2>() - a;
          S lambda, mu;
          if (!edgeOverCorner(q, n, a, e, lambda, mu)) continue;
          if (lambda <= 0 || lambda >= 1 || mu < -depth) continue;
          const S v = std::max(vel_[na].template head<2>().norm(), vel_[nb].template head<2>().norm());
          const S reach = S(detail::kContactReach) + 2 * (h_ * v + fall);
          EdgeContact& c = edge_contact_[i][j];
          const S gap = mu - half_page;
          if (gap >= reach) continue;
          // A corner found before for this edge stays if the edge is closer to it.
          if (c.active && gap >= c.normal.dot(a + c.lambda * e - c.point) + (lift - half_page)) continue;
          c.point = q + lift * n;
          c.normal = n;
          c.lambda = lambda;
          c.active = true;
        }
    }
  }
}

template <class S, int QX, int QY>
template <class Sink>
S BookSim<S, QX, QY>::evalContacts(const V3* x, const System& sys, S* grad, Sink* hess) const {
  // A pass of its own (its own slot list): a scene whose contacts are not in the step skips it.
  if (!sys.with_page) return 0;
  const auto& dof = sys.dof;
  auto addG = [&](int n, int c, S v) {
    const int d = dof[n][c];
    if (grad && d >= 0) grad[d] += v;
  };
  auto addH = [&](int a, int b, const Mat<S, 2>& block) {
    if (!hess) return;
    for (int r = 0; r < 2; ++r)
      for (int c = (a == b ? r : 0); c < 2; ++c) {
        const int i = dof[a][r], j = dof[b][c];
        if (i >= 0 && j >= 0) hess->add(i, j, block(r, c));
      }
  };
  S energy = 0;
  // Contact with the surface under each page node (findContacts): a one-sided quadratic
  // penalty whose stiffness per unit mass lets gravity press a node only kContactSag into its
  // skin. Every page node's block is added, zero when apart, so the slot lists stay fixed.
  const S k_unit = S(detail::kContactStiffness);
  for (int i = 1; i < kNx; ++i)
    for (int j = 0; j < kNy; ++j) {
      const int n = pageIndex(i, j);
      const Contact& ct = contact_[n];
      const S gap = ct.active ? ct.normal.dot(x[n].template head<2>() - ct.point) : S(1);
      Mat<S, 2> hh = Mat<S, 2>::Zero();
      if (gap < 0) {
        const S k = k_unit * mass_[n];
        energy += S(0.5) * k * gap * gap;
        addG(n, 0, k * gap * ct.normal[0]);
        addG(n, 1, k * gap * ct.normal[1]);
        hh = k * ct.normal * ct.normal.transpose();
      }
      addH(n, n, hh);
    }
  // The same for the edges over a block's convex corner: the edge's point over it is
  // (1 - lambda) x_a + lambda x_b.
  for (int i = 1; i < QX; ++i)
    for (int j = 0; j < kNy; ++j) {
      const int a = pageIndex(i, j), b = pageIndex(i + 1, j);
      const EdgeContact& ct = edge_contact_[i][j];
      const S l = ct.lambda;
      const S gap = ct.active
                        ? ct.normal.dot((1 - l) * x[a].template head<2>() + l * x[b].template head<2>() - ct.point)
                        : S(1);
      Mat<S, 2> nn = Mat<S, 2>::Zero();
      if (gap < 0) {
        const S k = k_unit * ((1 - l) * mass_[a] + l * mass_[b]);
        energy += S(0.5) * k * gap * gap;
        for (int c = 0; c < 2; ++c) {
          addG(a, c, k * gap * (1 - l) * ct.normal[c]);
          addG(b, c, k * gap * l * ct.normal[c]);
        }
        nn = k * ct.normal * ct.normal.transpose();
      }
      const Mat<S, 2> haa = (1 - l) * (1 - l) * nn, hbb = l * l * nn, hab = l * (1 - l) * nn;
      addH(a, a, haa);
      addH(b, b, hbb);
      addH(a, b, hab);
    }
  return energy;
}

template <class S, int QX, int QY>
bool BookSim<S, QX, QY>::collide() {
  const S half_page = S(0.5) * S(held_) * thick_;
  for (int pass = 0; pass < 3; ++pass) {
    bool moved = false;
    if (page_active_) {
      Surface tops[2];
      const int counts[2] = {topSurface(Side::Left, tops[0]), topSurface(Side::Right, tops[1])};
      TopSegments segments;
      topSegments(tops, counts, segments);
      for (int i = 1; i < kNx; ++i)
        for (int j = 0; j < kNy; ++j) {
          V3& x = x_[pageIndex(i, j)];
          V2 p = x.template head<2>();
          moved |= pushOutOfBlocks(p, segments, half_page);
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
          V2 n;
          if (!cornerNormal(s == 0 ? Side::Left : Side::Right, tops[s], k, n)) continue;
          for (int i = 1; i + 1 < kNx; ++i)
            for (int j = 0; j < kNy; ++j) {
              V3& xa = x_[pageIndex(i, j)];
              V3& xb = x_[pageIndex(i + 1, j)];
              const V2 a = xa.template head<2>(), e = xb.template head<2>() - a;
              S lambda, mu;
              if (!edgeOverCorner(q, n, a, e, lambda, mu)) continue;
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
      const V2 n = sideNormal(side, d);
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
    if (!moved) return true;
  }
  return false;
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
  TopSegments segments;
  topSegments(tops, counts, segments);
  for (int g = 0; g < kMaxGrabs; ++g) {
    if (grabs_[g].node < 0) continue;
    V2 p = grab_target_[g].template head<2>();
    for (int pass = 0; pass < 2; ++pass) pushOutOfBlocks(p, segments, clearance);
    p[1] = std::max(p[1], base_ + clearance);
    grab_target_[g].template head<2>() = p;
  }
}

}  // namespace folio::sim
