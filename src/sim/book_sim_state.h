#pragma once
// BookSim: the dynamic state as numbers (saveState / loadState);
// part of book_sim.h, which includes it.
#include <stdexcept>

namespace folio::sim {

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
    out.push_back(grabs_[g].a);
    out.push_back(grabs_[g].b);
    for (int c = 0; c < 3; ++c) out.push_back(grabs_[g].target[c]);
    for (int c = 0; c < 3; ++c) out.push_back(double(grab_target_[g][c]));
  }
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::loadState(const std::vector<double>& in) {
  const std::size_t need =
      5 + 3 * 3 * std::size_t(kMaxNodes) + lambda_.size() + kMaxNodes + 3 + 2 + 1 + 7 +
      9 * kMaxGrabs;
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
    grabs_[g].a = in[k++];
    grabs_[g].b = in[k++];
    for (int c = 0; c < 3; ++c) grabs_[g].target[c] = in[k++];
    for (int c = 0; c < 3; ++c) grab_target_[g][c] = S(in[k++]);
  }
}

}  // namespace folio::sim
