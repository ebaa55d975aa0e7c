#include "reader/frame_loop.h"

#include <algorithm>
#include <chrono>

namespace folio::reader {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace

FrameLoop::FrameLoop(Reader& reader, sim::Simulation& sim, mesh::BookMesh& mesh,
                     render::Renderer& renderer, Display& display, const view::Camera& camera,
                     const FrameLoopOptions& options)
    : reader_(reader), sim_(sim), mesh_(mesh), renderer_(renderer), display_(display),
      camera_(camera), o_(options) {
  if (o_.eink) policy_.emplace(o_.policy);
}

FrameResult FrameLoop::frame(double now_ms, input::TouchSource& input, bool refresh) {
  FrameResult r;
  const auto t0 = Clock::now();
  const bool was_busy = busy();  // before this frame's input: a touch after a rest is not "behind"
  // Input immediately before the step: an event's effect shows in the first frame after it.
  for (;;) {
    const int n = input.read(now_ms, events_.data(), kMaxEventsPerRead);
    reader_.input(events_.data(), n);
    r.events += n;
    if (n < kMaxEventsPerRead) break;
  }
  // Steps to catch up: one per step time since the last frame, when that frame left the book
  // moving (after a rest the first frame takes one step, whatever time passed).
  int steps = 1;
  if (o_.max_steps_per_frame > 1 && was_busy && !first_) {
    const double behind = (now_ms - last_frame_ms_) / o_.step_ms;
    steps = behind >= 1.5 ? std::min(o_.max_steps_per_frame, int(behind + 0.5)) : 1;
  }
  bool merged = false;
  for (int k = steps - 1; k >= 0; --k) {
    r.info = reader_.frame(now_ms - k * o_.step_ms);
    merged = merged || r.info.merged;
  }
  r.info.merged = merged;
  r.steps = steps;
  last_frame_ms_ = now_ms;
  mesh_.setTransit(reader_.transitLeaf());  // a leaf on its way between a block and the grip
  r.changed = mesh_.update(sim_);
  r.step_ms = msSince(t0);
  if (r.changed) {
    display_.beginFrame();
    renderer_.upload(mesh_);
  }
  const int w = display_.width(), h = display_.height();
  // A page in view whose decode finished since the last draw: the whole view again.
  bool arrived = false;
  if (!first_ && renderer_.viewIncomplete()) {
    display_.beginFrame();  // collecting a finished decode uploads it
    arrived = renderer_.pagesArrived(mesh_);
  }
  const Rect damage = first_ || arrived ? Rect{0, 0, w, h} : renderer_.damage(mesh_, camera_);

  render::Output output = render::Output::Color;
  if (policy_) {
    const eink::Update u = policy_->next({r.changed || arrived, damage, r.info.merged, refresh});
    r.drawn = u.draw;
    r.region = u.region;
    output = o_.eink_output;
  } else {
    r.drawn = first_ || !damage.empty();
    r.region = damage;
  }
  if (r.drawn) {
    const auto t1 = Clock::now();
    display_.beginFrame();
    const render::FrameStats stats = renderer_.draw(mesh_, camera_, &r.region, output);
    r.draw_calls = stats.draw_calls;
    r.cost = stats.cost;
    r.present_failed = !display_.present(&r.region);
    r.render_ms = msSince(t1);
  } else {
    renderer_.prefetch(mesh_, 1);  // a frame with nothing to draw gets the next pages ready
  }
  first_ = false;
  moved_ = r.changed;
  return r;
}

bool FrameLoop::prefetch() {
  display_.beginFrame();
  if (renderer_.prefetch(mesh_, 1) > 0) return !busy();
  if (!renderer_.decoding()) return false;
  // A decode under way: wait a slice for it (the caller checks input between slices).
  renderer_.waitForDecode(kRestWaitMs);
  return !busy();
}

}  // namespace folio::reader
