#pragma once
// One FreeType face at one pixel size: measuring and drawing UTF-8 text onto a Canvas.
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "tools/typeset/canvas.h"

namespace folio::typeset {

// Owns the FreeType library handle shared by every Font.
class FontLibrary {
 public:
  FontLibrary();
  ~FontLibrary();
  FontLibrary(const FontLibrary&) = delete;
  FontLibrary& operator=(const FontLibrary&) = delete;
  void* handle() const { return lib_; }

 private:
  void* lib_ = nullptr;  // FT_Library, kept opaque so FreeType headers stay in font.cpp
};

class Font {
 public:
  // Throws InputError(path) when the face cannot be loaded.
  Font(const FontLibrary& lib, const std::string& path, int pixel_size);
  ~Font();
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;

  int size() const { return size_; }
  double ascender() const { return ascender_; }   // px above the baseline
  double descender() const { return descender_; } // px below it (positive)
  double width(std::string_view utf8) const;      // advance, with kerning
  // Draws with the baseline's left end at (x, y); returns the advance.
  double draw(Canvas& c, double x, double y, std::string_view utf8, double gray = 0.08) const;

 private:
  struct Glyph {
    unsigned index = 0;
    double advance = 0;
    int left = 0, top = 0, w = 0, h = 0;
    std::vector<unsigned char> coverage;
  };
  const Glyph& glyph(char32_t c) const;
  double kerning(unsigned left, unsigned right) const;

  void* face_ = nullptr;  // FT_Face
  int size_;
  double ascender_ = 0, descender_ = 0;
  bool kerns_ = false;
  mutable std::map<char32_t, Glyph> cache_;
};

// Code points of a UTF-8 string; malformed bytes become U+FFFD.
std::vector<char32_t> decodeUtf8(std::string_view s);

}  // namespace folio::typeset
