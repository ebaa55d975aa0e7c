#include "reader/turn_lifecycle.h"

namespace folio::reader {

sim::StepInfo TurnLifecycle::step(sim::Simulation& sim, bool held) {
  sim::StepInfo info = sim.step();
  if (!sim.hasActivePage() || sim.params().sheet) {
    release_frames_ = still_frames_ = 0;
    return info;
  }
  if (held || sim.grabbed()) {
    release_frames_ = still_frames_ = 0;
    return info;
  }
  ++release_frames_;
  still_frames_ = info.page_speed < kMergeSpeed && info.fore_edge_lying ? still_frames_ + 1 : 0;
  const double dt = info.dt;
  if (still_frames_ * dt >= kMergeTime || release_frames_ * dt > kMergeTimeout) {
    last_side_ = sim.mergeActivePage();
    info.merged = true;
    info.at_rest = false;
    release_frames_ = still_frames_ = 0;
  }
  return info;
}

}  // namespace folio::reader
