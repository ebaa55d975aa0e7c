// folio-typeset: typesets a small markup file onto page images with FreeType (the sample book's
// pages; scripts/make-sample-book.sh runs it). Host tool, not part of the reader.
//
//   folio-typeset --in MANUAL.txt --out DIR [--size WxH] [--pad-to N] [--fonts DIR]
//
// Writes DIR/001.png, 002.png, ... (8-bit gray, 16 levels) and prints the page count. Markup,
// one construct per line:
//   # Title            a chapter: starts on the next right-hand (odd) page
//   ## Title           a section
//   text ...           a paragraph runs to the next blank line; `code` in mono, *bold*
//   - text             a bullet item (continuation lines indented)
//   ␣␣␣␣code           a line of mono text, kept as it is
//   @figure NAME F caption...   a picture (figures.h) F times the text height tall, captioned
//   @center F text     one centred line, F times the body size (sans)
//   @space F           F lines of vertical space
//   @nonumber          no page number or running head on this page
//   @contents          the chapters and their pages
//   @page              a page break
//   # comment lines start with "#!" and are skipped
// --pad-to N appends ruled "Notes" pages up to N pages (an error if the text needs more).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/ini.h"
#include "image/image.h"
#include "tools/typeset/canvas.h"
#include "tools/typeset/figures.h"
#include "tools/typeset/font.h"

namespace folio::typeset {
namespace {

struct Block {
  enum Kind { Chapter, Section, Paragraph, Bullet, Code, Figure, Center, Space, NoNumber, Contents, PageBreak };
  Kind kind;
  std::string text;  // heading, paragraph, code line, caption, centred text
  std::string name;  // figure
  double factor = 0;  // figure height, centre size, space
  int line = 0;
};

std::vector<Block> parseMarkup(const std::string& text, const std::string& source) {
  std::vector<Block> blocks;
  ini::LineReader reader(text, source);
  std::string_view raw;
  Block* open = nullptr;  // the paragraph or bullet that continuation lines join
  auto number = [&](std::string_view word, int line) {
    double v = 0;
    if (!ini::parseDouble(word, v) || v < 0 || v > 40) {
      throw InputError(source, line, "expected a number in 0..40, got " + ini::quote(word));
    }
    return v;
  };
  auto split = [](std::string_view s) {  // first word, rest
    s = ini::trim(s);
    const std::size_t sp = s.find(' ');
    if (sp == std::string_view::npos) return std::pair{s, std::string_view{}};
    return std::pair{s.substr(0, sp), ini::trim(s.substr(sp + 1))};
  };
  while (reader.next(raw)) {
    const int ln = reader.lineNumber();
    const std::string_view line = raw;
    if (line.starts_with("#!")) continue;
    if (ini::trim(line).empty()) {
      open = nullptr;
      continue;
    }
    if (line.starts_with("    ")) {
      blocks.push_back({Block::Code, std::string(line.substr(4)), {}, 0, ln});
      open = nullptr;
      continue;
    }
    if (open && line.starts_with("  ") && open->kind == Block::Bullet) {
      open->text += " " + std::string(ini::trim(line));
      continue;
    }
    if (line.starts_with("## ")) {
      blocks.push_back({Block::Section, std::string(ini::trim(line.substr(3))), {}, 0, ln});
      open = nullptr;
    } else if (line.starts_with("# ")) {
      blocks.push_back({Block::Chapter, std::string(ini::trim(line.substr(2))), {}, 0, ln});
      open = nullptr;
    } else if (line.starts_with("- ")) {
      blocks.push_back({Block::Bullet, std::string(ini::trim(line.substr(2))), {}, 0, ln});
      open = &blocks.back();
    } else if (line.starts_with("@")) {
      auto [cmd, rest] = split(line);
      Block b{Block::PageBreak, {}, {}, 0, ln};
      if (cmd == "@figure") {
        auto [name, after] = split(rest);
        auto [f, caption] = split(after);
        b = {Block::Figure, std::string(caption), std::string(name), number(f, ln), ln};
        if (!isFigure(b.name)) {
          throw InputError(source, ln, "unknown figure " + ini::quote(name) +
                                           "; expected dog, dog:T (T in 0..1), elastica, turn, eink or book");
        }
      } else if (cmd == "@center") {
        auto [f, t] = split(rest);
        b = {Block::Center, std::string(t), {}, number(f, ln), ln};
      } else if (cmd == "@space") {
        b = {Block::Space, {}, {}, number(rest, ln), ln};
      } else if (cmd == "@nonumber") {
        b.kind = Block::NoNumber;
      } else if (cmd == "@contents") {
        b.kind = Block::Contents;
      } else if (cmd != "@page") {
        throw InputError(source, ln, "unknown command " + ini::quote(cmd) +
                                         "; expected @figure, @center, @space, @nonumber, @contents or @page");
      }
      blocks.push_back(b);
      open = nullptr;
    } else if (open) {
      open->text += " " + std::string(ini::trim(line));
    } else {
      blocks.push_back({Block::Paragraph, std::string(ini::trim(line)), {}, 0, ln});
      open = &blocks.back();
    }
  }
  return blocks;
}

struct Fonts {
  Fonts(const FontLibrary& lib, const std::string& dir, int body)
      : serif(lib, dir + "/DejaVuSerif.ttf", body),
        serif_bold(lib, dir + "/DejaVuSerif-Bold.ttf", body),
        mono(lib, dir + "/DejaVuSansMono.ttf", int(std::lround(body * 0.85))),
        small(lib, dir + "/DejaVuSerif.ttf", int(std::lround(body * 0.8))),
        small_bold(lib, dir + "/DejaVuSerif-Bold.ttf", int(std::lround(body * 0.8))),
        sans_small(lib, dir + "/DejaVuSans.ttf", int(std::lround(body * 0.75))),
        section(lib, dir + "/DejaVuSans-Bold.ttf", int(std::lround(body * 1.2))),
        chapter(lib, dir + "/DejaVuSans-Bold.ttf", int(std::lround(body * 2.0))),
        dir_(dir),
        lib_(lib) {}
  // A sans face at `factor` times the body size, for centred lines (cached per size).
  const Font& centered(double factor, int body) {
    const int px = int(std::lround(body * factor));
    for (auto& f : extra_) if (f->size() == px) return *f;
    extra_.push_back(std::make_unique<Font>(lib_, dir_ + "/DejaVuSans.ttf", px));
    return *extra_.back();
  }
  Font serif, serif_bold, mono, small, small_bold, sans_small, section, chapter;

 private:
  std::string dir_;
  const FontLibrary& lib_;
  std::vector<std::unique_ptr<Font>> extra_;
};

// A word as runs of one font each (`code` and *bold* switch fonts inside a paragraph).
struct Run {
  const Font* font;
  std::string text;
};
using Word = std::vector<Run>;

struct Chapter {
  std::string title;
  int page = 0;
};

struct Options {
  std::string in, out, fonts = "/usr/share/fonts/truetype/dejavu";
  int width = 1053, height = 1404, pad_to = 0;
};

class Typesetter {
 public:
  // draw = false measures only (pass 1, for the contents page's numbers).
  Typesetter(const Options& o, Fonts& fonts, bool draw, std::vector<Chapter> chapters, int leaves_hint)
      : o_(o), f_(fonts), draw_(draw), chapters_(std::move(chapters)), leaves_hint_(leaves_hint) {
    body_ = f_.serif.size();
    lead_ = body_ * 1.45;
    left_ = o.width * 0.095;
    right_ = o.width - left_;
    top_ = o.height * 0.085;
    bottom_ = o.height * 0.9;
  }

  // Lays out every block; returns the chapters with their pages. Pages written as they finish.
  std::vector<Chapter> run(const std::vector<Block>& blocks) {
    std::vector<Chapter> found;
    startPage();
    bool page_has_content = false;
    for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
      const Block& b = blocks[bi];
      switch (b.kind) {
        case Block::Chapter:
          if (page_has_content) {
            finishPage();
            if ((page_ + 1) % 2 == 0) {  // chapters open on a right-hand (odd) page
              startPage();
              blank_ = true;
              finishPage();
            }
            startPage();
          }
          opening_ = true;
          head_ = b.text;
          found.push_back({b.text, page_});
          y_ = top_ + o_.height * 0.12;
          text(f_.sans_small, left_, y_ + body_, "Chapter " + std::to_string(found.size()), 0.35);
          y_ += lead_ * 1.2;
          y_ += f_.chapter.size() * 1.2;
          text(f_.chapter, left_, y_, b.text, 0.05);
          y_ += lead_ * 1.6;
          break;
        case Block::Section:
          if (y_ + lead_ * 4 > bottom_) newPage();
          if (y_ > top_ + 1) y_ += lead_ * 0.7;
          y_ += f_.section.size() * 1.25;
          text(f_.section, left_, y_, b.text, 0.1);
          y_ += lead_ * 0.5;
          break;
        case Block::Paragraph:
          paragraph(b.text, left_, right_ - left_, false);
          y_ += lead_ * 0.45;
          break;
        case Block::Bullet:
          paragraph(b.text, left_ + body_ * 1.5, right_ - left_ - body_ * 1.5, true);
          y_ += lead_ * 0.2;
          break;
        case Block::Code: {
          const double lh = f_.mono.size() * 1.35;
          const bool first = bi == 0 || blocks[bi - 1].kind != Block::Code;
          const bool last = bi + 1 == blocks.size() || blocks[bi + 1].kind != Block::Code;
          if (first) {  // a run of code lines stays on one page
            std::size_t n = 0;
            while (bi + n < blocks.size() && blocks[bi + n].kind == Block::Code) ++n;
            if (y_ + lh * double(n) + lead_ * 0.2 > bottom_) newPage();
            y_ += lead_ * 0.2;
          }
          if (y_ + lh > bottom_) newPage();
          if (f_.mono.width(b.text) > right_ - left_ - body_) {
            throw InputError(o_.in, b.line, "code line too wide for the page");
          }
          if (draw_) canvas_->fillRect(left_, y_, right_, y_ + lh, 0.93);
          text(f_.mono, left_ + body_ * 0.5, y_ + f_.mono.size() * 1.05, b.text, 0.05);
          y_ += lh;
          if (last) y_ += lead_ * 0.5;
          break;
        }
        case Block::Figure: {
          const double h = b.factor * (bottom_ - top_);
          const double caption_h = lead_ * 2.5;
          if (y_ + h + caption_h > bottom_) newPage();
          y_ += lead_ * 0.3;
          if (draw_ && !drawFigure(*canvas_, b.name, {left_, y_, right_ - left_, h})) {
            throw InputError(o_.in, b.line, "unknown figure " + ini::quote(b.name));
          }
          y_ += h + lead_ * 0.3;
          ++figures_;
          if (draw_) std::cout << "figure " << figures_ << " (" << b.name << ") on page " << page_ << "\n";
          const Font* saved = base_;
          base_ = &f_.small;
          paragraph("*Figure " + std::to_string(figures_) + ".* " + b.text, left_, right_ - left_, false);
          base_ = saved;
          y_ += lead_ * 0.6;
          break;
        }
        case Block::Center: {
          const Font& font = f_.centered(b.factor, body_);
          y_ += font.size() * 1.3;
          text(font, (o_.width - font.width(b.text)) / 2, y_, b.text, 0.08);
          break;
        }
        case Block::Space:
          y_ += b.factor * lead_;
          break;
        case Block::NoNumber:
          nonumber_ = true;
          break;
        case Block::Contents:
          contents();
          break;
        case Block::PageBreak:
          newPage();
          break;
      }
      page_has_content = true;
    }
    finishPage();
    if (o_.pad_to > 0) {
      if (pages_written_ > o_.pad_to) {
        throw InputError(o_.in, 0, "the text needs " + std::to_string(pages_written_) +
                                       " pages, more than --pad-to " + std::to_string(o_.pad_to));
      }
      while (pages_written_ < o_.pad_to) {
        startPage();
        notesPage();
        finishPage();
      }
    }
    return found;
  }

  int pages() const { return pages_written_; }

 private:
  void startPage() {
    ++page_;
    y_ = top_;
    opening_ = nonumber_ = blank_ = false;
    if (draw_) canvas_.emplace(o_.width, o_.height);
  }
  void newPage() {
    finishPage();
    startPage();
  }

  // Page furniture, then the file.
  void finishPage() {
    if (draw_) {
      if (!blank_ && !nonumber_) {
        const std::string n = std::to_string(page_);
        text(f_.sans_small, (o_.width - f_.sans_small.width(n)) / 2, o_.height * 0.95, n, 0.2);
        if (!opening_ && !head_.empty()) {
          const std::string head = page_ % 2 ? head_ : std::string("folio");
          const double x = page_ % 2 ? right_ - f_.sans_small.width(head) : left_;
          text(f_.sans_small, x, o_.height * 0.055, head, 0.35);
          canvas_->fillRect(left_, o_.height * 0.064, right_, o_.height * 0.064 + 1.2, 0.6);
        }
      }
      // Right-hand pages carry a flip-book in the corner: leaf k shows the turn k / leaves.
      if (page_ % 2 == 1 && page_ > 1) {
        const double s = o_.width * 0.09;
        const double t = double((page_ - 1) / 2) / std::max(1, leaves_hint_ - 1);
        drawFlipCorner(*canvas_, {o_.width - s * 1.6, o_.height - s * 1.35, s, s}, std::min(t, 1.0));
      }
      char name[32];
      std::snprintf(name, sizeof name, "/%03d.png", page_);
      writePng(o_.out + name, canvas_->toImage());
    }
    pages_written_ = page_;
  }

  void notesPage() {
    y_ = top_ + f_.section.size() * 1.25;
    text(f_.section, left_, y_, "Notes", 0.1);
    for (double y = y_ + lead_ * 2; y < bottom_; y += lead_ * 1.3) {
      if (draw_) canvas_->fillRect(left_, y, right_, y + 1.2, 0.7);
    }
  }

  void contents() {
    y_ += f_.chapter.size() * 1.2;
    text(f_.chapter, left_, y_, "Contents", 0.05);
    y_ += lead_ * 1.5;
    for (std::size_t i = 0; i < chapters_.size(); ++i) {
      const Chapter& ch = chapters_[i];
      y_ += lead_ * 1.2;
      const std::string label = std::to_string(i + 1) + "   " + ch.title;
      text(f_.serif, left_, y_, label, 0.08);
      const std::string num = ch.page ? std::to_string(ch.page) : "00";
      const double nx = right_ - f_.serif.width(num);
      text(f_.serif, nx, y_, num, 0.08);
      // Leader dots between title and number.
      const double dot = f_.serif.width(" . ");
      // On a grid from the left margin, so the dots of all lines stand in columns.
      const double from = left_ + f_.serif.width(label) + dot;
      for (double x = left_ + std::ceil((from - left_) / dot) * dot; x + dot < nx; x += dot) {
        text(f_.serif, x, y_, " .", 0.5);
      }
    }
  }

  double text(const Font& font, double x, double baseline, const std::string& s, double gray) {
    return draw_ ? font.draw(*canvas_, x, baseline, s, gray) : font.width(s);
  }

  std::vector<Word> words(const std::string& s) const {
    std::vector<Word> out;
    bool mono = false, bold = false;
    std::istringstream in(s);
    std::string token;
    while (in >> token) {
      Word w;
      std::string cur;
      auto flush = [&] {
        if (!cur.empty()) {
          const Font* bold_font = base_ == &f_.small ? &f_.small_bold : &f_.serif_bold;
          w.push_back({mono ? &f_.mono : bold ? bold_font : base_, cur});
          cur.clear();
        }
      };
      for (char ch : token) {
        if (ch == '`') {
          flush();
          mono = !mono;
        } else if (ch == '*' && !mono) {
          flush();
          bold = !bold;
        } else {
          cur += ch;
        }
      }
      flush();
      if (!w.empty()) out.push_back(std::move(w));
    }
    return out;
  }

  static double width(const Word& w) {
    double x = 0;
    for (const Run& r : w) x += r.font->width(r.text);
    return x;
  }

  // Greedy line breaking, justified except for the last line.
  void paragraph(const std::string& s, double x0, double measure, bool bullet) {
    const std::vector<Word> ws = words(s);
    const Font& font = *base_;
    const double space = font.width(" ");
    const double lead = font.size() * 1.45;
    std::size_t i = 0;
    bool first = true;
    while (i < ws.size()) {
      std::size_t j = i;
      double used = 0;
      while (j < ws.size()) {
        const double w = width(ws[j]);
        if (j > i && used + space + w > measure) break;
        used += (j > i ? space : 0) + w;
        ++j;
      }
      if (y_ + lead > bottom_) newPage();
      const double baseline = y_ + font.size();
      if (bullet && first) text(font, x0 - body_ * 1.1, baseline, "•", 0.2);
      const bool last = j == ws.size();
      double gap = space;
      if (!last && j - i > 1) {
        double words_w = 0;
        for (std::size_t k = i; k < j; ++k) words_w += width(ws[k]);
        gap = (measure - words_w) / double(j - i - 1);
        if (gap > space * 3) gap = space;  // a very loose line is better left ragged
      }
      double x = x0;
      for (std::size_t k = i; k < j; ++k) {
        for (const Run& r : ws[k]) x += text(*r.font, x, baseline, r.text, 0.08);
        x += gap;
      }
      y_ += lead;
      i = j;
      first = false;
    }
  }

  const Options& o_;
  Fonts& f_;
  bool draw_;
  std::vector<Chapter> chapters_;
  int leaves_hint_;
  const Font* base_ = &f_.serif;
  std::optional<Canvas> canvas_;
  double body_, lead_, left_, right_, top_, bottom_, y_ = 0;
  int page_ = 0, pages_written_ = 0, figures_ = 0;
  bool opening_ = false, nonumber_ = false, blank_ = false;
  std::string head_;
};

[[noreturn]] void usage(const std::string& why) {
  throw InputError("folio-typeset", 0, why + "; usage: folio-typeset --in FILE --out DIR [--size WxH] [--pad-to N] [--fonts DIR]");
}

Options parseArgs(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) usage("missing value after " + a);
    const std::string v = argv[++i];
    long long n = 0;
    if (a == "--in") o.in = v;
    else if (a == "--out") o.out = v;
    else if (a == "--fonts") o.fonts = v;
    else if (a == "--pad-to") {
      if (!ini::parseInt(v, n) || n < 1 || n > 10000 || n % 2) usage("--pad-to needs an even page count 2..10000");
      o.pad_to = int(n);
    } else if (a == "--size") {
      const std::size_t x = v.find('x');
      long long w = 0, h = 0;
      if (x == std::string::npos || !ini::parseInt(v.substr(0, x), w) || !ini::parseInt(v.substr(x + 1), h) ||
          w < 200 || h < 200 || w > 8000 || h > 8000) {
        usage("--size needs WxH, 200..8000 each");
      }
      o.width = int(w), o.height = int(h);
    } else {
      usage("unknown option " + a);
    }
  }
  if (o.in.empty() || o.out.empty()) usage("--in and --out are required");
  return o;
}

int run(int argc, char** argv) {
  const Options o = parseArgs(argc, argv);
  const std::vector<Block> blocks = parseMarkup(ini::readTextFile(o.in), o.in);
  std::filesystem::create_directories(o.out);
  FontLibrary lib;
  Fonts fonts(lib, o.fonts, int(std::lround(o.height * 0.0195)));
  const int leaves = o.pad_to ? o.pad_to / 2 : 1;
  // Pass 1 finds each chapter's page for the contents; pass 2 draws with them.
  std::vector<Chapter> titles;
  for (const Block& b : blocks) {
    if (b.kind == Block::Chapter) titles.push_back({b.text, 0});
  }
  Typesetter measure(o, fonts, false, titles, leaves);
  std::vector<Chapter> chapters = measure.run(blocks);
  Typesetter draw(o, fonts, true, chapters, leaves);
  draw.run(blocks);
  std::cout << "folio-typeset: " << draw.pages() << " pages of " << o.width << "x" << o.height
            << " in " << o.out << "\n";
  return 0;
}

}  // namespace
}  // namespace folio::typeset

int main(int argc, char** argv) {
  try {
    return folio::typeset::run(argc, argv);
  } catch (const folio::InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "folio-typeset: " << e.what() << "\n";
    return 1;
  }
}
