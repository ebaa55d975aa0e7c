#pragma once
// Page images decoded off the frame path: a fixed pool of output buffers (RGB or gray at the
// page texture's size, allocated at start-up) and one worker thread that fills them, so a frame only
// ever uploads finished pixels and never waits for a file. Without the thread (threaded = false)
// a request decodes at once in the caller's thread: the same pixels, deterministic timing
// (replays, tests).
//
// Hand-off: every buffer's state changes under one mutex. The worker writes a buffer's pixels
// only while it is Decoding, the caller reads them only while it is Done (and gives the buffer
// back with release()), so the lock/unlock around each change orders the two: no data race.
//
// The default decoder's scratch (file bytes, decoded pixels, resampling) is sized at start-up
// from the largest page the book declares (PageDecoderOptions::source_*), so decoding such pages
// allocates nothing of folio's own (libpng and libjpeg keep their allocations inside themselves).
#include <array>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <vector>

namespace folio::render {

// Fills out (width * height * channels bytes, rows top-down; channels 3: RGB, 1: gray) with the
// image at path resampled to width x height; throws (std::exception::what() is the warning) when
// the file cannot be read.
using PageDecodeFn = std::function<void(const std::string& path, int width, int height, int channels,
                                        std::uint8_t* out)>;

// The default decoder: loadImage, resize, RGB or gray (colour to gray by Rec. 709 luma, as
// folio-pack's --gray). Its scratch (owned by the function) is sized for a source of up to
// source_* (0: unknown, it grows with the first pages decoded); one thread at a time may call it.
PageDecodeFn imageDecoder(int width, int height, int source_width, int source_height,
                          int source_channels);

struct PageDecoderOptions {
  int buffers = 3;                  // decodes in flight or waiting to be uploaded, at most
  int width = 1024, height = 1024;  // the page texture's size
  int channels = 3;                 // of the output: 3 RGB, 1 gray (the texture's format)
  bool threaded = false;            // a worker thread; false: decode in request()
  // The largest source image (0: unknown, the scratch grows with the first pages decoded).
  int source_width = 0, source_height = 0, source_channels = 0;
  PageDecodeFn decode;              // empty: loadImage + resize + RGB (the default decoder)
};

// A decode that finished: its buffer (for pixels() and release()), page, and whether it worked.
struct FinishedDecode {
  int buffer = -1;
  int page = -1;
  bool ok = false;
  const char* error = "";  // the failure's message (valid until release)
};

class PageDecoder {
 public:
  explicit PageDecoder(const PageDecoderOptions& options);
  ~PageDecoder();  // waits for a decode under way, then joins the worker
  PageDecoder(const PageDecoder&) = delete;
  PageDecoder& operator=(const PageDecoder&) = delete;

  // Queues page (its file at *path, which outlives the decode). False when every buffer is busy.
  // Requests are decoded oldest first. Threaded = false: decoded before this returns.
  bool request(int page, const std::string* path);
  // The page is queued, decoding or finished but not released.
  bool inFlight(int page) const;
  // Any buffer queued or decoding (finished ones do not count).
  bool working() const;
  // Drops queued requests (not yet started) for pages in neither list.
  void cancelUnless(std::span<const int> keep_a, std::span<const int> keep_b);
  // Finished decodes (up to out.size()), oldest request first; their buffers stay taken until
  // release(). Returns how many.
  int finished(std::span<FinishedDecode> out) const;
  const std::uint8_t* pixels(int buffer) const { return buffers_[std::size_t(buffer)].pixels.data(); }
  void release(int buffer);
  // Blocks until a decode has finished (returns at once if one has, unreleased), at most
  // timeout_ms; false when nothing was queued or decoding, or the time ran out. For a loop at
  // rest and for tests, never for a frame.
  bool waitForOne(double timeout_ms);
  // Blocks until nothing is queued or decoding (tests and replays that want every page).
  void drain();

  int buffers() const { return int(buffers_.size()); }
  bool threaded() const { return worker_.joinable(); }
  long long bytes() const { return bytes_; }  // heap of the pool's buffers

 private:
  enum class State { Free, Queued, Decoding, Done };
  struct Buffer {
    State state = State::Free;
    int page = -1;
    const std::string* path = nullptr;
    long long order = 0;
    bool ok = false;
    std::array<char, 256> error{};
    std::vector<std::uint8_t> pixels;
  };
  void run();
  void decode(Buffer& b);
  int oldest(State s) const;

  PageDecoderOptions options_;
  std::vector<Buffer> buffers_;
  mutable std::mutex mutex_;
  std::condition_variable work_, done_;
  long long next_order_ = 0, bytes_ = 0;
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace folio::render
