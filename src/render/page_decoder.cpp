#include "render/page_decoder.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <exception>
#include <memory>

#include "image/image.h"

namespace folio::render {

namespace {

// The default decoder's memory: reused for every page.
struct Scratch {
  DecodeScratch file;
  Image decoded, sized;
  ResizeScratch resize;
};

// Any 1-, 2-, 3- or 4-channel image as tightly packed RGB or gray (alpha composited over white
// paper; colour to gray by Rec. 709 luma in 16-bit fixed point).
void toPixels(const Image& img, int channels, std::uint8_t* out) {
  const bool colour = img.channels >= 3, alpha = img.channels == 2 || img.channels == 4;
  for (std::size_t p = 0, n = std::size_t(img.width) * img.height; p < n; ++p) {
    const std::uint8_t* s = &img.pixels[p * img.channels];
    int rgb[3];
    for (int c = 0; c < 3; ++c) {
      int v = colour ? s[c] : s[0];
      if (alpha) {
        const int a = s[img.channels - 1];
        v = (v * a + 255 * (255 - a) + 127) / 255;
      }
      rgb[c] = v;
    }
    if (channels == 1) {
      out[p] = std::uint8_t((13933 * rgb[0] + 46871 * rgb[1] + 4732 * rgb[2] + 32768) >> 16);
    } else {
      for (int c = 0; c < 3; ++c) out[p * 3 + c] = std::uint8_t(rgb[c]);
    }
  }
}

}  // namespace

PageDecodeFn imageDecoder(int width, int height, int source_width, int source_height,
                          int source_channels) {
  auto s = std::make_shared<Scratch>();
  const std::size_t sw = std::size_t(std::max(0, source_width));
  const std::size_t sh = std::size_t(std::max(0, source_height));
  const std::size_t sc = std::size_t(std::clamp(source_channels, 0, 4));
  if (sw > 0 && sh > 0 && sc > 0) {  // room for the largest page, so no page grows it later
    const std::size_t raw = sw * sh * sc, w = std::size_t(std::max(1, width)),
                      h = std::size_t(std::max(1, height));
    s->file.file.reserve(raw + sh + (1u << 20));  // a PNG is at most its raw pixels + filter bytes
    s->decoded.pixels.reserve(raw);
    s->sized.pixels.reserve(w * h * sc);
    s->resize.x.first.reserve(w);
    s->resize.x.begin.reserve(w + 1);
    s->resize.x.weights.reserve(sw + 2 * w);
    s->resize.y.first.reserve(h);
    s->resize.y.begin.reserve(h + 1);
    s->resize.y.weights.reserve(sh + 2 * h);
    s->resize.rows.reserve(sh * w * sc);
    s->resize.acc.reserve(w * sc);
  }
  return [s](const std::string& path, int w, int h, int channels, std::uint8_t* out) {
    loadImageInto(path, s->file, s->decoded);
    resizeInto(s->decoded, w, h, s->resize, s->sized);
    toPixels(s->sized, channels, out);
  };
}

PageDecoder::PageDecoder(const PageDecoderOptions& options) : options_(options) {
  options_.buffers = std::max(1, options_.buffers);
  buffers_.resize(std::size_t(options_.buffers));
  options_.channels = options_.channels == 1 ? 1 : 3;
  const std::size_t size = std::size_t(options_.width) * options_.height * std::size_t(options_.channels);
  for (Buffer& b : buffers_) {
    b.pixels.assign(size, 255);
    bytes_ += (long long)size;
  }
  if (!options_.decode)
    options_.decode = imageDecoder(options_.width, options_.height, options_.source_width,
                                   options_.source_height, options_.source_channels);
  if (options_.threaded) worker_ = std::thread([this] { run(); });
}

PageDecoder::~PageDecoder() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  work_.notify_all();
  if (worker_.joinable()) worker_.join();
}

int PageDecoder::oldest(State s) const {
  int best = -1;
  for (std::size_t i = 0; i < buffers_.size(); ++i)
    if (buffers_[i].state == s && (best < 0 || buffers_[i].order < buffers_[std::size_t(best)].order))
      best = int(i);
  return best;
}

bool PageDecoder::request(int page, const std::string* path) {
  Buffer* b = nullptr;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const int i = oldest(State::Free);
    if (i < 0) return false;
    b = &buffers_[std::size_t(i)];
    b->page = page;
    b->path = path;
    b->order = next_order_++;
    b->state = worker_.joinable() ? State::Queued : State::Decoding;
  }
  if (worker_.joinable()) {
    work_.notify_one();
  } else {
    decode(*b);  // no worker: the buffer is this thread's until Done
    std::lock_guard<std::mutex> lock(mutex_);
    b->state = State::Done;
  }
  return true;
}

void PageDecoder::decode(Buffer& b) {
  try {
    options_.decode(*b.path, options_.width, options_.height, options_.channels, b.pixels.data());
    b.ok = true;
    b.error[0] = '\0';
  } catch (const std::exception& e) {
    b.ok = false;
    std::strncpy(b.error.data(), e.what(), b.error.size() - 1);
    b.error.back() = '\0';
  }
}

void PageDecoder::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    work_.wait(lock, [this] { return stop_ || oldest(State::Queued) >= 0; });
    if (stop_) return;
    Buffer& b = buffers_[std::size_t(oldest(State::Queued))];
    b.state = State::Decoding;
    lock.unlock();
    decode(b);  // the frame thread does not touch a Decoding buffer
    lock.lock();
    b.state = State::Done;
    done_.notify_all();
  }
}

bool PageDecoder::inFlight(int page) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const Buffer& b : buffers_)
    if (b.state != State::Free && b.page == page) return true;
  return false;
}

bool PageDecoder::working() const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const Buffer& b : buffers_)
    if (b.state == State::Queued || b.state == State::Decoding) return true;
  return false;
}

void PageDecoder::cancelUnless(std::span<const int> keep_a, std::span<const int> keep_b) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (Buffer& b : buffers_) {
    if (b.state != State::Queued) continue;
    if (std::find(keep_a.begin(), keep_a.end(), b.page) != keep_a.end() ||
        std::find(keep_b.begin(), keep_b.end(), b.page) != keep_b.end())
      continue;
    b.state = State::Free;
    b.page = -1;
  }
}

int PageDecoder::finished(std::span<FinishedDecode> out) const {
  std::lock_guard<std::mutex> lock(mutex_);
  int n = 0;
  for (std::size_t i = 0; i < buffers_.size() && std::size_t(n) < out.size(); ++i) {
    const Buffer& b = buffers_[i];
    if (b.state == State::Done) out[std::size_t(n++)] = {int(i), b.page, b.ok, b.error.data()};
  }
  std::sort(out.begin(), out.begin() + n, [this](const FinishedDecode& a, const FinishedDecode& b) {
    return buffers_[std::size_t(a.buffer)].order < buffers_[std::size_t(b.buffer)].order;
  });
  return n;
}

void PageDecoder::release(int buffer) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Buffer& b = buffers_[std::size_t(buffer)];
    b.state = State::Free;
    b.page = -1;
  }
}

bool PageDecoder::waitForOne(double timeout_ms) {
  std::unique_lock<std::mutex> lock(mutex_);
  auto busy = [this] { return oldest(State::Queued) >= 0 || oldest(State::Decoding) >= 0; };
  if (!busy()) return false;
  return done_.wait_for(lock, std::chrono::duration<double, std::milli>(timeout_ms),
                        [&] { return oldest(State::Done) >= 0 || !busy(); });
}

void PageDecoder::drain() {
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] {
    for (const Buffer& b : buffers_)
      if (b.state == State::Queued || b.state == State::Decoding) return false;
    return true;
  });
}

}  // namespace folio::render
