#pragma once
// BookSim: the time step (one implicit Euler step, Newton with a merit line search);
// part of book_sim.h, which includes it.
#include <chrono>
#include <cmath>

namespace folio::sim {

namespace detail {

inline double seconds(std::chrono::steady_clock::time_point a,
                      std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

constexpr double kRestSpeed = 2e-4;   // m/s: below this for kRestFrames the scene is at rest
constexpr int kRestFrames = 5;
constexpr int kMaxHalvings = 10;
// One Newton iteration a step is the default; a step whose DOG rows are still off by more than
// kCorrectDog after its iterations and the collisions gets up to SimParams::max_corrections more
// (a light page dragged onto the left block: the collision projection of single nodes left the
// cosine rows 0.29 off).
constexpr double kCorrectDog = 0.05;
// The same for the metric rows (binding, fix, block segments; m): a light block swung up by its
// glue (a 1-leaf block at 1000x glue after a merge) rotates so far in one step that its segment
// rows were 1 mm off after the one linearized step. Ten times what a 200-leaf turn leaves.
constexpr double kCorrectMetric = 2e-4;  // m
// A released page whose fore-edge lies on a block is also iterated on (the same corrections)
// until no node moves more than this in an iteration: one Newton step a frame against the
// contacts can fall into a small limit cycle near the binding (0.05-0.15 mm a frame, period two
// or three, for the 15 frames until the merge); a few more iterations bring it to rest.
constexpr double kSettleStep = 1e-5;  // m

}  // namespace detail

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
  const bool glue_ramping = rampGlue();
  System& sys = cur();
  const int np = sys.nprimal, nr = int(sys.rows.size());
  for (std::int16_t n : sys.free_nodes) {
    xprev_[n] = x_[n];
    xpred_[n] = x_[n] + h_ * vel_[n];
    xstart_[n] = x_[n];
  }
  xtrial_ = x_;  // fixed nodes (a clamp) take part in the trial energies as they are
  keepGrabTargetsOutOfBlocks();
  findContacts();
  const bool settling = page_active_ && !p_.sheet && !grabbed() && foreEdgeLying();
  S step_max = 0;  // largest node move of the last iteration
  for (int it = 0; it < p_.newton_iterations + p_.max_corrections; ++it) {
    if (it >= p_.newton_iterations) {  // a correction: only while the DOG rows are far off
      // after the collisions (their projection moves single nodes: the rows it breaks are the
      // ones a correction must restore, with the contacts where the projection put them).
      if (!p_.sheet) collide();
      constraintValuesAt(x_.data(), sys, scratch_.data());
      const RowResiduals res = rowResiduals(sys, scratch_.data());
      if (!(res.dog > S(detail::kCorrectDog)) && !(res.metric > S(detail::kCorrectMetric)) &&
          !(settling && step_max > S(detail::kSettleStep)))
        break;
      ++info.corrections;
    }
    const auto t0 = clock::now();
    // The constraint Hessian from the second iteration on: the last step's multipliers belong
    // to a configuration the collisions and the hand have moved since.
    const bool with_multipliers = it > 0;
    const S e0 = assembleNewtonSystem(sys, Assembly::Slots, with_multipliers);
    for (int i = 0; i < np; ++i) sys.rhs[i] = -sys.grad[i];
    for (int r = 0; r < nr; ++r) sys.rhs[np + r] = -sys.cval[r];
    const auto t1 = clock::now();
    info.t_assembly += detail::seconds(t0, t1);
    bool ok = false;
    if (ext_ == nullptr) {
      ok = factorNewtonSystem(sys, info, with_multipliers);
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
    step_max = 0;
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
  const bool contacts = contactsInStep();
  for (std::int16_t n : sys.free_nodes) {
    vel_[n] = (x_[n] - xprev_[n]) / h_;
    if (contacts && isPage(n)) {
      // Paper does not bounce: a node the contact's penalty still presses (inside its skin) keeps
      // no velocity away from the surface, or the stiff spring's push-back of an unconverged
      // step becomes a rebound, and a landed page's free edges flap on the block.
      const Contact& ct = contact_[n];
      if (ct.active && ct.normal.dot(x_[n].template head<2>() - ct.point) < S(0)) {
        const S vn = ct.normal.dot(vel_[n].template head<2>());
        if (vn > S(0)) vel_[n].template head<2>() -= vn * ct.normal;
      }
    }
    const S v = vel_[n].norm();
    vmax = std::max(vmax, v);
    if (isPage(n)) vpage = std::max(vpage, v);
  }
  constraintValuesAt(x_.data(), sys, scratch_.data());
  const RowResiduals res = rowResiduals(sys, scratch_.data());
  info.constraint_residual = double(res.all);
  info.dog_residual = double(res.dog);
  info.metric_residual = double(res.metric);
  info.max_speed = double(vmax);

  if (page_active_ && !p_.sheet) {
    // When the page has come to rest is the turn lifecycle's decision (src/reader): it gets the
    // facts. The fore-edge test walks the block surfaces, so it runs only while nothing holds
    // the page.
    info.page_speed = double(vpage);
    info.fore_edge_lying = !grabbed() && foreEdgeLying();
  } else if (!grabbed()) {
    rest_frames_ = vmax < S(detail::kRestSpeed) && !glue_ramping ? rest_frames_ + 1 : 0;
    if (rest_frames_ >= detail::kRestFrames) resting_ = true;
  }
  info.at_rest = resting_;
  return info;
}

template <class S, int QX, int QY>
typename BookSim<S, QX, QY>::RowResiduals BookSim<S, QX, QY>::rowResiduals(const System& sys,
                                                                            const S* cval) const {
  RowResiduals out;
  for (int r = 0; r < int(sys.rows.size()); ++r) {
    const S v = std::abs(cval[r]);
    out.all = std::max(out.all, v);
    const Row& row = sys.rows[r];
    if (row.kind == RowKind::Dog)
      out.dog = std::max(out.dog, v);
    else  // Iso2D holds |e|^2 - l0^2: its length defect is about that over 2 l0
      out.metric = std::max(out.metric, row.kind == RowKind::Iso2D ? v / (2 * row.l0) : v);
  }
  return out;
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

template <class S, int QX, int QY>
bool BookSim<S, QX, QY>::allFinite() const {
  for (std::int16_t n : cur().free_nodes)
    if (!x_[n].allFinite()) return false;
  return true;
}

}  // namespace folio::sim
