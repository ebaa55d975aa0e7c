#include "tools/typeset/font.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <cmath>
#include <stdexcept>

#include "core/error.h"

namespace folio::typeset {

FontLibrary::FontLibrary() {
  FT_Library lib = nullptr;
  if (FT_Init_FreeType(&lib) != 0) throw std::runtime_error("FreeType failed to initialise");
  lib_ = lib;
}

FontLibrary::~FontLibrary() { FT_Done_FreeType(static_cast<FT_Library>(lib_)); }

Font::Font(const FontLibrary& lib, const std::string& path, int pixel_size) : size_(pixel_size) {
  FT_Face face = nullptr;
  if (FT_New_Face(static_cast<FT_Library>(lib.handle()), path.c_str(), 0, &face) != 0) {
    throw InputError(path, 0, "cannot load font (is fonts-dejavu-core installed?)");
  }
  face_ = face;
  if (FT_Set_Pixel_Sizes(face, 0, FT_UInt(pixel_size)) != 0) {
    throw InputError(path, 0, "cannot set the font to " + std::to_string(pixel_size) + " px");
  }
  ascender_ = face->size->metrics.ascender / 64.0;
  descender_ = -face->size->metrics.descender / 64.0;
  kerns_ = FT_HAS_KERNING(face);
}

Font::~Font() { FT_Done_Face(static_cast<FT_Face>(face_)); }

const Font::Glyph& Font::glyph(char32_t c) const {
  auto it = cache_.find(c);
  if (it != cache_.end()) return it->second;
  FT_Face face = static_cast<FT_Face>(face_);
  Glyph g;
  g.index = FT_Get_Char_Index(face, FT_ULong(c));
  if (FT_Load_Glyph(face, g.index, FT_LOAD_RENDER) == 0) {
    const FT_GlyphSlot s = face->glyph;
    g.advance = s->advance.x / 64.0;
    g.left = s->bitmap_left;
    g.top = s->bitmap_top;
    g.w = int(s->bitmap.width);
    g.h = int(s->bitmap.rows);
    g.coverage.resize(std::size_t(g.w) * g.h);
    for (int y = 0; y < g.h; ++y) {
      for (int x = 0; x < g.w; ++x) {
        g.coverage[std::size_t(y) * g.w + x] = s->bitmap.buffer[y * s->bitmap.pitch + x];
      }
    }
  }
  return cache_.emplace(c, std::move(g)).first->second;
}

double Font::kerning(unsigned left, unsigned right) const {
  if (!kerns_ || left == 0 || right == 0) return 0;
  FT_Vector k{};
  FT_Get_Kerning(static_cast<FT_Face>(face_), left, right, FT_KERNING_DEFAULT, &k);
  return k.x / 64.0;
}

double Font::width(std::string_view utf8) const {
  double x = 0;
  unsigned prev = 0;
  for (char32_t c : decodeUtf8(utf8)) {
    const Glyph& g = glyph(c);
    x += kerning(prev, g.index) + g.advance;
    prev = g.index;
  }
  return x;
}

double Font::draw(Canvas& canvas, double x, double y, std::string_view utf8, double gray) const {
  const double start = x;
  unsigned prev = 0;
  for (char32_t c : decodeUtf8(utf8)) {
    const Glyph& g = glyph(c);
    x += kerning(prev, g.index);
    // Whole-pixel glyph placement: FreeType's hinting assumes it.
    const int ox = int(std::lround(x)) + g.left, oy = int(std::lround(y)) - g.top;
    for (int gy = 0; gy < g.h; ++gy) {
      for (int gx = 0; gx < g.w; ++gx) {
        const unsigned char a = g.coverage[std::size_t(gy) * g.w + gx];
        if (a) canvas.blend(ox + gx, oy + gy, gray, a / 255.0);
      }
    }
    x += g.advance;
    prev = g.index;
  }
  return x - start;
}

std::vector<char32_t> decodeUtf8(std::string_view s) {
  std::vector<char32_t> out;
  for (std::size_t i = 0; i < s.size();) {
    const unsigned char b = static_cast<unsigned char>(s[i]);
    const int n = b < 0x80 ? 0 : (b >> 5) == 0x6 ? 1 : (b >> 4) == 0xe ? 2 : (b >> 3) == 0x1e ? 3 : -1;
    if (n == 0) {
      out.push_back(b);
      ++i;
      continue;
    }
    if (n < 0 || i + std::size_t(n) >= s.size()) {
      out.push_back(0xfffd);
      ++i;
      continue;
    }
    char32_t c = char32_t(b & (0x3f >> n));
    bool ok = true;
    for (int k = 1; k <= n; ++k) {
      const unsigned char cb = static_cast<unsigned char>(s[i + std::size_t(k)]);
      if ((cb & 0xc0) != 0x80) ok = false;
      c = (c << 6) | (cb & 0x3f);
    }
    out.push_back(ok ? c : 0xfffd);
    i += std::size_t(n) + 1;
  }
  return out;
}

}  // namespace folio::typeset
