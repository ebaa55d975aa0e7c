// PNG through libpng's simplified API (png_image): libpng keeps its own setjmp/longjmp inside
// png_image_* and reports failure as a return value with image.message, so no longjmp ever
// crosses our C++ frames.
#include <png.h>

#include <cerrno>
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
  png_image img;
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&img, bytes.data(), bytes.size())) {
    fail(path, img, "bad PNG header");
  }
  img.format = deliveredFormat(img.format);
  Image out;
  out.channels = int(PNG_IMAGE_PIXEL_CHANNELS(img.format));
  try {
    checkSize(path, img.width, img.height, out.channels);
    out.width = int(img.width);
    out.height = int(img.height);
    out.pixels.resize(PNG_IMAGE_SIZE(img));
  } catch (...) {
    png_image_free(&img);
    throw;
  }
  if (!png_image_finish_read(&img, nullptr, out.pixels.data(), 0, nullptr)) {
    fail(path, img, "corrupt or truncated PNG");
  }
  return out;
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
  png_alloc_size_t size = 0;
  if (!png_image_write_get_memory_size(img, size, 0, image.pixels.data(), 0, nullptr)) {
    fail(path, img, "cannot encode PNG");
  }
  std::vector<std::uint8_t> encoded(size);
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
