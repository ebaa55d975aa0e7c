#pragma once
// The hand on the simulation (seed Sec. 3.3, 4.1): a finger down on a block makes an active page
// of its top leaf and holds the point of the page under the finger (pickPagePoint: at least a
// default cell in from the border); moving drags it along the tent over the book; lifting lets
// go. apply() replays raw scripted events (folio-sim, folio-bench: every finger grabs at once, a
// second finger holds a second grab); the reader (src/reader) calls press/drag/lift/cancel itself
// after gesture recognition.
// Allocation-free per event.
#include <array>
#include <optional>

#include "input/gesture_script.h"
#include "input/grab.h"
#include "sim/simulation.h"
#include "view/camera.h"

namespace folio::input {

class GestureDriver {
 public:
  static constexpr int kSlots = 10;
  static constexpr int kMaxPageNodes = 23 * 17;  // the largest built-in grid
  // On the page view the drag target moves this much faster across the book than the finger
  // across the screen (the screen's width is one page; the turn needs both).
  static constexpr float kPageDragGain = 2.0f;
  // How far (a fraction of the page height) a drag target may move along the binding from where
  // the page was taken.
  static constexpr float kMaxAlongBinding = 0.05f;
  static constexpr double kNoTime = -1.0;  // press/drag/lift without a time: no flick
  static constexpr float kFlickSpeed = 2.0f;      // page widths a second across the book
  static constexpr double kFlickWindowMs = 100.0;  // the lift's speed is measured over this
  static constexpr double kThrowMs = 500.0;
  static constexpr float kThrowPast = 0.25f;       // page widths past the binding
  static constexpr float kCarryMin = 0.005f;       // m: a page this near the goal is let go

  GestureDriver(sim::Simulation& sim, const view::Camera& camera);

  // How far across the book (X, metres) a finger's target may run ahead of the point it holds;
  // 0 = no limit: the target follows each event at once (folio-sim's and folio-bench's dense
  // scripts). With a lead the target moves only in follow(), along the tent: a hand carries a
  // page over, it does not run ahead of it. A slow device that stalls a frame delivers a drag
  // as one jump across the book, and a page pulled straight there folds into the binding
  // instead of lifting over it (Reader.JumpAcrossTheBookTurnsALeaf).
  void setLead(float metres);
  // Moves each finger's target toward its finger along the tent, at most the lead ahead of its
  // node across the book, and carries thrown pages on (lift); call once before each step.
  // Without a lead and without a throw nothing happens.
  void follow();

  // Applies one event. Non-finite or out-of-range coordinates and unknown slots are ignored
  // (the page keeps its last safe target).
  void apply(const TouchEvent& event);

  // The default camera for a simulation's book and a screen aspect (width / height):
  // view::defaultView, the page view on a portrait screen, the spread on a landscape one.
  static view::Camera defaultCamera(const sim::Simulation& sim, float screen_aspect);
  // The flat spread's camera (view::Camera::fitBook at 60 degrees: the whole flat book on screen,
  // a lifted page may leave it; folio's default before the sweep was fitted). folio-sim's and
  // folio-bench's gesture scripts are written for it, so their figures stay comparable.
  static view::Camera flatSpreadCamera(const sim::Simulation& sim, float screen_aspect);
  // The camera `view` for a simulation's book (half width: a page and half the spine).
  static view::Camera camera(const sim::Simulation& sim, view::CameraView view, float screen_aspect);
  BookFootprint footprint() const;

  // The hand itself, one finger per slot (0..kSlots-1). press: grabs the active page, or makes
  // one of the top leaf of the block under the point first; false when nothing was grabbed.
  // t_ms (the event's time; optional) lets the driver measure the finger's speed across the
  // book for lift's flick.
  bool press(int slot, float sx, float sy, double t_ms = kNoTime);
  void drag(int slot, float sx, float sy, double t_ms = kNoTime);
  // Lets go: the page keeps the hand's velocity. A flick is thrown instead: lifted at t_ms while
  // its target crossed the book toward the binding at kFlickSpeed page widths a second or more
  // (over the last kFlickWindowMs), the hand follows through. follow() carries the target on at
  // that speed along the tent (no farther than the page reaches) and lets go once the held point
  // has passed the binding by kThrowPast page widths, or after kThrowMs. One implicit step a frame
  // lags a fast hand (a 150 ms flick: the hand crossed at 1.6 m/s, the fore-edge followed at
  // 0.6 m/s and fell back), so without the follow-through a flick would never turn a page.
  // With a lead (setLead), a finger lifted while the held point is still more than kCarryMin
  // behind its goal is held at the goal until the point has caught up (at most kThrowMs): the
  // page lags a hand it would follow (the page view's swipe let it go 4-5 cm past the binding,
  // standing up, and whether it fell over came down to rounding).
  void lift(int slot, double t_ms = kNoTime);
  void cancel(int slot);  // lets go without the velocity (sim::Simulation::cancelGrab)
  // The block under a screen point (its top face, or within kFingerReach of its outer edges).
  std::optional<sim::Side> blockAt(float sx, float sy) const;

 private:
  struct Finger {
    bool down = false;
    int grab = -1;  // simulation grab slot, -1 = this finger holds nothing
    int node = -1;          // the held point: cell from this node, bilinear a, b (PagePoint)
    float a = 0.0f, b = 0.0f;
    Eigen::Vector3f origin = Eigen::Vector3f::Zero();
    float reach = -1.0f;  // the held point's distance from the binding when grabbed
    Eigen::Vector3f goal = Eigen::Vector3f::Zero();  // where the finger wants the held point
    Eigen::Vector3f hand = Eigen::Vector3f::Zero();  // the target the simulation has
    // The goal's last positions across the book (X) and their times, for the flick's speed
    // (16: kFlickWindowMs of a 120-240 Hz panel's reports).
    static constexpr int kSamples = 16;
    std::array<float, kSamples> sample_x{};
    std::array<double, kSamples> sample_t{};
    int samples = 0;  // recorded so far (the ring's newest is (samples - 1) % kSamples)
    // A throw (lift's flick): the goal runs on at throw_speed (m/s across the book) until
    // throw_left_ms has passed (a carried finger's time-out too).
    bool thrown = false;
    bool carried = false;  // lifted before the page caught up: held at the goal until it has
    float throw_speed = 0.0f;
    double throw_left_ms = 0.0;
  };
  void record(Finger& f, double t_ms);
  float flickSpeed(const Finger& f, double t_ms) const;  // m/s across the book, 0 if none
  void moveHand(Finger& f, const Eigen::Vector3f& hand);
  int freeGrabSlot() const;
  Eigen::Vector3f heldPoint(const Finger& f) const;   // the point of the page the finger holds
  float heldX(const Finger& f) const;                 // X of that point
  Eigen::Vector3f bindingNode(const Finger& f) const;  // the binding at that point's place along it

  sim::Simulation& sim_;
  view::Camera camera_;
  float lead_ = 0.0f;
  std::array<Finger, kSlots> fingers_{};
  std::array<Eigen::Vector3f, kMaxPageNodes> nodes_{};  // scratch copy of the page for picking
};

}  // namespace folio::input
