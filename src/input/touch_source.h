#pragma once
// Where touch events come from, as the frame loop sees it: a gesture script or an evemu recording
// replayed in virtual time, or a live device (platform/linux). The loop asks once per frame for
// everything that happened up to that frame's time. No allocation per call.
#include <cstddef>
#include <vector>

#include "input/touch_event.h"

namespace folio::input {

class TouchSource {
 public:
  virtual ~TouchSource() = default;
  // Moves up to `max` events with t_ms <= now_ms into `out`, oldest first; returns how many.
  // A device returns what it has read so far (its timestamps are CLOCK_MONOTONIC ms).
  virtual int read(double now_ms, TouchEvent* out, int max) = 0;
  // A replay: true once read() has returned its last event. A device: always false.
  virtual bool finished() const = 0;
  // A replay: the time of its last event (-1 when it has none). A device: -1.
  virtual double lastEventMs() const = 0;
};

// A replay of events already in memory (a parsed gesture script or decoded recording).
class ReplayTouchSource final : public TouchSource {
 public:
  explicit ReplayTouchSource(std::vector<TouchEvent> events) : events_(std::move(events)) {}
  int read(double now_ms, TouchEvent* out, int max) override {
    int n = 0;
    while (n < max && next_ < events_.size() && events_[next_].t_ms <= now_ms) out[n++] = events_[next_++];
    return n;
  }
  bool finished() const override { return next_ >= events_.size(); }
  double lastEventMs() const override { return events_.empty() ? -1.0 : events_.back().t_ms; }
  const std::vector<TouchEvent>& events() const { return events_; }

 private:
  std::vector<TouchEvent> events_;
  std::size_t next_ = 0;
};

}  // namespace folio::input
