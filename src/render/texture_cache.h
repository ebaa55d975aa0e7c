#pragma once
// Page images on the GPU: a fixed number of texture slots (allocated at start-up, each one page
// texture of the display-derived size, RGB8 or, for a gray book, LUMINANCE8, mipmapped) holding
// only the pages that can be seen this frame and the ones a turn will show next. Pages are
// decoded before they are needed (the "ahead" list, a few a frame) by a PageDecoder
// (page_decoder.h).
//
// Synchronous (TextureCacheOptions::decode_thread false: replays, tests): a visible page that is
// not resident is decoded and uploaded at once, in prepare(). With the decode thread (a live
// device): prepare() only queues decodes and uploads what has finished (a few a call), so a
// frame never waits for a file; a visible page whose decode is under way shows blank paper until
// a later frame finds it finished.
//
// An image number past the last page (or with an empty path) shows blank paper. A missing or
// corrupt file shows a neutral placeholder (light gray with a faint cross) and produces exactly
// one warning naming the file (through the sink), however often it is asked for again.
//
// Decoding a page of the book's declared size allocates nothing of folio's own (the decoder's
// buffers are made at start-up); a failed file allocates its warning, once.
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "render/gl.h"
#include "render/page_decoder.h"

namespace folio::render {

using WarningSink = std::function<void(const std::string&)>;

// One image number: its file (empty = blank paper by design) and whether it is already known to
// be missing or unreadable (shown as the placeholder without loading; its warning was given by
// whoever found out, e.g. book::loadBookFolder).
struct PageSource {
  std::string path;
  bool failed = false;
  int width = 0, height = 0, channels = 0;  // the file's header, when known (sizes the decoder)
};

struct TextureCacheOptions {
  int slots = 10;
  int width = 1024, height = 1024;  // texture size of every slot (powers of two for mipmaps,
                                    // unless the driver has OES_texture_npot)
  int channels = 3;                 // 3: GL_RGB; 1: GL_LUMINANCE (pages decoded to gray)
  bool decode_thread = false;       // decode on a worker thread (see above)
  int decode_buffers = 3;           // the decoder's pool (decode_thread only; else 1)
  int uploads_per_call = 1;         // decode_thread: finished pages uploaded per prepare()
  PageDecodeFn decode;              // empty: the image decoder (tests slow it down)
};

// GPU bytes of a w x h texture, texel_bytes a texel, with its whole mip chain.
long long mippedTextureBytes(int w, int h, int texel_bytes);

class TextureCache {
 public:
  TextureCache(std::vector<PageSource> pages, const TextureCacheOptions& options,
               WarningSink warn);
  ~TextureCache();
  TextureCache(const TextureCache&) = delete;
  TextureCache& operator=(const TextureCache&) = delete;

  // One frame: every page in `visible` is asked for (evicting pages in neither list, oldest
  // first), then at most `prefetch` pages of `ahead`. Synchronous: they are resident when this
  // returns. Decode thread: their decodes are queued, and up to uploads_per_call finished ones
  // (visible first) are uploaded; queued decodes of pages in neither list are dropped. Never
  // blocks on a decode. Negative numbers are ignored. Returns the number of uploads this call made.
  int prepare(std::span<const int> visible, std::span<const int> ahead, int prefetch);

  // A decode is queued or under way (always false without the decode thread).
  bool decoding() const { return decoder_.working(); }
  // For a loop at rest (never a frame): waits up to timeout_ms for a decode to finish.
  bool waitForDecode(double timeout_ms) { return decoder_.waitForOne(timeout_ms); }
  // Waits for every decode under way and uploads it if still wanted (tests, determinism).
  int finishDecodes(std::span<const int> visible, std::span<const int> ahead);

  // Texture to sample for an image number: its slot, the placeholder (failed file) or blank paper
  // (past the end, or not resident: the caller asked without prepare()).
  GLuint texture(int page) const;
  bool resident(int page) const;
  bool failed(int page) const { return page >= 0 && page < pageCount() && failed_[std::size_t(page)]; }
  // Has a file, has not failed, is not resident: shows blank paper only until it arrives.
  bool awaited(int page) const {
    return page >= 0 && page < pageCount() && !pages_[std::size_t(page)].path.empty() &&
           !failed(page) && !resident(page);
  }

  int pageCount() const { return int(pages_.size()); }
  int slots() const { return int(slots_.size()); }
  long long bytes() const;       // GPU memory of the slots and the two fallbacks (with mip levels)
  long long decoderBytes() const { return decoder_.bytes(); }  // CPU memory of the decode pool
  long long uploads() const { return uploads_; }  // total since start
  int warnings() const { return warnings_; }

 private:
  struct Slot {
    GLuint texture = 0;
    int page = -1;
    long long used = -1;  // frame it was last wanted in
  };
  void upload(Slot& slot, int page, const std::uint8_t* pixels);
  // Uploads up to budget finished decodes still wanted (visible ones first); drops the rest
  // that are no longer wanted and records failures.
  int collect(std::span<const int> visible, std::span<const int> ahead, int budget);
  bool wanted(int page);
  int slotOf(int page) const;
  int victim(std::span<const int> keep_a, std::span<const int> keep_b) const;

  std::vector<PageSource> pages_;
  std::vector<char> failed_;  // per page: warned once, shows the placeholder
  std::vector<Slot> slots_;
  TextureCacheOptions options_;
  WarningSink warn_;
  PageDecoder decoder_;
  GLuint blank_ = 0, placeholder_ = 0;
  long long frame_ = 0, uploads_ = 0;
  int warnings_ = 0;
};

}  // namespace folio::render
