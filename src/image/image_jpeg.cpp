// JPEG through libjpeg(-turbo). libjpeg reports errors through error_exit, which must not
// return, so it longjmps back to the setjmp in one of the two C-style functions below. Between
// setjmp and longjmp only libjpeg's C frames and trivially destructible locals exist, so no C++
// destructor is skipped; the C++ callers allocate before and throw after.
#include <csetjmp>
#include <cstdio>
// jpeglib.h needs size_t and FILE declared first.
#include <jpeglib.h>

#include <cerrno>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "image/image_io.h"

namespace folio::image_detail {
namespace {

struct JpegContext {
  jpeg_decompress_struct cinfo;
  jpeg_error_mgr err;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void onError(j_common_ptr cinfo) {
  JpegContext* c = reinterpret_cast<JpegContext*>(cinfo->client_data);
  (*cinfo->err->format_message)(cinfo, c->message);
  std::longjmp(c->jump, 1);
}

// Warnings (level -1) mean corrupt data that libjpeg would paper over with gray, e.g.
// "Premature end of JPEG file" for a truncated one: a page with a gray band is a broken page,
// so they fail like errors. Trace messages (level >= 0) are ignored.
void onMessage(j_common_ptr cinfo, int level) {
  if (level < 0) onError(cinfo);
}

struct JpegHeader {
  int width, height, channels;  // channels 0: a colour space folio does not read (CMYK, YCCK)
};

void setUp(JpegContext* c) {
  c->cinfo.err = jpeg_std_error(&c->err);
  c->err.error_exit = onError;
  c->err.emit_message = onMessage;
  c->cinfo.client_data = c;
  c->message[0] = '\0';
}

int channelsFor(J_COLOR_SPACE space) {
  switch (space) {
    case JCS_GRAYSCALE: return 1;
    case JCS_YCbCr:
    case JCS_RGB: return 3;
    default: return 0;
  }
}

// Reads the header from a FILE (probe) or from memory (file == nullptr). 0 on success.
int readJpegHeader(JpegContext* c, std::FILE* file, const unsigned char* data, unsigned long size,
                   JpegHeader* out) {
  setUp(c);
  if (setjmp(c->jump)) {
    jpeg_destroy_decompress(&c->cinfo);
    return -1;
  }
  jpeg_create_decompress(&c->cinfo);
  if (file != nullptr) {
    jpeg_stdio_src(&c->cinfo, file);
  } else {
    jpeg_mem_src(&c->cinfo, data, size);
  }
  jpeg_read_header(&c->cinfo, TRUE);
  out->width = int(c->cinfo.image_width);
  out->height = int(c->cinfo.image_height);
  out->channels = channelsFor(c->cinfo.jpeg_color_space);
  jpeg_destroy_decompress(&c->cinfo);
  return 0;
}

// Decodes into pixels, which holds h rows of w * channels bytes (as readJpegHeader found).
int decodeJpeg(JpegContext* c, const unsigned char* data, unsigned long size, int channels,
               unsigned char* pixels, std::size_t capacity) {
  setUp(c);
  if (setjmp(c->jump)) {
    jpeg_destroy_decompress(&c->cinfo);
    return -1;
  }
  jpeg_create_decompress(&c->cinfo);
  jpeg_mem_src(&c->cinfo, data, size);
  jpeg_read_header(&c->cinfo, TRUE);
  c->cinfo.out_color_space = channels == 1 ? JCS_GRAYSCALE : JCS_RGB;
  jpeg_start_decompress(&c->cinfo);
  const std::size_t stride = std::size_t(c->cinfo.output_width) * c->cinfo.output_components;
  if (stride * c->cinfo.output_height != capacity) {
    std::strcpy(c->message, "decoded size differs from the header");
    jpeg_destroy_decompress(&c->cinfo);
    return -1;
  }
  while (c->cinfo.output_scanline < c->cinfo.output_height) {
    JSAMPROW row = pixels + std::size_t(c->cinfo.output_scanline) * stride;
    jpeg_read_scanlines(&c->cinfo, &row, 1);
  }
  jpeg_finish_decompress(&c->cinfo);
  jpeg_destroy_decompress(&c->cinfo);
  return 0;
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

JpegHeader headerOrThrow(const std::string& path, int rc, const JpegContext& c,
                         const JpegHeader& h) {
  if (rc != 0) throw InputError(path, 0, std::string("bad JPEG header (libjpeg: ") + c.message + ")");
  if (h.channels == 0) {
    throw InputError(path, 0, "JPEG colour space is not gray or RGB/YCbCr (CMYK is not supported)");
  }
  return h;
}

}  // namespace

ImageInfo probeJpeg(const std::string& path) {
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (!f) throw InputError(path, 0, std::string("cannot open: ") + std::strerror(errno));
  auto c = std::make_unique<JpegContext>();
  JpegHeader h{};
  const int rc = readJpegHeader(c.get(), f.get(), nullptr, 0, &h);
  headerOrThrow(path, rc, *c, h);
  return {h.width, h.height, h.channels};
}

Image loadJpeg(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  Image out;
  loadJpegInto(path, bytes, out);
  return out;
}

void loadJpegInto(const std::string& path, const std::vector<std::uint8_t>& bytes, Image& out) {
  JpegContext c{};  // on the stack: a decode allocates nothing of folio's own
  JpegHeader h{};
  const int rc = readJpegHeader(&c, nullptr, bytes.data(), bytes.size(), &h);
  headerOrThrow(path, rc, c, h);
  checkSize(path, h.width, h.height, h.channels);
  out.width = h.width;
  out.height = h.height;
  out.channels = h.channels;
  out.pixels.resize(std::size_t(h.width) * h.height * h.channels);
  if (decodeJpeg(&c, bytes.data(), bytes.size(), h.channels, out.pixels.data(),
                 out.pixels.size()) != 0) {
    throw InputError(path, 0, std::string("corrupt or truncated JPEG (libjpeg: ") + c.message + ")");
  }
}

}  // namespace folio::image_detail
