#include "render/texture_cache.h"

#include <algorithm>
#include <array>
#include <cstdint>


namespace folio::render {
namespace {

bool contains(std::span<const int> list, int page) {
  return std::find(list.begin(), list.end(), page) != list.end();
}

GLuint makeTexture() {
  GLuint t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return t;
}

GLenum formatOf(int channels) { return channels == 1 ? GL_LUMINANCE : GL_RGB; }

// Storage (and pixels, if given) for a whole texture; mip levels made from level 0.
void uploadWhole(GLuint t, int w, int h, int channels, const std::uint8_t* pixels) {
  glBindTexture(GL_TEXTURE_2D, t);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  const GLenum f = formatOf(channels);
  glTexImage2D(GL_TEXTURE_2D, 0, GLint(f), w, h, 0, f, GL_UNSIGNED_BYTE, pixels);
  glGenerateMipmap(GL_TEXTURE_2D);
}

// The decoder for a cache: its buffers at the texture size, its scratch for the largest page.
PageDecoderOptions decoderOptions(const std::vector<PageSource>& pages, const TextureCacheOptions& o) {
  PageDecoderOptions d;
  d.threaded = o.decode_thread;
  d.buffers = o.decode_thread ? std::max(1, o.decode_buffers) : 1;
  d.width = o.width;
  d.height = o.height;
  d.channels = o.channels;
  d.decode = o.decode;
  for (const PageSource& p : pages) {
    d.source_width = std::max(d.source_width, p.width);
    d.source_height = std::max(d.source_height, p.height);
    d.source_channels = std::max(d.source_channels, p.channels);
  }
  return d;
}

}  // namespace

long long mippedTextureBytes(int w, int h, int texel_bytes) {
  long long total = 0;
  for (;;) {
    total += (long long)w * h * texel_bytes;
    if (w == 1 && h == 1) return total;
    w = std::max(1, w / 2);
    h = std::max(1, h / 2);
  }
}

TextureCache::TextureCache(std::vector<PageSource> pages, const TextureCacheOptions& options,
                           WarningSink warn)
    : pages_(std::move(pages)), failed_(pages_.size(), 0), options_(options),
      warn_(std::move(warn)), decoder_(decoderOptions(pages_, options_)) {
  for (std::size_t i = 0; i < pages_.size(); ++i) failed_[i] = pages_[i].failed ? 1 : 0;
  options_.slots = std::max(1, options_.slots);
  options_.channels = options_.channels == 1 ? 1 : 3;
  slots_.resize(std::size_t(options_.slots));
  for (Slot& s : slots_) {
    s.texture = makeTexture();
    uploadWhole(s.texture, options_.width, options_.height, options_.channels, nullptr);  // storage now, not per frame
  }
  // Blank paper and the placeholder: 16x16, the placeholder with a faint diagonal cross.
  std::uint8_t white[16 * 16 * 3], gray[16 * 16 * 3];
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x)
      for (int c = 0; c < 3; ++c) {
        white[(y * 16 + x) * 3 + c] = 255;
        gray[(y * 16 + x) * 3 + c] = (x == y || x == 15 - y) ? 176 : 200;
      }
  blank_ = makeTexture();
  uploadWhole(blank_, 16, 16, 3, white);
  placeholder_ = makeTexture();
  uploadWhole(placeholder_, 16, 16, 3, gray);
}

TextureCache::~TextureCache() {
  for (Slot& s : slots_) glDeleteTextures(1, &s.texture);
  glDeleteTextures(1, &blank_);
  glDeleteTextures(1, &placeholder_);
}

int TextureCache::slotOf(int page) const {
  for (std::size_t i = 0; i < slots_.size(); ++i)
    if (slots_[i].page == page) return int(i);
  return -1;
}

bool TextureCache::resident(int page) const { return page >= 0 && slotOf(page) >= 0; }

int TextureCache::victim(std::span<const int> keep_a, std::span<const int> keep_b) const {
  int best = -1;
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    const Slot& s = slots_[i];
    if (s.page < 0) return int(i);
    if (contains(keep_a, s.page) || contains(keep_b, s.page)) continue;
    if (best < 0 || s.used < slots_[std::size_t(best)].used) best = int(i);
  }
  return best;
}

void TextureCache::upload(Slot& slot, int page, const std::uint8_t* pixels) {
  glBindTexture(GL_TEXTURE_2D, slot.texture);  // storage was made at start-up: refill it
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, options_.width, options_.height, formatOf(options_.channels),
                  GL_UNSIGNED_BYTE, pixels);
  glGenerateMipmap(GL_TEXTURE_2D);
  slot.page = page;
  ++uploads_;
}

bool TextureCache::wanted(int page) {
  // A page that has a file, has not failed and is not resident (a resident one is marked used).
  if (page < 0 || page >= pageCount() || pages_[std::size_t(page)].path.empty()) return false;
  if (failed_[std::size_t(page)]) return false;
  const int s = slotOf(page);
  if (s >= 0) {
    slots_[std::size_t(s)].used = frame_;
    return false;
  }
  return true;
}

int TextureCache::collect(std::span<const int> visible, std::span<const int> ahead, int budget) {
  std::array<FinishedDecode, 16> done;
  const int n = decoder_.finished(std::span(done).first(
      std::size_t(std::min<int>(int(done.size()), decoder_.buffers()))));
  int uploaded = 0;
  // Visible pages first, then the ones ahead, each in the order they were asked for.
  for (int pass = 0; pass < 2; ++pass) {
    for (int k = 0; k < n; ++k) {
      FinishedDecode& d = done[std::size_t(k)];
      if (d.buffer < 0) continue;
      if (!d.ok) {
        failed_[std::size_t(d.page)] = 1;
        ++warnings_;
        if (warn_) warn_(std::string("warning: ") + d.error + " (showing a placeholder page)");
      } else {
        const bool seen = contains(visible, d.page);
        const bool soon = seen || contains(ahead, d.page);
        if (pass == 0 && !seen && soon) continue;  // a page ahead: after the visible ones
        if (soon && slotOf(d.page) < 0) {
          if (uploaded >= budget) continue;  // stays finished: a later call uploads it
          const int v = seen ? victim(visible, {}) : victim(visible, ahead);
          if (v >= 0) {
            Slot& slot = slots_[std::size_t(v)];
            upload(slot, d.page, decoder_.pixels(d.buffer));
            // a page ahead is wanted soon, but the first to go if a visible page needs room
            slot.used = seen ? frame_ : frame_ - 1;
            ++uploaded;
          }
        }
        // else: no longer wanted (the book moved on), or no room: dropped
      }
      decoder_.release(d.buffer);
      d.buffer = -1;
    }
  }
  return uploaded;
}

int TextureCache::prepare(std::span<const int> visible, std::span<const int> ahead, int prefetch) {
  ++frame_;
  const bool sync = !decoder_.threaded();
  int uploaded = 0;
  const int unlimited = 1 << 20;
  if (!sync) {
    decoder_.cancelUnless(visible, ahead);
    uploaded += collect(visible, ahead, std::max(1, options_.uploads_per_call));
  }
  auto ask = [&](int page, bool seen) {  // true: a decode was started
    if (!wanted(page) || decoder_.inFlight(page)) return false;
    if ((seen ? victim(visible, {}) : victim(visible, ahead)) < 0) return false;  // no room
    if (!decoder_.request(page, &pages_[std::size_t(page)].path)) return false;
    if (sync) uploaded += collect(visible, ahead, unlimited);  // decoded already: upload it
    return true;
  };
  for (int page : visible) ask(page, true);
  for (int page : ahead) {
    if (prefetch <= 0) break;
    if (ask(page, false)) --prefetch;
  }
  return uploaded;
}

int TextureCache::finishDecodes(std::span<const int> visible, std::span<const int> ahead) {
  decoder_.drain();
  return collect(visible, ahead, 1 << 20);
}

GLuint TextureCache::texture(int page) const {
  if (page < 0 || page >= pageCount()) return blank_;
  if (failed_[std::size_t(page)]) return placeholder_;
  const int s = slotOf(page);
  return s >= 0 ? slots_[std::size_t(s)].texture : blank_;
}

long long TextureCache::bytes() const {
  return (long long)slots_.size() * mippedTextureBytes(options_.width, options_.height, options_.channels) +
         2 * mippedTextureBytes(16, 16, 3);
}

}  // namespace folio::render
