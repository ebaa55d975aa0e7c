#include "platform/linux/live_loop.h"

#include <poll.h>
#include <signal.h>
#include <sys/signalfd.h>
#include <sys/timerfd.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "platform/linux/evdev/touch_input.h"

namespace folio::platform {
namespace {

sigset_t loopSignals() {
  sigset_t s;
  sigemptyset(&s);
  sigaddset(&s, SIGTERM);
  sigaddset(&s, SIGINT);
  sigaddset(&s, SIGUSR1);
  return s;
}

double monotonicMs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}

// The signalfd and the timerfd, closed on every way out.
class LoopFds {
 public:
  LoopFds() {
    const sigset_t s = loopSignals();
    signal_fd_ = signalfd(-1, &s, SFD_NONBLOCK | SFD_CLOEXEC);
    timer_fd_ = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
    if (signal_fd_ < 0 || timer_fd_ < 0) {
      close();
      throw std::runtime_error(std::string("cannot create the loop's signalfd/timerfd: ") +
                               std::strerror(errno));
    }
  }
  ~LoopFds() { close(); }
  LoopFds(const LoopFds&) = delete;
  LoopFds& operator=(const LoopFds&) = delete;

  int signalFd() const { return signal_fd_; }
  int timerFd() const { return timer_fd_; }

  // Arms the timer for an absolute CLOCK_MONOTONIC time in ms (< 0: disarms it).
  void armAt(double ms) const {
    itimerspec t{};
    if (ms >= 0) {
      const double s = std::floor(ms * 1e-3);
      t.it_value.tv_sec = time_t(s);
      t.it_value.tv_nsec = long((ms - s * 1e3) * 1e6);
      if (t.it_value.tv_sec == 0 && t.it_value.tv_nsec == 0) t.it_value.tv_nsec = 1;  // 0 disarms
    }
    timerfd_settime(timer_fd_, TFD_TIMER_ABSTIME, &t, nullptr);
  }
  void drainTimer() const {
    std::uint64_t expirations = 0;
    while (read(timer_fd_, &expirations, sizeof expirations) == ssize_t(sizeof expirations)) {
    }
  }
  // Reads pending signals: sets stop for SIGTERM/SIGINT, refresh for SIGUSR1.
  void drainSignals(bool& stop, bool& refresh) const {
    signalfd_siginfo si{};
    while (read(signal_fd_, &si, sizeof si) == ssize_t(sizeof si)) {
      if (si.ssi_signo == SIGUSR1) refresh = true;
      else stop = true;
    }
  }

 private:
  void close() {
    if (signal_fd_ >= 0) ::close(signal_fd_);
    if (timer_fd_ >= 0) ::close(timer_fd_);
    signal_fd_ = timer_fd_ = -1;
  }
  int signal_fd_ = -1, timer_fd_ = -1;
};

constexpr int kMaxPollFds = 40;
enum Woke : int { kNothing = 0, kInput = 1, kTimer = 2 };

// One poll over the signalfd, the timerfd and the device's fds (timeout_ms < 0: block); pumps the
// device when one of its fds was readable. Returns what woke it (kInput | kTimer).
int waitOnce(const LoopFds& fds, DeviceTouchSource* device, int timeout_ms, bool& stop, bool& refresh) {
  std::array<pollfd, kMaxPollFds> p{};
  int n = 0;
  p[std::size_t(n++)] = {fds.signalFd(), POLLIN, 0};
  p[std::size_t(n++)] = {fds.timerFd(), POLLIN, 0};
  int device_fds[kMaxPollFds - 2];
  const int nd = device ? device->pollFds(device_fds, kMaxPollFds - 2) : 0;
  for (int k = 0; k < nd; ++k) p[std::size_t(n++)] = {device_fds[k], POLLIN, 0};
  const int r = poll(p.data(), nfds_t(n), timeout_ms);
  if (r <= 0) return kNothing;  // timeout, or EINTR (nothing to do: go round again)
  int woke = kNothing;
  if (p[0].revents) fds.drainSignals(stop, refresh);
  if (p[1].revents) {
    fds.drainTimer();
    woke |= kTimer;
  }
  for (int k = 2; k < n; ++k)
    if (p[std::size_t(k)].revents) woke |= kInput;
  if ((woke & kInput) && device) device->pump();
  return woke;
}

}  // namespace

void blockSignals() {
  const sigset_t s = loopSignals();
  pthread_sigmask(SIG_BLOCK, &s, nullptr);
}

LoopEnd runLive(reader::FrameLoop& loop, DeviceTouchSource* device, double dt_ms,
                const FrameHook& after_frame, const RestHook& at_rest) {
  LoopFds fds;
  input::ReplayTouchSource none({});
  input::TouchSource& source = device ? static_cast<input::TouchSource&>(*device) : none;
  LoopEnd end;
  bool stop = false, refresh = false, rest_announced = false;
  // wake: input arrived or a gesture timer fired, so the reader must see a frame even if the
  // book is at rest.
  bool wake = true;
  double next_frame_ms = -1.0;
  while (!stop) {
    // Input first, without waiting: whatever arrived goes into this frame.
    if (waitOnce(fds, device, 0, stop, refresh) != kNothing) wake = true;
    if (stop) break;
    if (loop.busy() || wake || refresh) {
      const double now = monotonicMs();
      if (next_frame_ms >= 0 && now < next_frame_ms) {
        // Too early for the next frame: wait for it (or for more input).
        fds.armAt(next_frame_ms);
        waitOnce(fds, device, -1, stop, refresh);
        continue;
      }
      wake = false;
      const reader::FrameResult r = loop.frame(now, source, refresh);
      refresh = false;
      rest_announced = false;
      ++end.frames;
      // The next frame one frame time after this one started; late frames are not caught up.
      next_frame_ms = now + dt_ms;
      if (r.present_failed) {
        end.display_failed = true;
        break;
      }
      if (after_frame && !after_frame(now, r)) break;
      continue;
    }
    // At rest: get the next pages ready, a texture at a time, as long as no input comes.
    bool more = true;
    while (more && !stop && !wake && !refresh) {
      more = loop.prefetch();
      if (more && waitOnce(fds, device, 0, stop, refresh) != kNothing) wake = true;
    }
    if (stop || wake || refresh || loop.busy()) continue;  // busy: a page in view arrived
    if (!rest_announced) {
      rest_announced = true;
      if (at_rest) at_rest();
    }
    // Block until input, a signal, or a gesture timer (a long press pending): no timeout.
    const double deadline = loop.nextDeadlineMs();
    fds.armAt(deadline);
    if (waitOnce(fds, device, -1, stop, refresh) != kNothing) wake = true;
    fds.armAt(-1);
  }
  fds.armAt(-1);
  end.stopped_by_signal = stop;
  return end;
}

LoopEnd runReplay(reader::FrameLoop& loop, input::TouchSource& source, double dt_ms,
                  long max_frames, const FrameHook& after_frame) {
  LoopFds fds;
  LoopEnd end;
  bool stop = false, refresh = false;
  for (long f = 0; f < max_frames && !stop; ++f) {
    const double now = double(f) * dt_ms;
    const reader::FrameResult r = loop.frame(now, source, refresh);
    refresh = false;
    ++end.frames;
    if (r.present_failed) {
      end.display_failed = true;
      break;
    }
    if (after_frame && !after_frame(now, r)) break;
    waitOnce(fds, nullptr, 0, stop, refresh);  // SIGTERM/SIGINT end a replay too
    const bool inputs_done = source.finished() && now >= source.lastEventMs();
    if (inputs_done && !loop.busy()) break;
  }
  end.stopped_by_signal = stop;
  return end;
}

}  // namespace folio::platform
