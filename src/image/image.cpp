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
  std::vector<std::uint8_t> bytes;
  readFileInto(path, bytes);
  return bytes;
}

void readFileInto(const std::string& path, std::vector<std::uint8_t>& bytes) {
  File f = openOrThrow(path);
  bytes.clear();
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

void loadImageInto(const std::string& path, DecodeScratch& scratch, Image& out) {
  readFileInto(path, scratch.file);
  if (isPng(scratch.file)) return loadPngInto(path, scratch.file, out, scratch.wide);
  if (isJpeg(scratch.file)) return loadJpegInto(path, scratch.file, out);
  notAnImage(path, scratch.file.size());
}

ImageInfo probeImage(const std::string& path) {
  const std::vector<std::uint8_t> head = readHead(path, 8);
  if (isPng(head)) return probePng(path);
  if (isJpeg(head)) return probeJpeg(path);
  notAnImage(path, head.size());
}

namespace {

// Area filter when shrinking: output pixel i covers [i, i + 1) * src / dst of the source and
// takes each source pixel by its overlap. Bilinear otherwise: the output pixel's centre mapped
// into the source, between the two nearest source centres, clamped at the borders.
void taps(int src, int dst, ResizeScratch::Taps& t) {
  t.first.resize(std::size_t(dst));
  t.begin.resize(std::size_t(dst) + 1);
  t.weights.clear();
  const double scale = double(src) / dst;
  for (int i = 0; i < dst; ++i) {
    t.begin[std::size_t(i)] = int(t.weights.size());
    if (dst < src) {
      const double lo = i * scale, hi = (i + 1) * scale;
      const int first = int(std::floor(lo));
      const int last = std::min(src - 1, int(std::ceil(hi)) - 1);
      t.first[std::size_t(i)] = first;
      for (int s = first; s <= last; ++s) {
        const double overlap = std::min(hi, s + 1.0) - std::max(lo, double(s));
        t.weights.push_back(float(std::max(0.0, overlap) / scale));
      }
    } else {
      const double c = std::clamp((i + 0.5) * scale - 0.5, 0.0, double(src - 1));
      const int s0 = std::min(int(std::floor(c)), src - 1);
      const double f = c - s0;
      t.first[std::size_t(i)] = s0;
      t.weights.push_back(float(1.0 - f));
      if (s0 + 1 < src) t.weights.push_back(float(f));
    }
  }
  t.begin[std::size_t(dst)] = int(t.weights.size());
}

}  // namespace

Image resized(const Image& image, int w, int h) {
  ResizeScratch scratch;
  Image result;
  resizeInto(image, w, h, scratch, result);
  return result;
}

void resizeInto(const Image& image, int w, int h, ResizeScratch& scratch, Image& result) {
  if (w < 1 || h < 1 || image.width < 1 || image.height < 1 || image.channels < 1 ||
      image.pixels.size() != std::size_t(image.width) * image.height * image.channels) {
    throw std::invalid_argument("resized: empty or inconsistent image, or target size < 1");
  }
  const int c = image.channels, sw = image.width, sh = image.height;
  taps(sw, w, scratch.x);
  taps(sh, h, scratch.y);
  const ResizeScratch::Taps &tx = scratch.x, &ty = scratch.y;
  // Rows first (source height x target width, in float), then columns.
  std::vector<float>& rows = scratch.rows;
  rows.assign(std::size_t(sh) * w * c, 0.0f);
  for (int y = 0; y < sh; ++y) {
    const std::uint8_t* in = &image.pixels[std::size_t(y) * sw * c];
    float* out = &rows[std::size_t(y) * w * c];
    for (int x = 0; x < w; ++x) {
      const int first = tx.first[std::size_t(x)];
      for (int k = tx.begin[std::size_t(x)], e = tx.begin[std::size_t(x) + 1]; k < e; ++k) {
        const float wk = tx.weights[std::size_t(k)];
        const std::uint8_t* p = in + std::size_t(first + (k - tx.begin[std::size_t(x)])) * c;
        for (int ch = 0; ch < c; ++ch) out[x * c + ch] += wk * p[ch];
      }
    }
  }
  result.width = w;
  result.height = h;
  result.channels = c;
  result.pixels.resize(std::size_t(w) * h * c);
  std::vector<float>& acc = scratch.acc;
  acc.resize(std::size_t(w) * c);
  for (int y = 0; y < h; ++y) {
    std::fill(acc.begin(), acc.end(), 0.0f);
    const int first = ty.first[std::size_t(y)];
    for (int k = ty.begin[std::size_t(y)], e = ty.begin[std::size_t(y) + 1]; k < e; ++k) {
      const float wk = ty.weights[std::size_t(k)];
      const float* r = &rows[std::size_t(first + (k - ty.begin[std::size_t(y)])) * w * c];
      for (std::size_t i = 0; i < acc.size(); ++i) acc[i] += wk * r[i];
    }
    std::uint8_t* out = &result.pixels[std::size_t(y) * w * c];
    for (std::size_t i = 0; i < acc.size(); ++i) {
      out[i] = std::uint8_t(std::clamp(std::lround(acc[i]), 0l, 255l));
    }
  }
}

}  // namespace folio
