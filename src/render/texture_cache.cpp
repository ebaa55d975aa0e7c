#include "render/texture_cache.h"

#include <algorithm>
#include <cstdint>

#include "core/error.h"
#include "image/image.h"

namespace folio::render {
namespace {

bool contains(std::span<const int> list, int page) {
  return std::find(list.begin(), list.end(), page) != list.end();
}

long long mippedBytes(int w, int h, int bpp) {
  long long total = 0;
  for (;;) {
    total += (long long)w * h * bpp;
    if (w == 1 && h == 1) return total;
    w = std::max(1, w / 2);
    h = std::max(1, h / 2);
  }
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

void uploadRgb(GLuint t, int w, int h, const std::uint8_t* rgb) {
  glBindTexture(GL_TEXTURE_2D, t);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB, w, h, 0, GL_RGB, GL_UNSIGNED_BYTE, rgb);
  glGenerateMipmap(GL_TEXTURE_2D);
}

// Any 1-, 3- or 4-channel image as tightly packed RGB (alpha composited over white paper).
std::vector<std::uint8_t> toRgb(const Image& img) {
  std::vector<std::uint8_t> rgb(std::size_t(img.width) * img.height * 3);
  for (std::size_t p = 0, n = std::size_t(img.width) * img.height; p < n; ++p) {
    const std::uint8_t* s = &img.pixels[p * img.channels];
    for (int c = 0; c < 3; ++c) {
      int v = img.channels >= 3 ? s[c] : s[0];
      if (img.channels == 4) v = (v * s[3] + 255 * (255 - s[3]) + 127) / 255;
      rgb[p * 3 + c] = std::uint8_t(v);
    }
  }
  return rgb;
}

}  // namespace

TextureCache::TextureCache(std::vector<PageSource> pages, const TextureCacheOptions& options,
                           WarningSink warn)
    : pages_(std::move(pages)), failed_(pages_.size(), 0), options_(options),
      warn_(std::move(warn)) {
  for (std::size_t i = 0; i < pages_.size(); ++i) failed_[i] = pages_[i].failed ? 1 : 0;
  options_.slots = std::max(1, options_.slots);
  slots_.resize(std::size_t(options_.slots));
  for (Slot& s : slots_) {
    s.texture = makeTexture();
    uploadRgb(s.texture, options_.width, options_.height, nullptr);  // storage now, not per frame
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
  uploadRgb(blank_, 16, 16, white);
  placeholder_ = makeTexture();
  uploadRgb(placeholder_, 16, 16, gray);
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

bool TextureCache::upload(Slot& slot, int page) {
  Image img;
  try {
    img = resized(loadImage(pages_[std::size_t(page)].path), options_.width, options_.height);
  } catch (const std::exception& e) {
    failed_[std::size_t(page)] = 1;
    ++warnings_;
    if (warn_) warn_(std::string("warning: ") + e.what() + " (showing a placeholder page)");
    return false;
  }
  const std::vector<std::uint8_t> rgb = toRgb(img);
  glBindTexture(GL_TEXTURE_2D, slot.texture);  // storage was made at start-up: refill it
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, img.width, img.height, GL_RGB, GL_UNSIGNED_BYTE,
                  rgb.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  slot.page = page;
  ++uploads_;
  return true;
}

int TextureCache::prepare(std::span<const int> visible, std::span<const int> ahead, int prefetch) {
  ++frame_;
  int uploaded = 0;
  auto wants = [&](int page) {  // a page that has a file, has not failed and is not resident
    if (page < 0 || page >= pageCount() || pages_[std::size_t(page)].path.empty()) return false;
    if (failed_[std::size_t(page)]) return false;
    const int s = slotOf(page);
    if (s >= 0) {
      slots_[std::size_t(s)].used = frame_;
      return false;
    }
    return true;
  };
  for (int page : visible) {
    if (!wants(page)) continue;
    const int v = victim(visible, {});
    if (v < 0) break;  // more visible pages than slots: the rest show blank paper
    Slot& slot = slots_[std::size_t(v)];
    slot.page = -1;
    if (upload(slot, page)) {
      slot.used = frame_;
      ++uploaded;
    }
  }
  for (int page : ahead) {
    if (prefetch <= 0) break;
    if (!wants(page)) continue;
    const int v = victim(visible, ahead);
    if (v < 0) break;
    Slot& slot = slots_[std::size_t(v)];
    slot.page = -1;
    --prefetch;
    if (upload(slot, page)) {
      slot.used = frame_ - 1;  // wanted soon, but the first to go if a visible page needs room
      ++uploaded;
    }
  }
  return uploaded;
}

GLuint TextureCache::texture(int page) const {
  if (page < 0 || page >= pageCount()) return blank_;
  if (failed_[std::size_t(page)]) return placeholder_;
  const int s = slotOf(page);
  return s >= 0 ? slots_[std::size_t(s)].texture : blank_;
}

long long TextureCache::bytes() const {
  return (long long)slots_.size() * mippedBytes(options_.width, options_.height, 3) +
         2 * mippedBytes(16, 16, 3);
}

}  // namespace folio::render
