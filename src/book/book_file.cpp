// Book files: an INI document (core/ini.h) turned into a validated SceneSpec.
#include "book/book_file.h"

#include <algorithm>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/ini.h"

namespace folio::book {
namespace {

using ini::Document;
using ini::Entry;

constexpr std::string_view kSections[] = {"book", "sheet",   "paper", "cover",
                                          "binding", "sim", "weights", "pages"};
constexpr std::string_view kPapers[] = {"copy", "book", "art", "seed"};
constexpr std::string_view kCoverTypes[] = {"none", "soft", "hard"};
constexpr std::string_view kPrecisions[] = {"float", "double"};
constexpr std::string_view kContacts[] = {"auto", "project", "step"};
constexpr std::string_view kClamps[] = {"none", "x0"};
constexpr std::string_view kFills[] = {"error", "blank"};
constexpr std::string_view kDirections[] = {"ltr", "rtl"};

// Allowed ranges, inclusive (documented in book_file.h).
struct Range {
  double lo, hi;
};
constexpr int kMaxLeaves = 5000;
constexpr Range kPageMm{20.0, 1000.0};
constexpr Range kAspect{0.3, 3.0};  // page height / width, books only: a test strip may be narrow
constexpr Range kGrammage{20.0, 2000.0};
constexpr Range kStiffness{0.001, 100000.0};  // mN*m
constexpr Range kThicknessUm{20.0, 5000.0};
constexpr Range kOpacity{0.3, 1.0};  // tracing paper ~0.3 .. board 1
constexpr Range kCoverMm{0.05, 10.0};
constexpr Range kGlue{0.0, 1000.0};
constexpr Range kDt{0.0005, 0.2};
constexpr Range kClampAngleDeg{-89.0, 89.0};
constexpr Range kWeight{0.0, 1e7};
constexpr int kMaxPageImages = 10000;
constexpr int kMaxFirstPage = 1000000;

// One key a section accepts, and what it sets.
using Setter = std::function<void(const Entry&)>;
struct Key {
  std::string_view name;
  Setter set;
};

struct SectionKeys {
  std::string_view section;
  std::vector<Key> keys;
};

const Entry* find(const Document& doc, std::string_view section, std::string_view key) {
  for (const Entry& e : doc.entries) {
    if (e.section == section && e.key == key) return &e;
  }
  return nullptr;
}

std::string gridNames() {
  std::string out;
  for (const auto& g : kBuiltInGrids) {
    if (!out.empty()) out += ", ";
    out += std::to_string(g[0]) + "x" + std::to_string(g[1]);
  }
  return out;
}

// "11x8": quads along width x height, one of the grids folio is built with.
void setGrid(const Document& doc, const Entry& e, SimSpec& sim) {
  const std::string_view v = e.value;
  const std::size_t x = v.find('x');
  long long gx = 0, gy = 0;
  if (x != std::string_view::npos && ini::parseInt(v.substr(0, x), gx) &&
      ini::parseInt(v.substr(x + 1), gy)) {
    for (const auto& g : kBuiltInGrids) {
      if (g[0] == gx && g[1] == gy) {
        sim.grid_x = g[0];
        sim.grid_y = g[1];
        return;
      }
    }
  }
  ini::fail(doc, e, "expected one of the built-in grids " + gridNames() + ", got " + ini::quote(v));
}

// A [pages] pattern: a relative path inside the folder with exactly one %d / %0Nd. Returns
// what is wrong with it, or an empty string.
std::string patternProblem(std::string_view p) {
  if (p.front() == '/') return "must be relative to the book folder";
  int conversions = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p[i] != '%') continue;
    if (i + 1 < p.size() && p[i + 1] == '%') {
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    if (j < p.size() && p[j] == '0') ++j;
    if (j < p.size() && p[j] >= '1' && p[j] <= '9') ++j;
    if (j >= p.size() || p[j] != 'd') return "only %d, %0Nd (N 1..9) and %% may follow a '%'";
    ++conversions;
    i = j;
  }
  if (conversions != 1) return "needs exactly one %d (the page image's number)";
  std::size_t start = 0;
  while (start <= p.size()) {
    const std::size_t end = std::min(p.find('/', start), p.size());
    if (p.substr(start, end - start) == "..") return "may not leave the book folder ('..')";
    start = end + 1;
  }
  return {};
}

class SceneReader {
 public:
  explicit SceneReader(const Document& doc) : doc_(doc) { spec_.source = doc.source; }

  SceneSpec read() {
    checkSections();
    applyPresets();
    applyEntries();
    if (spec_.book) finishBook();
    checkCover();
    return spec_;
  }

 private:
  // Known sections only, and exactly one of [book] / [sheet].
  void checkSections() {
    for (const ini::Section& s : doc_.sections) {
      if (!isOneOf(s.name, kSections)) {
        throw InputError(
            doc_.source, s.line,
            "unknown section [" + s.name + "]; expected one of " + ini::joinNames(kSections));
      }
      if (s.name == "book" || s.name == "sheet") {
        if (!main_.empty()) {
          throw InputError(doc_.source, s.line,
                           "both [book] and [sheet]; a scene has exactly one of them");
        }
        main_ = s.name;
      }
    }
    if (main_.empty()) {
      throw InputError(doc_.source, 0, "no [book] or [sheet] section; a scene needs one");
    }
    if (main_ == "book") {
      spec_.book.emplace();
      for (const ini::Section& s : doc_.sections) {
        if (s.name == "pages") spec_.pages.emplace();
      }
    } else {
      spec_.sheet.emplace();
    }
    for (const ini::Section& s : doc_.sections) {
      if (main_ == "sheet" && (s.name == "cover" || s.name == "binding" || s.name == "pages")) {
        throw InputError(doc_.source, s.line, "[" + s.name + "] does not apply to a [sheet] scene");
      }
    }
  }

  // The paper preset and the cover type come first, so the other keys override their values
  // wherever they stand in the file.
  void applyPresets() {
    const Entry* paper = find(doc_, main_, "paper");
    const std::size_t p = paper ? ini::toChoice(doc_, *paper, kPapers) : 0;
    paperPreset(kPapers[p], spec_.paper);
    if (const Entry* type = find(doc_, "cover", "type")) {
      spec_.cover = coverDefaults(static_cast<CoverType>(ini::toChoice(doc_, *type, kCoverTypes)));
    }
  }

  void applyEntries() {
    const std::vector<SectionKeys> tables = keyTables();
    for (const Entry& e : doc_.entries) {
      const SectionKeys* table = &tables.front();  // checkSections let only known ones through
      for (const SectionKeys& t : tables) {
        if (t.section == e.section) table = &t;
      }
      const Key* key = nullptr;
      for (const Key& k : table->keys) {
        if (k.name == e.key) key = &k;
      }
      if (key == nullptr) {
        std::vector<std::string_view> names;
        for (const Key& k : table->keys) names.push_back(k.name);
        throw InputError(doc_.source, e.line,
                         "unknown key " + ini::quote(e.key) + " in [" + e.section +
                             "]; expected one of " + ini::joinNames(names));
      }
      key->set(e);
    }
  }

  // Setters for the key tables: each parses and range-checks one value, then stores it.
  Setter number(double& out, Range r) {
    return [this, &out, r](const Entry& e) { out = ini::toDouble(doc_, e, r.lo, r.hi); };
  }
  Setter integer(int& out, int lo, int hi) {
    return [this, &out, lo, hi](const Entry& e) { out = ini::toInt(doc_, e, lo, hi); };
  }
  Setter flag(bool& out) {
    return [this, &out](const Entry& e) { out = ini::toBool(doc_, e); };
  }
  template <class Enum>
  Setter choice(Enum& out, std::span<const std::string_view> names) {
    return [this, &out, names](const Entry& e) {
      out = static_cast<Enum>(ini::toChoice(doc_, e, names));
    };
  }
  Setter weight(double SeedWeights::*w, std::optional<double> WeightOverrides::*o) {
    return [this, w, o](const Entry& e) {
      const double v = ini::toDouble(doc_, e, kWeight.lo, kWeight.hi);
      spec_.seed_weights.*w = v;
      spec_.overrides.*o = v;
    };
  }

  std::vector<SectionKeys> keyTables() {
    const Setter skip = [](const Entry&) {};  // read before the others, or checked after them
    SimSpec& sim = spec_.sim;
    PaperSpec& paper = spec_.paper;
    CoverSpec& cover = spec_.cover;
    std::vector<SectionKeys> t;
    if (spec_.book) {
      BookPart& b = *spec_.book;
      t.push_back({"book",
                   {{"leaves", integer(b.leaves, 1, kMaxLeaves)},
                    {"width_mm", number(b.width_mm, kPageMm)},
                    {"height_mm", number(b.height_mm, kPageMm)},
                    {"open_at_leaf", skip},  // 0..leaves, see finishBook
                    {"paper", skip},
                    {"direction", choice(b.direction, kDirections)}}});
    } else {
      SheetPart& s = *spec_.sheet;
      t.push_back({"sheet",
                   {{"width_mm", number(s.width_mm, kPageMm)},
                    {"height_mm", number(s.height_mm, kPageMm)},
                    {"clamp", choice(s.clamp, kClamps)},
                    {"clamp_angle_deg", number(s.clamp_angle_deg, kClampAngleDeg)},
                    {"paper", skip}}});
    }
    t.push_back({"paper",
                 {{"grammage_gsm", number(paper.grammage_gsm, kGrammage)},
                  {"bending_stiffness_mNm", number(paper.bending_stiffness_mNm, kStiffness)},
                  {"thickness_um", number(paper.thickness_um, kThicknessUm)},
                  {"opacity", number(paper.opacity, kOpacity)}}});
    t.push_back({"cover",
                 {{"type", skip},
                  {"thickness_mm", number(cover.thickness_mm, kCoverMm)},
                  {"grammage_gsm", number(cover.grammage_gsm, kGrammage)},
                  {"bending_stiffness_mNm", number(cover.bending_stiffness_mNm, kStiffness)}}});
    t.push_back({"binding", {{"glue", number(spec_.glue, kGlue)}}});
    t.push_back({"sim",
                 {{"grid", [this, &sim](const Entry& e) { setGrid(doc_, e, sim); }},
                  {"midline_nodes", integer(sim.midline_nodes, 5, 63)},
                  {"dt", number(sim.dt, kDt)},
                  {"newton_iterations", integer(sim.newton_iterations, 1, 50)},
                  {"precision", choice(sim.precision, kPrecisions)},
                  {"constraint_hessian", flag(sim.constraint_hessian)},
                  {"contact", choice(sim.contact, kContacts)}}});
    if (spec_.pages) {
      PagesSpec& pg = *spec_.pages;
      t.push_back({"pages",
                   {{"pattern",
                     [this, &pg](const Entry& e) {
                       const std::string problem = patternProblem(e.value);
                       if (!problem.empty()) ini::fail(doc_, e, problem + ", got " + ini::quote(e.value));
                       pg.pattern = e.value;
                     }},
                    {"first", integer(pg.first, 0, kMaxFirstPage)},
                    {"count", integer(pg.count, 1, kMaxPageImages)},
                    {"fill", [this, &pg](const Entry& e) {
                       pg.fill_blank = ini::toChoice(doc_, e, kFills) == 1;
                     }}}});
    }
    t.push_back({"weights",
                 {{"bend3d", weight(&SeedWeights::bend3d, &WeightOverrides::bend3d)},
                  {"bend2d", weight(&SeedWeights::bend2d, &WeightOverrides::bend2d)},
                  {"glue", weight(&SeedWeights::glue, &WeightOverrides::glue)},
                  {"iso3d", weight(&SeedWeights::iso3d, &WeightOverrides::iso3d)},
                  {"pos", weight(&SeedWeights::pos, &WeightOverrides::pos)}}});
    return t;
  }

  // Checks that involve two keys: open_at_leaf against leaves, and the page aspect.
  void finishBook() {
    BookPart& b = *spec_.book;
    if (const Entry* open = find(doc_, "book", "open_at_leaf")) {
      long long v = -1;
      if (!ini::parseInt(open->value, v) || v < 0 || v > b.leaves) {
        ini::fail(doc_, *open,
                  "expected an integer in 0..leaves (0.." + std::to_string(b.leaves) + "), got " +
                      ini::quote(open->value));
      }
      b.open_at_leaf = static_cast<int>(v);
    } else {
      b.open_at_leaf = b.leaves / 2;  // open in the middle
    }

    if (spec_.pages) checkPageCount();

    const double aspect = b.height_mm / b.width_mm;
    if (aspect < kAspect.lo || aspect > kAspect.hi) {
      // Blame the later of the two keys: the one that made the pair wrong.
      const Entry* w = find(doc_, "book", "width_mm");
      const Entry* h = find(doc_, "book", "height_mm");
      const int line = std::max(w ? w->line : 0, h ? h->line : 0);
      throw InputError(doc_.source, line,
                       "page aspect height_mm/width_mm = " + ini::number(b.height_mm) + "/" +
                           ini::number(b.width_mm) + " = " + ini::number(aspect) + " is outside " +
                           ini::number(kAspect.lo) + ".." + ini::number(kAspect.hi));
    }
  }

  // Images against pages: 2 * leaves pages, each showing one image or (fill = blank) none.
  void checkPageCount() {
    const int pages = 2 * spec_.book->leaves;
    PagesSpec& pg = *spec_.pages;
    const Entry* count = find(doc_, "pages", "count");
    if (!count) {
      pg.count = pages;
      return;
    }
    const std::string have = "count = " + std::to_string(pg.count) + " page images, but " +
                             std::to_string(spec_.book->leaves) + " leaves have " +
                             std::to_string(pages) + " pages";
    if (pg.count > pages) {
      throw InputError(doc_.source, count->line,
                       have + "; raise leaves to " + std::to_string((pg.count + 1) / 2) +
                           " or lower count");
    }
    if (pg.count < pages && !pg.fill_blank) {
      throw InputError(doc_.source, count->line,
                       have + "; set leaves = " + std::to_string((pg.count + 1) / 2) +
                           ", or fill = blank in [pages] to leave pages " +
                           std::to_string(pg.count + 1) + ".." + std::to_string(pages) + " blank");
    }
  }

  // Cover values describe a real cover, so they need type = soft or hard.
  void checkCover() {
    if (spec_.cover.type != CoverType::None) return;
    for (const Entry& e : doc_.entries) {
      if (e.section == "cover" && e.key != "type") {
        ini::fail(doc_, e, "needs a cover: set type = soft or hard in [cover]");
      }
    }
  }

  static bool isOneOf(std::string_view name, std::span<const std::string_view> names) {
    for (std::string_view n : names) {
      if (n == name) return true;
    }
    return false;
  }

  const Document& doc_;
  SceneSpec spec_;
  std::string main_;  // "book" or "sheet"
};

}  // namespace

SceneSpec parseSceneText(std::string_view text, const std::string& source_name) {
  const Document doc = ini::parse(text, source_name);
  return SceneReader(doc).read();
}

std::string formatPagePath(const std::string& pattern, int n) {
  std::string out;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') {
      out += pattern[i];
      continue;
    }
    if (pattern[i + 1] == '%') {
      out += '%';
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    const bool zero = pattern[j] == '0';
    if (zero) ++j;
    int width = 0;
    if (pattern[j] >= '1' && pattern[j] <= '9') width = pattern[j++] - '0';
    std::string digits = std::to_string(n);
    if (int(digits.size()) < width) digits.insert(0, std::size_t(width) - digits.size(), zero ? '0' : ' ');
    out += digits;
    i = j;  // the 'd'
  }
  return out;
}

SceneSpec loadSceneFile(const std::string& path) {
  return parseSceneText(ini::readTextFile(path), path);
}

}  // namespace folio::book
