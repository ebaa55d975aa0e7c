#pragma once
// A book folder: DIR/book.ini (book_file.h, with a [pages] section) and the page images it names.
//
//   DIR/book.ini        [book] leaves = 40 ... [pages] pattern = pages/%03d.png, count = 80
//   DIR/pages/001.png   image 0: leaf 0's recto (the first page)
//   DIR/pages/002.png   image 1: leaf 0's verso
//   ...                 image i = 2k (leaf k recto) or 2k + 1 (leaf k verso) is file first + i
//
// loadBookFolder checks what can be checked cheaply, from the image headers only:
//   errors (InputError, exit 2 in tools): no folder, no book.ini, a bad book.ini, a [sheet]
//     scene, images whose size differs from the first readable one, or whose aspect differs from
//     the page's width_mm/height_mm by more than kAspectTolerance (each names the image file);
//   not fatal: a missing image, or one whose header cannot be read. Its PageImage says so and
//     carries the one warning line; the reader shows a neutral placeholder page instead.
// A file that probes fine can still fail to decode (truncated data): loadImage then throws an
// InputError the renderer catches, treating the page like an Unreadable one.
// A book.ini without [pages] is a book of blank paper (one warning says so).
#include <string>
#include <vector>

#include "book/book_spec.h"

namespace folio::book {

// Relative difference allowed between image width/height and width_mm/height_mm: 2 %
// covers rounding when a page is rasterised to whole pixels (1 px in 50).
inline constexpr double kAspectTolerance = 0.02;

struct PageImage {
  enum class State {
    Blank,       // no image by design: no [pages], or past count with fill = blank
    Ok,          // the header was read; width/height/channels are set
    Missing,     // the file does not exist
    Unreadable,  // the file exists but its header is not a PNG/JPEG folio reads
  };
  State state = State::Blank;
  std::string path;      // the file (folder + pattern), empty for Blank
  int width = 0, height = 0, channels = 0;
  std::string warning;   // Missing / Unreadable: "file: what", one line
};

struct BookFolder {
  std::string dir;                  // as given, without a trailing '/'
  std::string book_file;            // dir + "/book.ini"
  SceneSpec scene;                  // a book (scene.book is set)
  std::vector<PageImage> pages;     // 2 * leaves entries, index = image number
  int page_width_px = 0;            // the common size of the Ok images (0 when none is)
  int page_height_px = 0;
  std::vector<std::string> warnings;  // one line each, in page order
};

// Image number of a page: leaf k (0 = the first leaf of the book), recto or verso.
inline int pageImageIndex(int leaf, bool verso) { return 2 * leaf + (verso ? 1 : 0); }

// Reads DIR/book.ini and probes every page image. `dir` may also name the book.ini itself.
BookFolder loadBookFolder(const std::string& dir);

}  // namespace folio::book
