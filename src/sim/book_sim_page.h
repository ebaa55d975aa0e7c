#pragma once
// BookSim: the active page and the reader's hand on it; part of book_sim.h, which includes it.
namespace folio::sim {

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
    path[k] += half_page * sideNormal(side, d);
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
  setGrabPoint(slot, node, 0.0, 0.0, target);
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::setGrabPoint(int slot, int node, double a, double b,
                                      const Eigen::Vector3d& target) {
  if (slot < 0 || slot >= kMaxGrabs) return;
  const bool in_cell = a >= 0.0 && a <= 1.0 && b >= 0.0 && b <= 1.0;  // false for NaN
  const bool point = in_cell && (a > 0.0 || b > 0.0);
  const int i = node / kNy, j = node % kNy;
  const bool interior_cell = i >= 1 && i + 1 <= QX - 1 && j >= 1 && j + 1 <= QY - 1;
  if (!page_active_ || node < 0 || node >= kPage || !target.allFinite() || !in_cell ||
      (point && !interior_cell)) {
    grabs_[slot].node = -1;  // an unusable grab is no grab: the page stays safe
    return;
  }
  grabs_[slot].node = node;
  grabs_[slot].a = a;
  grabs_[slot].b = b;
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

}  // namespace folio::sim
