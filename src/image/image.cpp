// Dispatch by signature, file reading, PNG writing and resampling (the decoders are in
// image_png.cpp and image_jpeg.cpp).
#include "image/image.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "image/image_io.h"

namespace folio {
namespace image_detail {

void checkSize(const std::string& path, std::uint64_t w, std::uint64_t h, int channels) {
  if (w < 1 || h < 1 || w > std::uint64_t(kMaxSide) || h > std::uint64_t(kMaxSide) ||
      w * h * std::uint64_t(channels) > kMaxBytes) {
    throw InputError(path, 0,
                     "image is " + std::to_string(w) + "x" + std::to_string(h) +
                         "; folio reads images of 1..." + std::to_string(kMaxSide) +
                         " pixels a side and up to " + std::to_string(kMaxBytes >> 20) + " MiB");
  }
}

namespace {
struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

File openOrThrow(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw InputError(path, 0, std::string("cannot open: ") + std::strerror(errno));
  return File(f);
}
}  // namespace

std::vector<std::uint8_t> readFile(const std::string& path) {
  File f = openOrThrow(path);
  std::vector<std::uint8_t> bytes;
  std::uint8_t buf[1 << 16];
  for (;;) {
    const std::size_t n = std::fread(buf, 1, sizeof buf, f.get());
    bytes.insert(bytes.end(), buf, buf + n);
    if (n < sizeof buf) break;
    if (bytes.size() > kMaxBytes) throw InputError(path, 0, "file is larger than 512 MiB");
  }
  if (std::ferror(f.get())) {  // also a directory: fopen succeeds, fread fails with EISDIR
    throw InputError(path, 0, std::string("cannot read: ") + std::strerror(errno));
  }
  return bytes;
}

std::vector<std::uint8_t> readHead(const std::string& path, std::size_t n) {
  File f = openOrThrow(path);
  std::vector<std::uint8_t> head(n);
  head.resize(std::fread(head.data(), 1, n, f.get()));
  if (std::ferror(f.get())) {
    throw InputError(path, 0, std::string("cannot read: ") + std::strerror(errno));
  }
  return head;
}

bool isPng(const std::vector<std::uint8_t>& head) {
  static constexpr std::uint8_t kSig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  return head.size() >= 8 && std::equal(kSig, kSig + 8, head.begin());
}

bool isJpeg(const std::vector<std::uint8_t>& head) {
  return head.size() >= 3 && head[0] == 0xff && head[1] == 0xd8 && head[2] == 0xff;
}

}  // namespace image_detail

using namespace image_detail;

namespace {
[[noreturn]] void notAnImage(const std::string& path, std::size_t size) {
  throw InputError(path, 0,
                   size == 0 ? "empty file, expected a PNG or JPEG image"
                             : "not a PNG or JPEG image (unknown signature)");
}
}  // namespace

Image loadImage(const std::string& path) {
  const std::vector<std::uint8_t> bytes = readFile(path);
  if (isPng(bytes)) return loadPng(path, bytes);
  if (isJpeg(bytes)) return loadJpeg(path, bytes);
  notAnImage(path, bytes.size());
}

ImageInfo probeImage(const std::string& path) {
  const std::vector<std::uint8_t> head = readHead(path, 8);
  if (isPng(head)) return probePng(path);
  if (isJpeg(head)) return probeJpeg(path);
  notAnImage(path, head.size());
}

namespace {

// One output pixel along one axis: the source pixels it reads and their weights (sum 1).
struct Tap {
  int first = 0;                // first source index
  std::vector<float> weights;   // for first, first + 1, ...
};

// Area filter when shrinking: output pixel i covers [i, i + 1) * src / dst of the source and
// takes each source pixel by its overlap. Bilinear otherwise: the output pixel's centre mapped
// into the source, between the two nearest source centres, clamped at the borders.
std::vector<Tap> taps(int src, int dst) {
  std::vector<Tap> out(dst);
  const double scale = double(src) / dst;
  for (int i = 0; i < dst; ++i) {
    Tap& t = out[i];
    if (dst < src) {
      const double lo = i * scale, hi = (i + 1) * scale;
      const int first = int(std::floor(lo));
      const int last = std::min(src - 1, int(std::ceil(hi)) - 1);
      t.first = first;
      for (int s = first; s <= last; ++s) {
        const double overlap = std::min(hi, s + 1.0) - std::max(lo, double(s));
        t.weights.push_back(float(std::max(0.0, overlap) / scale));
      }
    } else {
      const double c = std::clamp((i + 0.5) * scale - 0.5, 0.0, double(src - 1));
      const int s0 = std::min(int(std::floor(c)), src - 1);
      const double f = c - s0;
      t.first = s0;
      t.weights.push_back(float(1.0 - f));
      if (s0 + 1 < src) t.weights.push_back(float(f));
    }
  }
  return out;
}

}  // namespace

Image resized(const Image& image, int w, int h) {
  if (w < 1 || h < 1 || image.width < 1 || image.height < 1 || image.channels < 1 ||
      image.pixels.size() != std::size_t(image.width) * image.height * image.channels) {
    throw std::invalid_argument("resized: empty or inconsistent image, or target size < 1");
  }
  const int c = image.channels, sw = image.width, sh = image.height;
  const std::vector<Tap> tx = taps(sw, w), ty = taps(sh, h);
  // Rows first (source height x target width, in float), then columns.
  std::vector<float> rows(std::size_t(sh) * w * c, 0.0f);
  for (int y = 0; y < sh; ++y) {
    const std::uint8_t* in = &image.pixels[std::size_t(y) * sw * c];
    float* out = &rows[std::size_t(y) * w * c];
    for (int x = 0; x < w; ++x) {
      const Tap& t = tx[x];
      for (std::size_t k = 0; k < t.weights.size(); ++k) {
        const std::uint8_t* p = in + std::size_t(t.first + int(k)) * c;
        for (int ch = 0; ch < c; ++ch) out[x * c + ch] += t.weights[k] * p[ch];
      }
    }
  }
  Image result{w, h, c, std::vector<std::uint8_t>(std::size_t(w) * h * c)};
  std::vector<float> acc(std::size_t(w) * c);
  for (int y = 0; y < h; ++y) {
    std::fill(acc.begin(), acc.end(), 0.0f);
    const Tap& t = ty[y];
    for (std::size_t k = 0; k < t.weights.size(); ++k) {
      const float* r = &rows[std::size_t(t.first + int(k)) * w * c];
      for (std::size_t i = 0; i < acc.size(); ++i) acc[i] += t.weights[k] * r[i];
    }
    std::uint8_t* out = &result.pixels[std::size_t(y) * w * c];
    for (std::size_t i = 0; i < acc.size(); ++i) {
      out[i] = std::uint8_t(std::clamp(std::lround(acc[i]), 0l, 255l));
    }
  }
  return result;
}

}  // namespace folio
