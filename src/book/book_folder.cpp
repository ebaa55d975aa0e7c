// Book folders: the book file plus a header probe of every page image.
#include "book/book_folder.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>

#include "book/book_file.h"
#include "core/error.h"
#include "core/ini.h"
#include "image/image.h"

namespace folio::book {
namespace {

namespace fs = std::filesystem;

std::string withoutTrailingSlash(std::string s) {
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  return s;
}

std::string sizeText(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

}  // namespace

BookFolder loadBookFolder(const std::string& dir_or_file) {
  BookFolder book;
  std::error_code ec;
  std::string dir = withoutTrailingSlash(dir_or_file);
  if (fs::is_regular_file(dir, ec)) {
    book.book_file = dir;
    const fs::path parent = fs::path(dir).parent_path();
    dir = parent.empty() ? "." : parent.string();
  } else if (fs::is_directory(dir, ec)) {
    book.book_file = dir + "/book.ini";
    if (!fs::exists(book.book_file, ec)) {
      throw InputError(dir, 0, "not a book folder: it has no book.ini");
    }
  } else {
    throw InputError(dir, 0, "no such book folder");
  }
  book.dir = dir;
  book.scene = loadSceneFile(book.book_file);
  if (!book.scene.book) {
    throw InputError(book.book_file, 0, "a book folder needs a [book] scene, this is a [sheet]");
  }
  const BookPart& part = *book.scene.book;
  book.pages.resize(std::size_t(2 * part.leaves));
  if (!book.scene.pages) {
    book.warnings.push_back(book.book_file + ": no [pages] section; every page is blank");
    return book;
  }

  const PagesSpec& spec = *book.scene.pages;
  const double page_aspect = part.width_mm / part.height_mm;
  const PageImage* reference = nullptr;  // the first Ok image: every other one must match it
  for (int i = 0; i < spec.count; ++i) {
    PageImage& page = book.pages[std::size_t(i)];
    page.path = dir + "/" + formatPagePath(spec.pattern, spec.first + i);
    if (!fs::exists(page.path, ec)) {
      page.state = PageImage::State::Missing;
      page.warning = page.path + ": page image missing; showing a blank placeholder";
      book.warnings.push_back(page.warning);
      continue;
    }
    ImageInfo info;
    try {
      info = probeImage(page.path);
    } catch (const InputError& e) {
      page.state = PageImage::State::Unreadable;
      page.warning = std::string(e.what()) + "; showing a blank placeholder";
      book.warnings.push_back(page.warning);
      continue;
    }
    page.state = PageImage::State::Ok;
    page.width = info.width;
    page.height = info.height;
    page.channels = info.channels;
    if (reference == nullptr) {
      const double aspect = double(info.width) / info.height;
      if (std::abs(aspect / page_aspect - 1.0) > kAspectTolerance) {
        char ratio[2][16];
        std::snprintf(ratio[0], sizeof ratio[0], "%.3f", aspect);
        std::snprintf(ratio[1], sizeof ratio[1], "%.3f", page_aspect);
        throw InputError(page.path, 0,
                         "page image is " + sizeText(info.width, info.height) + " (aspect " +
                             ratio[0] + "), but the book's pages are " + ini::number(part.width_mm) +
                             " x " + ini::number(part.height_mm) + " mm (aspect " + ratio[1] +
                             "); they may differ by " + ini::number(kAspectTolerance * 100) + " %");
      }
      reference = &page;
      book.page_width_px = info.width;
      book.page_height_px = info.height;
    } else if (info.width != reference->width || info.height != reference->height) {
      throw InputError(page.path, 0,
                       "page image is " + sizeText(info.width, info.height) + ", but " +
                           reference->path + " is " + sizeText(reference->width, reference->height) +
                           "; every page image of a book has the same size");
    }
  }
  return book;
}

}  // namespace folio::book
