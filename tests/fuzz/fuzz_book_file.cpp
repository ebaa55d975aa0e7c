// libFuzzer target: any bytes either parse to a scene within the documented ranges or throw
// folio::InputError naming the source; anything else (a crash, another exception) is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "book/book_file.h"
#include "core/error.h"

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const folio::book::SceneSpec s = folio::book::parseSceneText(text, "fuzz.ini");
    check(s.book.has_value() != s.sheet.has_value());
    if (s.book) {
      check(s.book->leaves >= 1 && s.book->leaves <= 5000);
      check(s.book->open_at_leaf >= 0 && s.book->open_at_leaf <= s.book->leaves);
      const double aspect = s.book->height_mm / s.book->width_mm;
      check(aspect >= 0.3 && aspect <= 3.0);
    }
    check(s.paper.thickness_um >= 20.0 && s.paper.thickness_um <= 5000.0);
    check(s.sim.dt >= 0.0005 && s.sim.dt <= 0.2);
    check(s.sim.midline_nodes >= 5 && s.sim.midline_nodes <= 63);
    if (s.pages) {
      check(s.book.has_value());
      check(s.pages->count >= 1 && s.pages->count <= 2 * s.book->leaves);
      check(s.pages->fill_blank || s.pages->count == 2 * s.book->leaves);
      // Every accepted pattern formats to a relative name without '%' conversions left.
      const std::string name = folio::book::formatPagePath(s.pages->pattern, s.pages->first);
      check(!name.empty() && name.front() != '/');
    }
  } catch (const folio::InputError& e) {
    check(std::string_view(e.what()).starts_with("fuzz.ini:"));
  }
  return 0;
}
