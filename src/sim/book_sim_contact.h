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
bool BookSim<S, QX, QY>::pushOutOfBlocks(V2& p, const Surface* tops, const int* counts, S need) const {
  // Lifts p to `need` above both blocks' top surfaces, down to kSlabMargin below a block.
  bool moved = false;
  for (int s = 0; s < 2; ++s) {
    const S depth = blockT(s == 0 ? Side::Left : Side::Right) + S(detail::kSlabMargin);
    for (int k = 0; k + 1 < counts[s]; ++k) {
      const V2 a = tops[s][k], b = tops[s][k + 1];
      const V2 d = (b - a).normalized();
      moved |= pushOut(p, a, b, sideNormal(s == 0 ? Side::Left : Side::Right, d), need, depth);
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
          V2 n = sideNormal(s == 0 ? Side::Left : Side::Right, d0 + d1);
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

}  // namespace folio::sim
