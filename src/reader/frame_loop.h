#pragma once
// One frame of folio, the same for the headless replay, the script replay and the device:
// input -> reader (gestures, simulation step) -> mesh -> upload -> damage -> e-ink policy ->
// draw -> present. Who calls frame() and when is the platform's business (platform/linux's main:
// virtual time for replays, a poll() loop that sleeps at rest on a device); what a frame does is
// here. Allocation-free per frame once the page textures in view are resident.
#include <array>
#include <optional>

#include "eink/eink.h"
#include "input/touch_source.h"
#include "mesh/book_mesh.h"
#include "reader/display.h"
#include "reader/reader.h"
#include "render/renderer.h"
#include "view/camera.h"

namespace folio::reader {

struct FrameLoopOptions {
  bool eink = false;                // the e-ink path (eink::UpdatePolicy decides what is drawn)
  eink::PolicyOptions policy;       // used when eink
  render::Output eink_output = render::Output::Gray16;  // Gray16 or Mono
  // A device too slow for one step per frame time (llvmpipe on an A53, an emulated device)
  // steps the reader and simulation up to this many times in one frame, one step per frame
  // time that passed since the last frame, so a turn takes the same time as on a fast device;
  // what is later than that is dropped. 1: one step a frame (replays in virtual time).
  int max_steps_per_frame = 1;
  double step_ms = 1000.0 / 60.0;  // the simulation's time step, with max_steps_per_frame > 1
};

// What one frame did.
struct FrameResult {
  sim::StepInfo info;      // of the frame's last step (merged: any of its steps merged)
  int steps = 0;           // reader + simulation steps in this frame
  int events = 0;          // touch events read for this frame
  bool changed = false;    // the mesh changed
  bool drawn = false;      // something was drawn and presented
  bool present_failed = false;  // the display failed (the caller stops in a safe state)
  Rect region;             // what was redrawn and presented (when drawn)
  double step_ms = 0.0;    // reader + simulation + mesh
  double render_ms = 0.0;  // draw + present (when drawn)
  int draw_calls = 0;
  render::FrameCost cost;  // the draw's (when drawn)
};

class FrameLoop {
 public:
  static constexpr int kMaxEventsPerRead = 64;
  static constexpr double kRestWaitMs = 8.0;  // prefetch(): longest wait for a decode

  // Everything is owned by the caller and outlives the loop. camera: the one the screen shows.
  FrameLoop(Reader& reader, sim::Simulation& sim, mesh::BookMesh& mesh, render::Renderer& renderer,
            Display& display, const view::Camera& camera, const FrameLoopOptions& options);

  // One frame at now_ms (ms; the touch source's clock). refresh: the user asked for a full
  // e-ink refresh. Steps once, or (max_steps_per_frame) once per step_ms since the last frame.
  FrameResult frame(double now_ms, input::TouchSource& input, bool refresh = false);

  // The next frame would change something (the reader is busy, the first frame is not drawn
  // yet, or the last frame moved: a still frame must follow a moving one, where the e-ink policy
  // draws its rest update). False: block until input, a timer (nextDeadlineMs) or a signal.
  // A page in view still decoding (render::Renderer::viewIncomplete) keeps the loop busy too:
  // the frame that finds it arrived redraws the view.
  bool busy() const { return first_ || moved_ || reader_.busy() || renderer_.viewIncomplete(); }
  double nextDeadlineMs() const { return reader_.nextDeadlineMs(); }

  // Work for a loop at rest: uploads one page texture a turn either way would show next (with
  // the decode thread: queues its decode, or waits a few ms for one under way, so the loop
  // checks input between). Returns false once there is nothing left to prepare, or when the
  // loop became busy (a page in view arrived and must be drawn).
  bool prefetch();

 private:
  Reader& reader_;
  sim::Simulation& sim_;
  mesh::BookMesh& mesh_;
  render::Renderer& renderer_;
  Display& display_;
  view::Camera camera_;
  FrameLoopOptions o_;
  std::optional<eink::UpdatePolicy> policy_;
  bool first_ = true;
  bool moved_ = false;  // the last frame changed the mesh
  double last_frame_ms_ = 0.0;
  std::array<input::TouchEvent, kMaxEventsPerRead> events_{};
};

}  // namespace folio::reader
