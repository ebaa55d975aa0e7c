#include "input/gesture_driver.h"

#include <algorithm>
#include <cmath>

namespace folio::input {

GestureDriver::GestureDriver(sim::Simulation& sim, const view::Camera& camera)
    : sim_(sim), camera_(camera) {}

view::Camera GestureDriver::defaultCamera(const sim::Simulation& sim, float screen_aspect) {
  return camera(sim, view::defaultView(screen_aspect), screen_aspect);
}

view::Camera GestureDriver::flatSpreadCamera(const sim::Simulation& sim, float screen_aspect) {
  const auto& p = sim.params();
  const float spine = float(p.leaves * p.leaf_thickness);
  return view::Camera::fitBook(float(p.width) + 0.5f * spine, float(p.height), screen_aspect,
                               view::Camera::kDefaultElevationDeg);
}

view::Camera GestureDriver::camera(const sim::Simulation& sim, view::CameraView view, float screen_aspect) {
  const auto& p = sim.params();
  const float spine = float(p.leaves * p.leaf_thickness);
  return view::Camera::forBook(view, float(p.width) + 0.5f * spine, float(p.height), screen_aspect);
}

BookFootprint GestureDriver::footprint() const {
  BookFootprint b;
  b.page_width = float(sim_.params().width);
  b.page_height = float(sim_.params().height);
  const float base = float(sim_.tableHeight());
  b.left_top_y = base + float(sim_.blockThickness(sim::Side::Left));
  b.right_top_y = base + float(sim_.blockThickness(sim::Side::Right));
  return b;
}

void GestureDriver::apply(const TouchEvent& e) {
  if (e.slot < 0 || e.slot >= kSlots) return;
  const bool finite = std::isfinite(e.x) && std::isfinite(e.y) && e.x >= 0 && e.x <= 1 &&
                      e.y >= 0 && e.y <= 1;
  switch (e.kind) {
    case TouchKind::Down:
      if (finite) press(e.slot, e.x, e.y, e.t_ms);
      break;
    case TouchKind::Move:
      if (finite) drag(e.slot, e.x, e.y, e.t_ms);
      break;
    case TouchKind::Up:
      lift(e.slot, e.t_ms);
      break;
    case TouchKind::Cancel:
      cancel(e.slot);
      break;
    case TouchKind::KeyForward:
    case TouchKind::KeyBack:
      break;
  }
}

int GestureDriver::freeGrabSlot() const {
  for (int g = 0; g < sim::Simulation::kMaxGrabs; ++g) {
    bool used = false;
    for (const Finger& f : fingers_) used |= f.down && f.grab == g;
    if (!used) return g;
  }
  return -1;
}

std::optional<sim::Side> GestureDriver::blockAt(float sx, float sy) const {
  switch (pickBlock(camera_.rayThrough(sx, sy), footprint(), kFingerReach)) {
    case BlockSide::Left: return sim::Side::Left;
    case BlockSide::Right: return sim::Side::Right;
    case BlockSide::None: break;
  }
  return std::nullopt;
}

bool GestureDriver::press(int slot, float sx, float sy, double t_ms) {
  if (slot < 0 || slot >= kSlots || !std::isfinite(sx) || !std::isfinite(sy)) return false;
  Finger& f = fingers_[slot];
  lift(slot);  // a repeated down on a slot starts over
  f.down = true;
  const view::Ray ray = camera_.rayThrough(sx, sy);
  if (!sim_.hasActivePage()) {
    const std::optional<sim::Side> side = blockAt(sx, sy);
    if (!side || !sim_.beginActivePage(*side)) return false;
  }
  const int grab = freeGrabSlot();
  if (grab < 0) return false;
  const int nx = sim_.gridX(), ny = sim_.gridY();
  for (int i = 0; i <= nx; ++i)
    for (int j = 0; j <= ny; ++j) nodes_[i * (ny + 1) + j] = sim_.pageNode(i, j).cast<float>();
  const PagePoint held = pickPagePoint(ray, nodes_.data(), nx, ny);
  if (held.node < 0) return false;
  f.grab = grab;
  f.node = held.node;
  f.a = held.a;
  f.b = held.b;
  f.origin = heldPoint(f);
  f.reach = (f.origin - bindingNode(f)).norm();
  f.goal = f.hand = f.origin;
  record(f, t_ms);
  sim_.setGrabPoint(grab, f.node, f.a, f.b, f.origin.cast<double>());
  return true;
}

void GestureDriver::drag(int slot, float sx, float sy, double t_ms) {
  if (slot < 0 || slot >= kSlots || !std::isfinite(sx) || !std::isfinite(sy)) return;
  Finger& f = fingers_[slot];
  if (!f.down || f.grab < 0 || f.thrown || f.carried || !sim_.hasActivePage()) return;
  const BookFootprint book = footprint();
  // The page view shows one page: a swipe across it carries the page across both.
  const float gain = camera_.kind() == view::CameraView::Page ? kPageDragGain : 1.0f;
  const Eigen::Vector3f binding = bindingNode(f);
  Eigen::Vector3f target =
      dragTarget(camera_.rayThrough(sx, sy), f.origin, camera_.forward(), book, defaultTent(book), gain);
  // Paper does not shear: a grabbed point moves little along the binding (Z) from where it was
  // taken, whatever the finger does (pulled far along Z, the sheet swings out of the book).
  const float dz = kMaxAlongBinding * book.page_height;
  target.z() = std::clamp(target.z(), f.origin.z() - dz, f.origin.z() + dz);
  f.goal = clampToReach(target, binding, f.reach);
  record(f, t_ms);
  if (lead_ > 0.0f) return;  // follow() carries the hand there
  moveHand(f, f.goal);
}

void GestureDriver::moveHand(Finger& f, const Eigen::Vector3f& hand) {
  f.hand = hand;
  sim_.setGrabPoint(f.grab, f.node, f.a, f.b, f.hand.cast<double>());
}

void GestureDriver::record(Finger& f, double t_ms) {
  if (!(t_ms >= 0.0)) return;  // kNoTime (or not finite): no speed to measure
  const int k = f.samples % Finger::kSamples;
  f.sample_x[std::size_t(k)] = f.goal.x();
  f.sample_t[std::size_t(k)] = t_ms;
  ++f.samples;
}

float GestureDriver::flickSpeed(const Finger& f, double t_ms) const {
  if (!(t_ms >= 0.0) || f.samples < 2) return 0.0f;
  const int newest = (f.samples - 1) % Finger::kSamples;
  const double t1 = f.sample_t[std::size_t(newest)];
  // A finger that stopped before it lifted has no flick (kFlickWindowMs / 2 without a move).
  if (t_ms - t1 > 0.5 * kFlickWindowMs) return 0.0f;
  int oldest = newest;
  for (int back = 1; back < std::min(f.samples, Finger::kSamples); ++back) {
    const int k = (newest - back + Finger::kSamples) % Finger::kSamples;
    if (t1 - f.sample_t[std::size_t(k)] > kFlickWindowMs) break;
    oldest = k;
  }
  const double span_s = (t1 - f.sample_t[std::size_t(oldest)]) * 1e-3;
  if (!(span_s >= 1e-3)) return 0.0f;
  return float((f.sample_x[std::size_t(newest)] - f.sample_x[std::size_t(oldest)]) / span_s);
}

Eigen::Vector3f GestureDriver::heldPoint(const Finger& f) const {
  const int ny = sim_.gridY() + 1, i = f.node / ny, j = f.node % ny;
  Eigen::Vector3d p = sim_.pageNode(i, j);  // a = b = 0: the node (any node, the cell may not exist)
  if (f.a != 0.0f || f.b != 0.0f) {
    const double a = f.a, b = f.b;
    p = (1 - a) * (1 - b) * p + a * (1 - b) * sim_.pageNode(i + 1, j) +
        (1 - a) * b * sim_.pageNode(i, j + 1) + a * b * sim_.pageNode(i + 1, j + 1);
  }
  return p.cast<float>();
}

float GestureDriver::heldX(const Finger& f) const { return heldPoint(f).x(); }

Eigen::Vector3f GestureDriver::bindingNode(const Finger& f) const {
  // The binding at the held point's place along it: between nodes (0, j) and (0, j + 1).
  const int j = f.node % (sim_.gridY() + 1);
  Eigen::Vector3d p = sim_.pageNode(0, j);
  if (f.b != 0.0f) p = (1.0 - f.b) * p + double(f.b) * sim_.pageNode(0, j + 1);
  return p.cast<float>();
}

void GestureDriver::setLead(float metres) {
  lead_ = std::isfinite(metres) ? std::max(metres, 0.0f) : 0.0f;
}

void GestureDriver::follow() {
  const bool page = sim_.hasActivePage();
  const TentParams tent = defaultTent(footprint());
  const float width = float(sim_.params().width);
  const double dt_ms = sim_.params().dt * 1e3;
  for (Finger& f : fingers_) {
    if (!f.down || f.grab < 0) continue;
    if (!page) {  // merged: the simulation's grabs have ended, and with them any throw
      if (f.thrown) f = Finger{};
      continue;
    }
    const float held_x = heldX(f);
    if (f.carried) {
      f.throw_left_ms -= dt_ms;
      if (std::abs(f.goal.x() - held_x) <= kCarryMin || f.throw_left_ms <= 0.0) {
        sim_.releaseGrab(f.grab);
        f = Finger{};
        continue;
      }
    }
    if (f.thrown) {
      f.throw_left_ms -= dt_ms;
      const float dir = f.throw_speed > 0.0f ? 1.0f : -1.0f;
      if (held_x * dir >= kThrowPast * width || f.throw_left_ms <= 0.0) {
        sim_.releaseGrab(f.grab);
        f = Finger{};
        continue;
      }
      const float x = std::clamp(f.goal.x() + f.throw_speed * float(dt_ms * 1e-3), -width, width);
      f.goal = clampToReach({x, tentHeight(tent, x), f.goal.z()}, bindingNode(f), f.reach);
      if (!(lead_ > 0.0f)) {
        moveHand(f, f.goal);
        continue;
      }
    }
    if (!(lead_ > 0.0f)) continue;
    Eigen::Vector3f next = f.goal;
    const float x = std::clamp(f.goal.x(), held_x - lead_, held_x + lead_);
    if (x != f.goal.x()) {
      // Short of the goal, on the tent; along the binding in proportion, so both arrive at once
      // (and no farther along it: back toward a node that fell behind, Z stays where it is).
      const float span = f.goal.x() - f.hand.x();
      const float s = std::abs(span) > 1e-6f ? std::clamp((x - f.hand.x()) / span, 0.0f, 1.0f) : 1.0f;
      next = {x, tentHeight(tent, x), f.hand.z() + s * (f.goal.z() - f.hand.z())};
      next = clampToReach(next, bindingNode(f), f.reach);
    }
    if (next == f.hand) continue;
    moveHand(f, next);
  }
}

void GestureDriver::lift(int slot, double t_ms) {
  if (slot < 0 || slot >= kSlots) return;
  Finger& f = fingers_[slot];
  if (f.down && f.grab >= 0 && !f.thrown && !f.carried && sim_.hasActivePage()) {
    // A flick toward the binding from the side the page is still on: follow through.
    const float speed = flickSpeed(f, t_ms);
    const float held_x = heldX(f);
    if (std::abs(speed) >= kFlickSpeed * float(sim_.params().width) && held_x * speed < 0.0f) {
      f.thrown = true;
      f.throw_speed = speed;
      f.throw_left_ms = kThrowMs;
      return;
    }
    // The page lags the hand (one implicit step a frame): a finger lets go of the page where the
    // finger is, so the hand holds on at the goal until the held point has caught up.
    if (lead_ > 0.0f && std::abs(f.goal.x() - held_x) > kCarryMin) {
      f.carried = true;
      f.throw_left_ms = kThrowMs;
      return;
    }
  }
  if (f.down && f.grab >= 0) sim_.releaseGrab(f.grab);
  f = Finger{};
}

void GestureDriver::cancel(int slot) {
  if (slot < 0 || slot >= kSlots) return;
  Finger& f = fingers_[slot];
  if (f.down && f.grab >= 0) sim_.cancelGrab(f.grab);
  f = Finger{};
}

}  // namespace folio::input
