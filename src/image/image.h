#pragma once
// Page images: 8-bit PNG and JPEG in, PNG out, and resampling to a display's size. The decoders'
// setjmp/longjmp error paths stay inside small C-style functions in the .cpp files, so a bad file
// never jumps over a C++ destructor; every failure is a folio::InputError naming the file.
#include <cstdint>
#include <string>
#include <vector>

namespace folio {

// 8 bits per channel, rows top-down, no padding: pixel (x, y) channel c is
// pixels[(y * width + x) * channels + c]. channels is 1 (gray), 3 (RGB) or 4 (RGBA).
struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<std::uint8_t> pixels;
};

// What a file's header says, without decoding the pixels (cheap: reads a few hundred bytes).
// channels is what loadImage will return for the file (1, 3 or 4).
struct ImageInfo {
  int width = 0, height = 0, channels = 0;
};

// Decodes a PNG or JPEG, chosen by the file's signature (not its name). Palette, 16-bit and
// gray+alpha PNGs are converted to 1, 3 or 4 channels of 8 bits; CMYK JPEGs are rejected.
// Throws InputError("path", 0, what) for a missing, truncated, garbled or unsupported file.
Image loadImage(const std::string& path);

// Reads only the header; throws InputError like loadImage for a missing or non-image file.
// A file whose header is fine but whose data is truncated probes fine and fails in loadImage.
ImageInfo probeImage(const std::string& path);

// Writes an 8-bit PNG (gray, RGB or RGBA by image.channels); throws InputError naming the path.
void writePng(const std::string& path, const Image& image);

// Resamples to w x h (both >= 1), keeping channels: in each direction that shrinks, every output
// pixel is the area-weighted mean of the source pixels it covers; a direction that grows (or keeps
// its size) uses bilinear interpolation between pixel centres, clamped at the edges.
Image resized(const Image& image, int w, int h);

// The working memory of resizeInto, kept between calls: once it has served the largest page of a
// book it serves every other page without allocating (the page decoder sizes it at start-up).
struct ResizeScratch {
  struct Taps {  // output pixel i reads first[i], first[i] + 1, ... with weights[begin[i]..begin[i+1])
    std::vector<int> first, begin;
    std::vector<float> weights;
  };
  Taps x, y;
  std::vector<float> rows, acc;
};

// resized() into out, reusing out.pixels' and scratch's capacity (the same pixels as resized).
void resizeInto(const Image& image, int w, int h, ResizeScratch& scratch, Image& out);

// The working memory of loadImageInto: the file's bytes and a 16-bit PNG's wide pixels.
struct DecodeScratch {
  std::vector<std::uint8_t> file;
  std::vector<std::uint16_t> wide;
};

// loadImage() into out, reusing out.pixels' and scratch's capacity: nothing of folio's own is
// allocated when they are large enough (libpng and libjpeg allocate inside themselves).
void loadImageInto(const std::string& path, DecodeScratch& scratch, Image& out);

}  // namespace folio
