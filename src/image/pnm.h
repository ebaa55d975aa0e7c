#pragma once
// Binary PGM (P5) and PPM (P6) at 8 bits, the uncompressed pages pdftoppm writes by default:
// folio-pack reads them back instead of PNGs, which pdftoppm spends most of its time compressing
// only for folio-pack to decode them at once. Not a page format of book folders (loadImage).
#include <string>

#include "image/image.h"

namespace folio {

// Reads the header only. Throws InputError naming the file when it is missing, not a P5/P6 file,
// its maxval is not 255, or its size is outside image_io.h's limits.
ImageInfo probePnm(const std::string& path);

// Decodes the whole file: 1 channel for P5, 3 for P6. Throws InputError naming the file like
// probePnm, and for pixel data shorter than the header says.
Image loadPnm(const std::string& path);

}  // namespace folio
