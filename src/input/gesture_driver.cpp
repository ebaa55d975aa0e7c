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
      if (finite) press(e.slot, e.x, e.y);
      break;
    case TouchKind::Move:
      if (finite) drag(e.slot, e.x, e.y);
      break;
    case TouchKind::Up:
      lift(e.slot);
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

bool GestureDriver::press(int slot, float sx, float sy) {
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
  const int node = pickPageNode(ray, nodes_.data(), nx, ny);
  if (node < 0) return false;
  f.grab = grab;
  f.node = node;
  f.origin = nodes_[node];
  f.reach = (f.origin - nodes_[node % (ny + 1)]).norm();  // node (0, j): its row's binding node
  f.goal = f.hand = f.origin;
  sim_.setGrab(grab, node, f.origin.cast<double>());
  return true;
}

void GestureDriver::drag(int slot, float sx, float sy) {
  if (slot < 0 || slot >= kSlots || !std::isfinite(sx) || !std::isfinite(sy)) return;
  Finger& f = fingers_[slot];
  if (!f.down || f.grab < 0 || !sim_.hasActivePage()) return;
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
  if (lead_ > 0.0f) return;  // follow() carries the hand there
  f.hand = f.goal;
  sim_.setGrab(f.grab, f.node, f.hand.cast<double>());
}

Eigen::Vector3f GestureDriver::bindingNode(const Finger& f) const {
  return sim_.pageNode(0, f.node % (sim_.gridY() + 1)).cast<float>();  // node (0, j) of its row
}

void GestureDriver::setLead(float metres) {
  lead_ = std::isfinite(metres) ? std::max(metres, 0.0f) : 0.0f;
}

void GestureDriver::follow() {
  if (!(lead_ > 0.0f) || !sim_.hasActivePage()) return;
  const TentParams tent = defaultTent(footprint());
  const int ny = sim_.gridY() + 1;
  for (Finger& f : fingers_) {
    if (!f.down || f.grab < 0) continue;
    const float node_x = float(sim_.pageNode(f.node / ny, f.node % ny).x());
    Eigen::Vector3f next = f.goal;
    const float x = std::clamp(f.goal.x(), node_x - lead_, node_x + lead_);
    if (x != f.goal.x()) {
      // Short of the goal, on the tent; along the binding in proportion, so both arrive at once
      // (and no farther along it: back toward a node that fell behind, Z stays where it is).
      const float span = f.goal.x() - f.hand.x();
      const float s = std::abs(span) > 1e-6f ? std::clamp((x - f.hand.x()) / span, 0.0f, 1.0f) : 1.0f;
      next = {x, tentHeight(tent, x), f.hand.z() + s * (f.goal.z() - f.hand.z())};
      next = clampToReach(next, bindingNode(f), f.reach);
    }
    if (next == f.hand) continue;
    f.hand = next;
    sim_.setGrab(f.grab, f.node, f.hand.cast<double>());
  }
}

void GestureDriver::lift(int slot) {
  if (slot < 0 || slot >= kSlots) return;
  Finger& f = fingers_[slot];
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
