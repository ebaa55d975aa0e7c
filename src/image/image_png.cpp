// PNG through libpng's simplified API (png_image): libpng keeps its own setjmp/longjmp inside
// png_image_* and reports failure as a return value with image.message, so no longjmp ever
// crosses our C++ frames.
#include <png.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "core/error.h"
#include "image/image_io.h"

namespace folio {
namespace image_detail {
namespace {

// The layout loadImage delivers for a file's own format: alpha -> RGBA, colour -> RGB, else gray.
png_uint_32 deliveredFormat(png_uint_32 fileFormat) {
  if (fileFormat & PNG_FORMAT_FLAG_ALPHA) return PNG_FORMAT_RGBA;
  if (fileFormat & PNG_FORMAT_FLAG_COLOR) return PNG_FORMAT_RGB;
  return PNG_FORMAT_GRAY;
}

// libpng's simplified API takes a 16-bit file without gAMA, sRGB or iCCP to be linear light and
// brightens it on the way to 8-bit sRGB. Most 16-bit files without those chunks (scanners, raw
// exports) hold gamma-encoded values like any other PNG, so such files are read as they are and
// narrowed here. Walks the chunks before the first IDAT.
bool sixteenBitWithoutGamma(const std::vector<std::uint8_t>& b) {
  if (b.size() < 33 || b[24] != 16) return false;  // IHDR bit depth
  for (std::size_t pos = 8; pos + 8 <= b.size();) {
    const std::uint32_t len = std::uint32_t(b[pos]) << 24 | std::uint32_t(b[pos + 1]) << 16 |
                              std::uint32_t(b[pos + 2]) << 8 | b[pos + 3];
    const std::string type(reinterpret_cast<const char*>(&b[pos + 4]), 4);
    if (type == "gAMA" || type == "sRGB" || type == "iCCP") return false;
    if (type == "IDAT") return true;
    pos += 12 + std::size_t(len);
  }
  return true;
}

[[noreturn]] void fail(const std::string& path, png_image& img, const char* what) {
  const std::string msg = std::string(what) + " (libpng: " + img.message + ")";
  png_image_free(&img);
  throw InputError(path, 0, msg);
}

}  // namespace

ImageInfo probePng(const std::string& path) {
  png_image img;
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path.c_str())) fail(path, img, "bad PNG header");
  const png_uint_32 format = deliveredFormat(img.format);
  const ImageInfo info{int(img.width), int(img.height), int(PNG_IMAGE_PIXEL_CHANNELS(format))};
  png_image_free(&img);
  return info;
}

Image loadPng(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  Image out;
  std::vector<std::uint16_t> wide;
  loadPngInto(path, bytes, out, wide);
  return out;
}

void loadPngInto(const std::string& path, const std::vector<std::uint8_t>& bytes, Image& out,
                 std::vector<std::uint16_t>& wide) {
  png_image img;
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&img, bytes.data(), bytes.size())) {
    fail(path, img, "bad PNG header");
  }
  const bool narrow = sixteenBitWithoutGamma(bytes);
  img.format = deliveredFormat(img.format) | (narrow ? PNG_FORMAT_FLAG_LINEAR : 0);
  out.channels = int(PNG_IMAGE_PIXEL_CHANNELS(img.format));
  try {
    checkSize(path, img.width, img.height, out.channels);
    out.width = int(img.width);
    out.height = int(img.height);
    out.pixels.resize(std::size_t(out.width) * out.height * out.channels);
    if (narrow) wide.resize(out.pixels.size());
  } catch (...) {
    png_image_free(&img);
    throw;
  }
  void* buffer = narrow ? static_cast<void*>(wide.data()) : static_cast<void*>(out.pixels.data());
  if (!png_image_finish_read(&img, nullptr, buffer, 0, nullptr)) {
    fail(path, img, "corrupt or truncated PNG");
  }
  if (narrow) {
    // The 16-bit "linear" layout has premultiplied alpha; undo it while narrowing to 8 bits.
    const int c = out.channels;
    for (std::size_t p = 0; p < out.pixels.size(); p += std::size_t(c)) {
      const std::uint32_t a = c == 4 ? wide[p + 3] : 65535;
      for (int k = 0; k < c; ++k) {
        std::uint32_t v = wide[p + std::size_t(k)];
        if (k < 3 && c == 4) v = a ? std::min<std::uint32_t>(65535, (v * 65535 + a / 2) / a) : 0;
        out.pixels[p + std::size_t(k)] = std::uint8_t((v * 255 + 32767) / 65535);
      }
    }
  }
}

}  // namespace image_detail

void writePng(const std::string& path, const Image& image) {
  using namespace image_detail;
  if (image.channels != 1 && image.channels != 3 && image.channels != 4) {
    throw InputError(path, 0, "cannot write a PNG of " + std::to_string(image.channels) + " channels");
  }
  if (image.width < 1 || image.height < 1 ||
      image.pixels.size() != std::size_t(image.width) * image.height * image.channels) {
    throw InputError(path, 0, "cannot write an empty or inconsistent image as PNG");
  }
  png_image img;
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  img.width = png_uint_32(image.width);
  img.height = png_uint_32(image.height);
  img.format = image.channels == 1 ? PNG_FORMAT_GRAY
               : image.channels == 3 ? PNG_FORMAT_RGB
                                     : PNG_FORMAT_RGBA;
  // One encode into a buffer of the worst-case size (png_image_write_get_memory_size would
  // compress the whole image once more only to count the bytes).
  std::vector<std::uint8_t> encoded(PNG_IMAGE_PNG_SIZE_MAX(img));
  png_alloc_size_t size = encoded.size();
  if (!png_image_write_to_memory(&img, encoded.data(), &size, 0, image.pixels.data(), 0,
                                 nullptr)) {
    fail(path, img, "cannot encode PNG");
  }
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) throw InputError(path, 0, std::string("cannot create: ") + std::strerror(errno));
  const bool wrote = std::fwrite(encoded.data(), 1, size, f) == size;
  const int err = errno;
  if (std::fclose(f) != 0 || !wrote) {
    throw InputError(path, 0, std::string("cannot write: ") + std::strerror(wrote ? errno : err));
  }
}

}  // namespace folio
