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
// until the collisions before a correction find the nodes where they found them before the last
// one (or, before the first, where the step started), to within this: one Newton step a frame
// against the contacts can fall into a small limit cycle near the binding (0.05-0.15 mm a frame,
// period two or three, for the 15 frames until the merge); a few more iterations bring it to rest.
// The test is on the nodes after the collisions, not on an iteration's own move: each iteration
// drops the blocks' midline nodes 3.5 mm (the table is not in it) and pulls the page over the
// block's corner near the binding 0.23 mm in, and the collisions undo both, so an iteration's own
// move never fell below this and every settling frame ran all max_corrections (the benchmark's
// turn: 240 corrections in 750 frames; 116 with this test, the dropped page's last frame 0.011 ->
// 0.002 mm).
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
  const bool settling = page_active_ && !p_.sheet && !grabbed() && foreEdgeLying();
  // A settling page's iterations know the block under it. Without, every iteration sank the lying
  // page by about g h^2 and the collisions lifted it back: the landing then depended on how many
  // iterations ran (the benchmark's peek: 2 corrections 0.8-1.3 mm back and forth a frame, 3
  // corrections 0.001 mm) and on the solve's rounding (3 corrections, solves refined to 5e-6
  // instead of 1e-6: 0.165 mm); with the contacts 0.03-0.08 mm for all of them.
  settle_contacts_ = settling && p_.max_corrections > 0;
  findContacts();
  S step_max = 0;  // largest node move of the last iteration
  // Set when the loop ends at a correction's test: the nodes are then where the collisions left
  // them, no pass of theirs would move them, and `checked` holds their rows.
  bool collided = false;
  RowResiduals checked;
  for (int it = 0; it < p_.newton_iterations + p_.max_corrections; ++it) {
    if (it >= p_.newton_iterations) {  // a correction: only while the DOG rows are far off
      // after the collisions (their projection moves single nodes: the rows it breaks are the
      // ones a correction must restore, with the contacts where the projection put them).
      const auto tc = clock::now();
      const bool clear = p_.sheet || collide();
      info.t_collisions += detail::seconds(tc, clock::now());
      constraintValuesAt(x_.data(), sys, scratch_.data());
      const RowResiduals res = rowResiduals(sys, scratch_.data());
      const bool rows_off = res.dog > S(detail::kCorrectDog) || res.metric > S(detail::kCorrectMetric);
      const bool first = it == p_.newton_iterations;
      const bool unsettled = settling && settlingMove(sys, first) > S(detail::kSettleStep);
      if (!rows_off && !unsettled) {
        collided = clear;
        checked = res;
        break;
      }
      ++info.corrections;
      if (rows_off && p_.project_corrections && !settling) {
        // Rows far off restored by a projection, not another Newton iteration: with the hand,
        // the inertia and gravity in it, a Newton correction also pulls the page on, and a page
        // crushed by a jumping hand or the collisions stayed crushed for all three (JumpingTarget,
        // SampleBookGlueX1000: DOG residual 0.5-0.9 at kkt_tolerance 1e-5, the same with 10
        // corrections). A settling page keeps the Newton corrections that bring it to rest.
        if (!projectOntoRows(sys, info, step_max)) break;
        continue;
      }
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
    const bool ok = solveNewtonSystem(sys, info, with_multipliers, t1);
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
    for (int ls = 0; ls <= detail::kMaxHalvings; ++ls) {
      setTrial(sys, alpha);
      const S phi = energy(xtrial_.data()) + meritPenalty(xtrial_.data(), sys);
      if (phi <= phi0 + S(1e-4) * alpha * std::min(dphi, S(0)) || ls == detail::kMaxHalvings) break;
      alpha *= S(0.5);
      ++info.line_search_halvings;
    }
    step_max = acceptTrial(sys);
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
    collided = false;
  }
  // The collisions after the step, unless the loop ended where they had already run to rest.
  // Rare today: a node pushed to exactly its clearance lands a rounding short of it, and each
  // pass pushes it again by 0 to 1e-9 m, so collide() mostly runs all its passes (5 of the 36
  // frames the device cost counts skip; aarch64 3.863 -> 3.834 M instructions a step).
  if (!collided) {
    const auto tc = clock::now();
    if (!p_.sheet) collide();
    info.t_collisions += detail::seconds(tc, clock::now());
  }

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
  if (!collided) {
    constraintValuesAt(x_.data(), sys, scratch_.data());
    checked = rowResiduals(sys, scratch_.data());
  }
  const RowResiduals& res = checked;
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
  settle_contacts_ = false;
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

// How far the collisions before a settling step's correction find the nodes from where they found
// them before the last correction (from the step's start before the first), and keeps them for
// the next.
template <class S, int QX, int QY>
S BookSim<S, QX, QY>::settlingMove(const System& sys, bool first) {
  const auto& ref = first ? xstart_ : xcollided_;
  S moved = 0;
  for (std::int16_t n : sys.free_nodes) {
    moved = std::max(moved, (x_[n] - ref[n]).norm());
    xcollided_[n] = x_[n];
  }
  return moved;
}

// The fast projection of Goldenthal et al. (2007, "Efficient simulation of inextensible cloth"):
// the smallest move in the mass metric, M / h^2, that satisfies the rows' linearization, here
// with the page's soft isometry in it too (restoring the DOG rows alone stretched a soft page:
// Bend3dX0_1's stretch 0.21 -> 0.57). The same KKT pattern and factorization as a Newton
// iteration, assembled by looked-up adds (it runs only when rows are far off); the move is halved
// until the rows' worst residual, in units of the bounds that ask for a correction, is lower than
// before it.
template <class S, int QX, int QY>
bool BookSim<S, QX, QY>::projectOntoRows(System& sys, StepInfo& info, S& moved) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const int np = sys.nprimal, nr = int(sys.rows.size());
  const auto& dof = sys.dof;
  sys.ldlt.setZero();
  for (int i = 0; i < np; ++i) sys.rhs[i] = 0;
  const S inertia = S(1) / (h_ * h_);
  for (std::int16_t n : sys.free_nodes)
    for (int c = 0; c < 3; ++c)
      if (dof[n][c] >= 0) sys.ldlt.add(dof[n][c], dof[n][c], mass_[n] * inertia);
  if (sys.with_page)
    for (const Edge& e : edges_) {
      const auto t = IsoEdge<S>::eval(x_[e.i] - x_[e.j], e.l0, e.w * S(held_), p_.project_hessian);
      for (int r = 0; r < 3; ++r) {
        const int ir = dof[e.i][r], jr = dof[e.j][r];
        if (ir >= 0) sys.rhs[ir] -= t.grad_e[r];
        if (jr >= 0) sys.rhs[jr] += t.grad_e[r];
        for (int c = 0; c < 3; ++c) {
          const int ic = dof[e.i][c], jc = dof[e.j][c];
          if (c >= r && ir >= 0 && ic >= 0) sys.ldlt.add(ir, ic, t.hess_e(r, c));
          if (c >= r && jr >= 0 && jc >= 0) sys.ldlt.add(jr, jc, t.hess_e(r, c));
          if (ir >= 0 && jc >= 0) sys.ldlt.add(ir, jc, -t.hess_e(r, c));
        }
      }
    }
  detail::SolverSink<S> sink{&sys.ldlt};
  evalConstraints(x_.data(), sys, sys.cval.data(), &sink, false, nullptr, &sink);
  for (int r = 0; r < nr; ++r) sys.rhs[np + r] = -sys.cval[r];
  const auto t1 = clock::now();
  info.t_assembly += detail::seconds(t0, t1);
  bool ok = solveNewtonSystem(sys, info, false, t1);
  ++info.newton_iterations;
  for (int i = 0; i < np && ok; ++i) ok = std::isfinite(sys.rhs[i]);
  if (!ok) return false;
  const auto t3 = clock::now();
  auto worst = [&](const S* cval) {
    const RowResiduals r = rowResiduals(sys, cval);
    return std::max(r.dog / S(detail::kCorrectDog), r.metric / S(detail::kCorrectMetric));
  };
  const S before = worst(sys.cval.data());
  S alpha = 1;
  for (int ls = 0;; ++ls) {
    setTrial(sys, alpha);
    constraintValuesAt(xtrial_.data(), sys, scratch_.data());
    if (worst(scratch_.data()) < before) break;
    if (ls == detail::kMaxHalvings) return false;
    alpha *= S(0.5);
    ++info.line_search_halvings;
  }
  moved = acceptTrial(sys);
  info.t_line_search += detail::seconds(t3, clock::now());
  return true;
}

template <class S, int QX, int QY>
void BookSim<S, QX, QY>::setTrial(const System& sys, S alpha) {
  for (std::int16_t n : sys.free_nodes)
    for (int c = 0; c < 3; ++c) {
      const int d = sys.dof[n][c];
      xtrial_[n][c] = d >= 0 ? x_[n][c] + alpha * sys.rhs[d] : x_[n][c];
    }
}

template <class S, int QX, int QY>
S BookSim<S, QX, QY>::acceptTrial(const System& sys) {
  S moved = 0;
  for (std::int16_t n : sys.free_nodes) {
    moved = std::max(moved, (xtrial_[n] - x_[n]).cwiseAbs().maxCoeff());
    x_[n] = xtrial_[n];
  }
  return moved;
}

template <class S, int QX, int QY>
bool BookSim<S, QX, QY>::solveNewtonSystem(System& sys, StepInfo& info, bool with_multipliers,
                                           std::chrono::steady_clock::time_point t1) {
  if (ext_ != nullptr) return solveOutside(sys, info);
  const bool ok = factorNewtonSystem(sys, info, with_multipliers);
  const auto t2 = std::chrono::steady_clock::now();
  sys.ldlt.solve(sys.rhs.data(), p_.kkt_tolerance);
  info.t_factor += detail::seconds(t1, t2);
  info.t_solve += detail::seconds(t2, std::chrono::steady_clock::now());
  info.inertia_corrections += sys.ldlt.stats().inertia_corrections;
  info.kkt_residual = sys.ldlt.stats().relative_residual;
  return ok;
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
