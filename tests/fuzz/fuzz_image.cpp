// libFuzzer target: any bytes either decode to a consistent image (PNG or JPEG, chosen by the
// signature as loadImage does) or throw folio::InputError naming the file; a crash, a leak, a
// longjmp over a destructor (ASan sees the leak) or another exception is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "core/error.h"
#include "image/image.h"
#include "image/image_io.h"

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace folio::image_detail;
  const std::vector<std::uint8_t> bytes(data, data + size);
  try {
    folio::Image img;
    if (isPng(bytes)) {
      img = loadPng("fuzz.img", bytes);
    } else if (isJpeg(bytes)) {
      img = loadJpeg("fuzz.img", bytes);
    } else {
      return 0;
    }
    check(img.width >= 1 && img.height >= 1 && img.width <= kMaxSide && img.height <= kMaxSide);
    check(img.channels == 1 || img.channels == 3 || img.channels == 4);
    check(img.pixels.size() == std::size_t(img.width) * img.height * img.channels);
    if (img.pixels.size() <= (1u << 20)) {
      const folio::Image small = folio::resized(img, 7, 5);
      check(small.pixels.size() == std::size_t(7 * 5 * img.channels));
    }
  } catch (const folio::InputError& e) {
    check(e.file() == "fuzz.img");
  }
  return 0;
}
