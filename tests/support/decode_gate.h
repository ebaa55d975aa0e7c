#pragma once
// A page decoder a test holds shut (render::PageDecodeFn): a decode blocks until the test opens
// the gate, then runs the real image decoder; finished() counts the decodes done.
//
// So that a frame which (wrongly) waits for a decode fails instead of hanging, a shut gate lets a
// decode through once the test has shown no sign of life for kPatience: the test calls beat()
// after each frame it draws. The patience is counted from the last beat, not from the request,
// so a slow frame (the first one compiles llvmpipe's shaders: tens of seconds under qemu-user)
// never opens the gate; only a frame that blocks does.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>

#include "render/page_decoder.h"

namespace folio::test {

class DecodeGate {
 public:
  static constexpr std::chrono::seconds kPatience{120};

  render::PageDecodeFn fn() {
    return [this](const std::string& path, int w, int h, int channels, std::uint8_t* rgb) {
      {
        std::unique_lock<std::mutex> lock(m_);
        while (!open_ && Clock::now() < deadline_) cv_.wait_until(lock, deadline_);
      }
      real_(path, w, h, channels, rgb);
      std::lock_guard<std::mutex> lock(m_);
      ++finished_;
    };
  }
  void set(bool open) {
    {
      std::lock_guard<std::mutex> lock(m_);
      open_ = open;
      deadline_ = Clock::now() + kPatience;
    }
    cv_.notify_all();
  }
  void beat() {
    std::lock_guard<std::mutex> lock(m_);
    deadline_ = Clock::now() + kPatience;
  }
  int finished() {
    std::lock_guard<std::mutex> lock(m_);
    return finished_;
  }

 private:
  using Clock = std::chrono::steady_clock;
  std::mutex m_;
  std::condition_variable cv_;
  bool open_ = false;
  Clock::time_point deadline_ = Clock::now() + kPatience;
  int finished_ = 0;
  render::PageDecodeFn real_ = render::imageDecoder(64, 64, 0, 0, 0);
};

}  // namespace folio::test
