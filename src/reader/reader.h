#pragma once
// The reader: what a person's touches mean for the book. Touch events go through gesture
// recognition (input/gestures.h) into intents, and the reader turns intents into calls on the
// simulation's hand (input/gesture_driver.h):
//  - a drag grabs the top leaf of the block under the finger and carries it (a turn when it
//    lands on the other block, a peek when it falls back);
//  - a tap on the right third of the screen turns one leaf forward, on the left third one back
//    (mirrored through a mirrored camera: a right-to-left book turns forward from the left),
//    animated as a physical turn (a synthesized drag through the same simulation); page keys do
//    the same; a tap while a page is still falling waits for it (at most kMaxQueuedTurns);
//  - finger bookmarking (seed Sec. 4.1): while one finger holds a page, each swipe of a second
//    finger toward the binding (as drawn on screen) adds the next leaf of the same block to the
//    grip, each swipe away gives one back (never below one); the grip falls as one stack;
//  - stack grab: a long press grows the grip one leaf per grow interval before the drag.
// A leaf added to the grip or given back changes the simulation at once; its picture travels
// for transit_ms between where it lies on its block (the active page's geometry as it was laid
// there when lifted) and the grip in hand, node by node (transitLeaf(), for the mesh).
// It owns the turn lifecycle (turn_lifecycle.h), counts leaves turned, and says when the
// position is to be saved: once the book has come to rest after a turn changed it, never while a
// page moves. Portable: no OS calls; allocation-free per frame.
#include <array>
#include <cstdint>

#include "input/gesture_driver.h"
#include "input/gestures.h"
#include "input/touch_event.h"
#include "mesh/transit_leaf.h"
#include "reader/turn_lifecycle.h"
#include "sim/simulation.h"
#include "view/camera.h"

namespace folio::reader {

struct ReaderOptions {
  input::GestureOptions gestures;  // the screen (pixels, dpi) and the thresholds
  double turn_ms = 800.0;          // a synthesized turn's drag from fore-edge to fore-edge
  double transit_ms = 250.0;       // a leaf joining or leaving the grip travels this long (eased;
                                   // 0: it is not shown travelling)
};

// The leaf on its way between its block and the grip (see Reader::transit()).
struct TransitInfo {
  bool active = false;
  bool adding = false;    // rising from the block into the grip (else going back down)
  int leaf = -1;          // which leaf (book/leaf_images.h numbering)
  double start_ms = 0.0;  // when the grip changed
  float rise = 0.0f;      // 0: where it lies on the block .. 1: in the grip (this frame)
};

struct ReaderStats {
  std::int64_t contacts = 0;  // distinct touches
  int turns_forward = 0;      // leaves turned forward (the simulation's right block to its left:
                              // forward in reading order, a mirrored book too)
  int turns_back = 0;         // leaves turned back
  int grip_max = 0;           // the largest grip in hand (leaves)
};

class Reader {
 public:
  static constexpr int kMaxQueuedTurns = 4;

  // touch_camera: the camera the screen shows (gestures and picking go through it).
  Reader(sim::Simulation& sim, const view::Camera& touch_camera, const ReaderOptions& options);

  // Touch events for the coming frame (t_ms <= that frame's time, oldest first).
  void input(const input::TouchEvent* events, int count);
  // One frame at now_ms: fires the timers due by now, moves a synthesized turn on (one step
  // of its own clock), then steps the simulation once. The returned info has `merged` set when a page merged this frame.
  sim::StepInfo frame(double now_ms);

  // True while the next frame would change something: the simulation moves, a turn is being
  // synthesized or queued, a long press is pending. False: the book is at rest and nothing will
  // happen before the next input (a loop may block).
  bool busy() const;
  // The next time a timer needs a frame although no input comes (-1: none).
  double nextDeadlineMs() const;

  // A position to save, handed out once per change: the left block's leaves at rest.
  bool takePositionToSave(int& left_leaves);

  ReaderStats stats() const {
    ReaderStats s = stats_;
    s.contacts = gestures_.contacts();
    return s;
  }
  const input::GestureRecognizer& gestures() const { return gestures_; }

  // The leaf travelling between its block and the grip after the last frame(): what the mesh
  // draws (BookMesh::setTransit; inactive when none), and the same in words.
  const mesh::TransitLeaf& transitLeaf() const { return transit_leaf_; }
  const TransitInfo& transit() const { return transit_; }

 private:
  void apply(const input::Intent& intent);
  void startTurn(bool forward, double t_ms);
  void animateTurn();
  void changeGrip(const input::Intent& swipe);
  bool swipeTowardBinding(const input::Intent& swipe) const;
  Eigen::Vector2f screenOf(const Eigen::Vector3f& world) const;
  void notePage(bool had_page);
  void gripChanged(int before, double t_ms);
  void updateTransit(double now_ms);

  sim::Simulation& sim_;
  view::Camera camera_;
  ReaderOptions o_;
  input::GestureRecognizer gestures_;
  input::GestureDriver hand_;
  TurnLifecycle turns_;
  ReaderStats stats_;

  // The primary finger: holding_ from Grab or HoldGrow until Release or Cancel.
  bool holding_ = false;
  bool hold_made_page_ = false;  // the long press made the active page (before any grab)

  // A synthesized turn (tap, page key): the hand drags from `from` to `to` on screen, on the
  // simulation's clock (steps x dt), not the wall clock: a device too slow to simulate in real
  // time shows the same turn slower, where a wall-clock drag would outrun the page and drop it.
  struct SyntheticTurn {
    bool active = false;
    double t0_ms = 0.0;  // on simMs()
    Eigen::Vector2f from = Eigen::Vector2f::Zero(), to = Eigen::Vector2f::Zero();
  };
  SyntheticTurn turn_;
  int queued_ = 0;  // > 0 forward, < 0 back: turns waiting for the falling page
  long steps_ = 0;         // simulation steps taken: the synthesized turn's clock (simMs)
  double frame_ms_ = 0.0;  // this frame's now_ms
  double simMs() const;

  // Where the active page came from and how many leaves it held, for counting turns.
  sim::Side page_source_ = sim::Side::Right;
  int page_leaves_ = 0;
  bool sim_at_rest_ = false;
  bool save_pending_ = false;
  int last_saved_ = -1;

  // Finger bookmarking's travelling leaf: the active page's nodes as laid on its block (saved
  // when it became active, holding lying_leaves_), the transit in progress, and this frame's.
  std::array<Eigen::Vector3f, mesh::TransitLeaf::kMaxNodes> lying_{};
  int lying_leaves_ = 1;
  bool lying_valid_ = false;
  int transit_grip_ = 0;  // the larger grip of the change: the leaf is its (grip)th from the far side
  TransitInfo transit_;
  mesh::TransitLeaf transit_leaf_;

  std::array<input::Intent, input::GestureRecognizer::kMaxIntentsPerCall> intents_{};
};

}  // namespace folio::reader
