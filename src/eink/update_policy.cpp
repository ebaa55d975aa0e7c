// The e-ink update policy (eink.h): fast 2-level frames while something moves, one full-fidelity
// update of everything that moved when it comes to rest, a flashing full refresh every N turns.
#include <stdexcept>
#include <string>

#include "eink/eink.h"

namespace folio::eink {

UpdatePolicy::UpdatePolicy(const PolicyOptions& options) : options_(options) {
  if (options.width <= 0 || options.height <= 0)
    throw std::invalid_argument("e-ink policy: display size " + std::to_string(options.width) + "x" +
                                std::to_string(options.height) + " is not positive");
  if (options.full_refresh_every < 0)
    throw std::invalid_argument("e-ink policy: full refresh every " +
                                std::to_string(options.full_refresh_every) + " turns (must be >= 0)");
  if (options.fast_frame_every < 1)
    throw std::invalid_argument("e-ink policy: fast frame every " +
                                std::to_string(options.fast_frame_every) + " frames (must be >= 1)");
  if (options.rest_levels != Levels::kMono && options.rest_levels != Levels::kGray16)
    throw std::invalid_argument("e-ink policy: rest levels must be 2 or 16");
  screen_ = {0, 0, options.width, options.height};
}

Update UpdatePolicy::make(UpdateKind kind, Levels levels, const Rect& region) const {
  Update u;
  u.kind = kind;
  u.draw = kind != UpdateKind::kNone;
  u.levels = levels;
  u.region = u.draw ? region : Rect{};
  return u;
}

Update UpdatePolicy::next(const FrameInput& in) {
  const Rect damage = in.damage.intersected(screen_);
  if (in.refresh_requested) refresh_pending_ = true;
  if (in.turn_completed) {
    ++turns_since_refresh_;
    if (options_.full_refresh_every > 0 && turns_since_refresh_ >= options_.full_refresh_every)
      refresh_pending_ = true;
  }

  const auto full_refresh = [&] {
    first_ = false;
    refresh_pending_ = false;
    turns_since_refresh_ = 0;
    moved_since_rest_ = pending_fast_ = last_fast_ = {};
    was_moving_ = in.moving;
    moving_frames_ = in.moving ? 1 : 0;
    return make(UpdateKind::kFullRefresh, options_.rest_levels, screen_);
  };
  if (first_) return full_refresh();

  if (in.moving) {
    // Everything that moves is redrawn at full fidelity when the motion ends.
    moved_since_rest_ = moved_since_rest_.united(damage);
    was_moving_ = true;
    if (!options_.animate) return make(UpdateKind::kNone, Levels::kMono, {});
    pending_fast_ = pending_fast_.united(damage);
    const bool drawn_frame = moving_frames_ % options_.fast_frame_every == 0;
    ++moving_frames_;
    if (!drawn_frame) return make(UpdateKind::kNone, Levels::kMono, {});
    // Where the mover is now, plus where it was at the last drawn frame (to erase it there).
    const Rect region = pending_fast_.united(last_fast_);
    last_fast_ = pending_fast_;
    pending_fast_ = {};
    if (region.empty()) return make(UpdateKind::kNone, Levels::kMono, {});
    return make(UpdateKind::kFast, Levels::kMono, region);
  }

  // Still frame.
  was_moving_ = false;
  moving_frames_ = 0;
  if (refresh_pending_) return full_refresh();
  const Rect region = moved_since_rest_.united(pending_fast_).united(last_fast_).united(damage);
  moved_since_rest_ = pending_fast_ = last_fast_ = {};
  if (region.empty()) return make(UpdateKind::kNone, options_.rest_levels, {});
  return make(UpdateKind::kRest, options_.rest_levels, region);
}

}  // namespace folio::eink
