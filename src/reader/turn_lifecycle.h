#pragma once
// The turn lifecycle of the active page: at rest (no active page), held (a finger or a long press
// has it), falling (released, not yet lying still), merged (it came to rest on a block and joined
// it: the turn, or the peek, is done). The simulation reports the facts of each step (page speed,
// whether the fore-edge lies on a block); this decides when a released page has come to rest and
// merges it. Everything that steps a book scene goes through it: the reader, folio-sim,
// folio-bench and the tests. Allocation-free.
#include "sim/simulation.h"

namespace folio::reader {

class TurnLifecycle {
 public:
  // A released page whose fore-edge has lain on a block for kMergeTime, moving slower than
  // kMergeSpeed, merges into that block; one still not lying kMergeTimeout after its release
  // merges wherever it lies (a page standing upright against the other block, say).
  static constexpr double kMergeSpeed = 0.1;    // m/s
  static constexpr double kMergeTime = 0.25;    // s
  static constexpr double kMergeTimeout = 4.0;  // s

  // One step of `sim` (whose dt is the frame time). held: something holds the page that the
  // simulation does not see as a grab (a long press before the drag); a grab in the simulation
  // counts as held by itself. Returns the step's info with `merged` set when the page merged.
  sim::StepInfo step(sim::Simulation& sim, bool held = false);

  // The side the last merge put the page on (valid after a step that returned merged).
  sim::Side lastMergeSide() const { return last_side_; }

 private:
  int release_frames_ = 0, still_frames_ = 0;
  sim::Side last_side_ = sim::Side::Left;
};

}  // namespace folio::reader
