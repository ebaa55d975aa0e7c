#include "reader/reader.h"

#include <algorithm>
#include <cmath>

#include "book/leaf_images.h"

namespace folio::reader {
namespace {

constexpr int kHand = 0;  // the hand's slot for the primary finger and for synthesized turns

// Screen-third tap zones (KOReader uses quarters; thirds leave a middle for a later menu).
constexpr float kBackZone = 1.0f / 3.0f, kForwardZone = 2.0f / 3.0f;

// A synthesized turn grabs the page this far out along its width (the fore-edge side, where a
// reader's thumb takes a page) and at mid height.
constexpr float kTurnGrip = 0.9f;

// How far (page widths) the hand may run ahead of the paper it holds across the book
// (input::GestureDriver::setLead). Measured on the marker book at 320x240 through the spread
// camera, jumps from 0.80-0.85 to 0.10-0.20 across the screen after 17-300 ms: a lead of 0.1
// never turns (the target stays too near the node to lift it), 0.25-1.0 turn all 81, none (the
// old behaviour) 15 of 27 fail.
constexpr float kHandLead = 0.5f;

}  // namespace

Reader::Reader(sim::Simulation& sim, const view::Camera& touch_camera, const ReaderOptions& options)
    : sim_(sim), camera_(touch_camera), o_(options), gestures_(options.gestures),
      hand_(sim, touch_camera) {
  hand_.setLead(kHandLead * float(sim.params().width));
  last_saved_ = sim_.leftLeaves();
}

Eigen::Vector2f Reader::screenOf(const Eigen::Vector3f& world) const {
  return camera_.project(world);
}

void Reader::input(const input::TouchEvent* events, int count) {
  for (int e = 0; e < count; ++e) {
    const int n = gestures_.feed(events[e], intents_.data());
    for (int k = 0; k < n; ++k) apply(intents_[std::size_t(k)]);
  }
}

sim::StepInfo Reader::frame(double now_ms) {
  frame_ms_ = now_ms;
  const int n = gestures_.advance(now_ms, intents_.data());
  for (int k = 0; k < n; ++k) apply(intents_[std::size_t(k)]);

  animateTurn();
  if (queued_ != 0 && !sim_.hasActivePage() && !holding_) {
    const bool forward = queued_ > 0;
    queued_ += forward ? -1 : 1;
    startTurn(forward, now_ms);
  }

  if (sim_.hasActivePage()) {
    page_source_ = sim_.activeSource();
    page_leaves_ = sim_.activeLeaves();
    if (holding_ || sim_.grabbed()) stats_.grip_max = std::max(stats_.grip_max, page_leaves_);
  }
  hand_.follow();
  const sim::StepInfo info = turns_.step(sim_, holding_);
  ++steps_;
  if (info.merged) {
    hold_made_page_ = false;
    const sim::Side side = turns_.lastMergeSide();
    if (page_source_ == sim::Side::Right && side == sim::Side::Left) stats_.turns_forward += page_leaves_;
    if (page_source_ == sim::Side::Left && side == sim::Side::Right) stats_.turns_back += page_leaves_;
    save_pending_ = true;
  }
  sim_at_rest_ = info.at_rest;
  updateTransit(now_ms);
  return info;
}

void Reader::apply(const input::Intent& in) {
  switch (in.kind) {
    case input::IntentKind::Grab:
      turn_.active = false;  // a finger takes over a synthesized turn where it is
      holding_ = true;
      {
        const bool had_page = sim_.hasActivePage();
        hand_.press(kHand, in.x, in.y, in.t_ms);
        notePage(had_page);
      }
      break;
    case input::IntentKind::Drag:
      if (holding_) hand_.drag(kHand, in.x, in.y, in.t_ms);
      break;
    case input::IntentKind::Release:
      hand_.lift(kHand, in.t_ms);  // a flick is thrown: the hand follows through (follow())
      holding_ = hold_made_page_ = false;
      break;
    case input::IntentKind::Cancel:
      hand_.cancel(kHand);
      holding_ = hold_made_page_ = false;
      break;
    case input::IntentKind::Tap: {
      // The zones are the screen's: a mirrored camera (a right-to-left book) turns forward from
      // the left third. Drags and synthesized turns go through the camera and mirror by themselves.
      const float x = camera_.mirrored() ? 1.0f - in.x : in.x;
      if (x >= kForwardZone) startTurn(true, in.t_ms);
      else if (x < kBackZone) startTurn(false, in.t_ms);
      break;  // the middle third: nothing yet
    }
    case input::IntentKind::PageForward:
      startTurn(true, in.t_ms);
      break;
    case input::IntentKind::PageBack:
      startTurn(false, in.t_ms);
      break;
    case input::IntentKind::Swipe:
      changeGrip(in);
      break;
    case input::IntentKind::HoldGrow: {
      // A long press on a block lifts its top leaves as one stack, a leaf per grow interval.
      if (turn_.active) break;
      if (!sim_.hasActivePage()) {
        const std::optional<sim::Side> side = hand_.blockAt(in.x, in.y);
        if (!side || !sim_.beginActivePage(*side, 1)) break;
        notePage(false);
        hold_made_page_ = true;
        holding_ = true;
      }
      if (!hold_made_page_) break;  // a press on a page that was already falling: no stack
      const sim::Side src = sim_.activeSource();
      const int available = sim_.activeLeaves() + (src == sim::Side::Left ? sim_.leftLeaves() : sim_.rightLeaves());
      const int before = sim_.activeLeaves();
      sim_.setActiveLeaves(std::clamp(in.leaves, 1, available));
      gripChanged(before, in.t_ms);
      gestures_.limitGrowth(available);  // a finger resting on a thin block stops the timer
      break;
    }
  }
}

bool Reader::swipeTowardBinding(const input::Intent& s) const {
  // The binding line as drawn on screen: the spine's top edge from Z = 0 to Z = H, projected.
  const float top = float(sim_.tableHeight() +
                          std::max(sim_.blockThickness(sim::Side::Left), sim_.blockThickness(sim::Side::Right)));
  const Eigen::Vector2f a = screenOf({0.0f, top, 0.0f});
  const Eigen::Vector2f b = screenOf({0.0f, top, float(sim_.params().height)});
  // Work in pixels so that the screen's aspect does not tilt directions.
  const Eigen::Vector2f px(float(o_.gestures.screen_width_px), float(o_.gestures.screen_height_px));
  const Eigen::Vector2f pa = a.cwiseProduct(px), pb = b.cwiseProduct(px);
  const Eigen::Vector2f p0 = Eigen::Vector2f(s.x0, s.y0).cwiseProduct(px);
  const Eigen::Vector2f p1 = Eigen::Vector2f(s.x, s.y).cwiseProduct(px);
  const Eigen::Vector2f d = pb - pa;
  if (!d.allFinite() || d.squaredNorm() <= 0.0f) return false;
  // From the swipe's start toward its foot on the binding line.
  const Eigen::Vector2f foot = pa + d * ((p0 - pa).dot(d) / d.squaredNorm());
  return (p1 - p0).dot(foot - p0) > 0.0f;
}

void Reader::changeGrip(const input::Intent& swipe) {
  // Finger bookmarking needs a page in the primary finger's hand.
  if (!holding_ || !sim_.hasActivePage()) return;
  const int n = sim_.activeLeaves();
  if (swipeTowardBinding(swipe))
    sim_.setActiveLeaves(n + 1);  // false at the end of the block: the grip stays
  else if (n > 1)
    sim_.setActiveLeaves(n - 1);
  gripChanged(n, swipe.t_ms);
  stats_.grip_max = std::max(stats_.grip_max, sim_.activeLeaves());
}

void Reader::startTurn(bool forward, double t_ms) {
  if (holding_) return;  // a finger has the book: a tap elsewhere does not turn under it
  if (sim_.hasActivePage() || turn_.active) {
    // A page is still falling (or being turned): turn next, once it has landed.
    queued_ = std::clamp(queued_ + (forward ? 1 : -1), -kMaxQueuedTurns, kMaxQueuedTurns);
    return;
  }
  const sim::Side side = forward ? sim::Side::Right : sim::Side::Left;
  if ((forward ? sim_.rightLeaves() : sim_.leftLeaves()) < 1) return;  // the end of the book
  const float w = float(sim_.params().width), h = float(sim_.params().height);
  const float sign = forward ? 1.0f : -1.0f;
  const float top = float(sim_.tableHeight() + sim_.blockThickness(side));
  const Eigen::Vector2f from = screenOf({sign * kTurnGrip * w, top, 0.5f * h});
  const Eigen::Vector2f to = screenOf({-sign * kTurnGrip * w, top, 0.5f * h});
  if (!from.allFinite() || !to.allFinite()) return;
  const bool had_page = sim_.hasActivePage();
  const bool pressed = hand_.press(kHand, from.x(), from.y());
  notePage(had_page);
  if (!pressed) {
    hand_.lift(kHand);
    return;
  }
  // Started at t_ms, up to a frame before this one: that lateness counts as elapsed.
  turn_ = {true, simMs() - std::max(0.0, frame_ms_ - t_ms), from, to};
}

void Reader::notePage(bool had_page) {
  // A page just made active still lies where the simulation laid it on its block, the top of
  // the block it came from: the geometry every leaf of that block lies in (a leaf's thickness
  // lower for each leaf below). Saved before the first step moves it.
  if (had_page || !sim_.hasActivePage()) return;
  const int nx = sim_.gridX() + 1, ny = sim_.gridY() + 1;
  transit_ = {};
  transit_leaf_.active = false;
  lying_valid_ = nx * ny <= mesh::TransitLeaf::kMaxNodes;
  if (!lying_valid_) return;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) lying_[std::size_t(i * ny + j)] = sim_.pageNode(i, j).cast<float>();
  lying_leaves_ = sim_.activeLeaves();
}

void Reader::gripChanged(int before, double t_ms) {
  const int after = sim_.activeLeaves();
  if (after == before || !lying_valid_ || !sim_.hasActivePage()) return;
  const bool from_left = sim_.activeSource() == sim::Side::Left;
  const book::TransitImages leaf =
      book::gripChangeLeaf(sim_.leftLeaves(), before, after, from_left, sim_.params().leaves);
  if (leaf.leaf < 0) return;
  // One leaf on the way at a time: a change before the last one has arrived replaces it (that
  // leaf is where the simulation has it already, in the grip or in its block).
  transit_ = {true, after > before, leaf.leaf, t_ms, after > before ? 0.0f : 1.0f};
  transit_grip_ = std::max(before, after);
  transit_leaf_.recto_image = leaf.recto;
  transit_leaf_.verso_image = leaf.verso;
}

void Reader::updateTransit(double now_ms) {
  transit_leaf_.active = false;
  if (!transit_.active) return;
  const double u = o_.transit_ms > 0.0 ? (now_ms - transit_.start_ms) / o_.transit_ms : 1.0;
  if (!(u < 1.0) || !sim_.hasActivePage()) {  // arrived, or the grip has merged into a block
    transit_.active = false;
    return;
  }
  const float x = float(std::clamp(u, 0.0, 1.0));
  const float eased = x * x * (3.0f - 2.0f * x);  // leaves and arrives at rest
  transit_.rise = transit_.adding ? eased : 1.0f - eased;
  const float r = transit_.rise;
  const int nx = sim_.gridX() + 1, ny = sim_.gridY() + 1;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const std::size_t k = std::size_t(i * ny + j);
      const Eigen::Vector3f held = sim_.pageNode(i, j).cast<float>();
      transit_leaf_.nodes[k] = lying_[k] + r * (held - lying_[k]);
    }
  // Where the leaf sits among the grip's leaves, whose nodes are the grip's mid-surface: below
  // transit_grip_ - 1 others, counted from the side away from its block (along the front normal
  // for the right block, against it for the left). Lying, the grip was lying_leaves_ thick;
  // held, it is as thick as now.
  const float t = float(sim_.params().leaf_thickness);
  const float away = sim_.activeSource() == sim::Side::Left ? -1.0f : 1.0f;
  const float depth = float(transit_grip_ - 1);
  const float lying = away * t * (0.5f * float(lying_leaves_ - 1) - depth);
  const float held = away * t * (0.5f * float(sim_.activeLeaves() - 1) - depth);
  transit_leaf_.offset = lying + r * (held - lying);
  transit_leaf_.active = true;
}

void Reader::animateTurn() {
  if (!turn_.active) return;
  // At a steady pace and let go while moving, as a thumb turns a page: the page, which lags the
  // hand, keeps the swing that carries it over.
  const float s = float(std::clamp((simMs() - turn_.t0_ms) / o_.turn_ms, 0.0, 1.0));
  const Eigen::Vector2f p = turn_.from + s * (turn_.to - turn_.from);
  hand_.drag(kHand, p.x(), p.y());
  if (s >= 1.0f) {
    hand_.lift(kHand);
    turn_.active = false;
  }
}

double Reader::simMs() const { return double(steps_) * (sim_.params().dt * 1e3); }

bool Reader::busy() const {
  return !sim_at_rest_ || turn_.active || queued_ != 0 || gestures_.nextDeadlineMs() >= 0.0 ||
         sim_.hasActivePage() || transit_.active;
}

double Reader::nextDeadlineMs() const { return gestures_.nextDeadlineMs(); }

bool Reader::takePositionToSave(int& left_leaves) {
  // Only at rest: never while a page moves, and once per change.
  if (!save_pending_ || !sim_at_rest_ || sim_.hasActivePage()) return false;
  save_pending_ = false;
  if (sim_.leftLeaves() == last_saved_) return false;
  last_saved_ = left_leaves = sim_.leftLeaves();
  return true;
}

}  // namespace folio::reader
