#pragma once
// Page images on the GPU: a fixed number of texture slots (allocated at start-up, each one page
// texture of the display-derived size, RGB8, mipmapped) holding only the pages that can be seen
// this frame and the ones a turn will show next. Pages are uploaded before they are needed
// (the "ahead" list, a few a frame); a visible page that is not resident is uploaded at once.
//
// An image number past the last page (or with an empty path) shows blank paper. A missing or
// corrupt file shows a neutral placeholder (light gray with a faint cross) and produces exactly
// one warning naming the file (through the sink), however often it is asked for again.
//
// Decoding a page allocates (the decoders); that happens only when a page enters the cache, never
// for a page at rest.
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "render/gl.h"

namespace folio::render {

using WarningSink = std::function<void(const std::string&)>;

// One image number: its file (empty = blank paper by design) and whether it is already known to
// be missing or unreadable (shown as the placeholder without loading; its warning was given by
// whoever found out, e.g. book::loadBookFolder).
struct PageSource {
  std::string path;
  bool failed = false;
};

struct TextureCacheOptions {
  int slots = 10;
  int width = 1024, height = 1024;  // texture size of every slot (powers of two for mipmaps)
};

class TextureCache {
 public:
  TextureCache(std::vector<PageSource> pages, const TextureCacheOptions& options,
               WarningSink warn);
  ~TextureCache();
  TextureCache(const TextureCache&) = delete;
  TextureCache& operator=(const TextureCache&) = delete;

  // One frame: every page in `visible` becomes resident now (evicting pages in neither list,
  // oldest first); then at most `prefetch` pages of `ahead` are uploaded. Negative numbers are
  // ignored. Returns the number of uploads this call made.
  int prepare(std::span<const int> visible, std::span<const int> ahead, int prefetch);

  // Texture to sample for an image number: its slot, the placeholder (failed file) or blank paper
  // (past the end, or not resident: the caller asked without prepare()).
  GLuint texture(int page) const;
  bool resident(int page) const;

  int pageCount() const { return int(pages_.size()); }
  int slots() const { return int(slots_.size()); }
  long long bytes() const;       // GPU memory of the slots and the two fallbacks (with mip levels)
  long long uploads() const { return uploads_; }  // total since start
  int warnings() const { return warnings_; }

 private:
  struct Slot {
    GLuint texture = 0;
    int page = -1;
    long long used = -1;  // frame it was last wanted in
  };
  bool upload(Slot& slot, int page);
  int slotOf(int page) const;
  int victim(std::span<const int> keep_a, std::span<const int> keep_b) const;

  std::vector<PageSource> pages_;
  std::vector<char> failed_;  // per page: warned once, shows the placeholder
  std::vector<Slot> slots_;
  TextureCacheOptions options_;
  WarningSink warn_;
  GLuint blank_ = 0, placeholder_ = 0;
  long long frame_ = 0, uploads_ = 0;
  int warnings_ = 0;
};

}  // namespace folio::render
