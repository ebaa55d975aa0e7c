// Binary PGM/PPM reading (pnm.h).
#include <algorithm>
#include <cctype>
#include <cstdint>
#include <string>
#include <vector>

#include "core/error.h"
#include "image/image_io.h"
#include "image/pnm.h"

namespace folio {
namespace {

struct PnmHeader {
  ImageInfo info;
  std::size_t data_offset = 0;
};

// Netpbm header: magic, then width, height, maxval as decimal numbers separated by whitespace
// and '#' comments to the end of the line; one whitespace byte, then the pixels.
PnmHeader parseHeader(const std::string& path, const std::vector<std::uint8_t>& b) {
  if (b.size() < 2 || b[0] != 'P' || (b[1] != '5' && b[1] != '6')) {
    throw InputError(path, 0, "not a binary PGM or PPM (P5/P6) file");
  }
  std::size_t pos = 2;
  auto number = [&](const char* what) {
    for (;;) {
      while (pos < b.size() && std::isspace(b[pos])) ++pos;
      if (pos < b.size() && b[pos] == '#') {
        while (pos < b.size() && b[pos] != '\n') ++pos;
        continue;
      }
      break;
    }
    std::uint64_t v = 0;
    const std::size_t start = pos;
    while (pos < b.size() && std::isdigit(b[pos]) && pos - start < 9) v = v * 10 + (b[pos++] - '0');
    if (pos == start || pos >= b.size() || !std::isspace(b[pos])) {
      throw InputError(path, 0, std::string("PNM header: bad or missing ") + what);
    }
    return v;
  };
  PnmHeader h;
  const std::uint64_t w = number("width"), ht = number("height"), maxval = number("maxval");
  if (maxval != 255) throw InputError(path, 0, "PNM maxval " + std::to_string(maxval) + "; folio reads 8-bit (255) only");
  h.info.channels = b[1] == '5' ? 1 : 3;
  image_detail::checkSize(path, w, ht, h.info.channels);
  h.info.width = int(w), h.info.height = int(ht);
  h.data_offset = pos + 1;  // the single whitespace byte after maxval
  return h;
}

}  // namespace

ImageInfo probePnm(const std::string& path) {
  // Three numbers of at most 9 digits, with the odd comment: 512 bytes is plenty for pdftoppm's.
  return parseHeader(path, image_detail::readHead(path, 512)).info;
}

Image loadPnm(const std::string& path) {
  const std::vector<std::uint8_t> bytes = image_detail::readFile(path);
  const PnmHeader h = parseHeader(path, bytes);
  const std::size_t size = std::size_t(h.info.width) * h.info.height * h.info.channels;
  if (bytes.size() < h.data_offset + size) {
    throw InputError(path, 0, "truncated PNM: " + std::to_string(bytes.size() - std::min(bytes.size(), h.data_offset)) +
                                  " of " + std::to_string(size) + " bytes of pixels");
  }
  Image img{h.info.width, h.info.height, h.info.channels, {}};
  img.pixels.assign(bytes.begin() + std::ptrdiff_t(h.data_offset), bytes.begin() + std::ptrdiff_t(h.data_offset + size));
  return img;
}

}  // namespace folio
