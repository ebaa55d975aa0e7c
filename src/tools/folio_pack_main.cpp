// folio-pack: turns a PDF (rendered by poppler's pdftoppm) or a folder of images into a book
// folder (book_folder.h) whose pages fit the target display.
//
//   folio-pack (--pdf FILE | --images DIR) --display WxH --out DIR
//              [--dpi N] [--height-mm MM] [--paper copy|book|art|seed] [--cover none|soft|hard]
//              [--gray] [--rtl] [--jobs N] [--quiet]
//
// Pages are rendered at the size the reader shows them at rest, so it never magnifies them: the
// page's size on screen through the camera folio uses by default on that display (the page view
// on a portrait screen, the spread on a landscape one; view::pageOnScreen), or the size of the
// renderer's page textures for it if larger (view::texturePageOnScreen), whichever side needs
// more, at the first page's aspect; the line "pages rendered at ..." says what was chosen and why.
// Pages are written gray (one channel) with --gray, or when they have no colour (colourless());
// the summary line counts them.
// Pages of another shape are fitted inside it on white. The page size in millimetres is the
// PDF's own, or for images --height-mm (default 210) at the first image's aspect. Images are
// taken in natural name order (page2 before page10). An odd page count leaves the last verso
// blank ([pages] fill = blank). --rtl marks a right-to-left book ([book] direction = rtl); the
// pages stay in the source's order, page 1 the first recto.
//
// Everything is written to DIR.partial-PID next to DIR and renamed to DIR at the end, after
// the finished folder has been loaded back with loadBookFolder; on any error the partial
// folder is removed. Pages are rendered and written by --jobs threads (default: one per core),
// each running its own pdftoppm on a run of at most 4 pages (uncompressed PPM/PGM, deleted as
// each page is written) and holding one page image at a time; the progress lines are the same
// as with one, and the last line says how long the pack took. Bad input (a PDF poppler cannot
// read, an empty folder, an image that does not decode, an existing DIR) is one line on stderr
// naming it, exit status 2; a missing pdftoppm or pdfinfo names the tool.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "book/book_file.h"
#include "book/book_folder.h"
#include "core/error.h"
#include "core/ini.h"
#include "image/image.h"
#include "image/pnm.h"
#include "tools/pack/child_process.h"
#include "tools/pack/work_pool.h"
#include "view/page_pixels.h"

namespace folio::pack {
namespace {

namespace fs = std::filesystem;

// Ctrl-C or SIGTERM: stop at the next page (or stop pdftoppm), so the partial folder is removed.
volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void onStopSignal(int) { g_interrupted = 1; }
void stopIfInterrupted() {
  if (g_interrupted) throw std::runtime_error("interrupted; no book folder written");
}

struct Options {
  std::string pdf, images, out;
  int display_w = 0, display_h = 0;
  int dpi = 0;             // 0: chosen from the PDF's page size and the display
  double height_mm = 0;    // 0: the PDF's own size, or 210 mm for images
  std::string paper = "book", cover = "soft";
  bool gray = false, quiet = false, rtl = false;
  int jobs = 0;            // 0: one per core
};

constexpr const char* kUsage =
    "usage: folio-pack (--pdf FILE | --images DIR) --display WxH --out DIR [--dpi N] "
    "[--height-mm MM] [--paper copy|book|art|seed] [--cover none|soft|hard] [--gray] [--rtl] [--jobs N] [--quiet]";

[[noreturn]] void usage(const std::string& why) {
  throw InputError("folio-pack", 0, why + "; " + kUsage);
}

Options parseArgs(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--gray") { o.gray = true; continue; }
    if (a == "--quiet") { o.quiet = true; continue; }
    if (a == "--rtl") { o.rtl = true; continue; }
    if (a == "--help" || a == "-h") { std::cout << kUsage << "\n"; std::exit(0); }
    if (i + 1 >= argc) usage("missing value after " + a);
    const std::string v = argv[++i];
    long long n = 0;
    double d = 0;
    if (a == "--pdf") o.pdf = v;
    else if (a == "--images") o.images = v;
    else if (a == "--out") o.out = v;
    else if (a == "--display") {
      const std::size_t x = v.find('x');
      long long w = 0, h = 0;
      if (x == std::string::npos || !ini::parseInt(v.substr(0, x), w) ||
          !ini::parseInt(v.substr(x + 1), h) || w < 64 || h < 64 || w > 16384 || h > 16384) {
        usage("--display needs WxH in pixels, 64..16384 each, got '" + v + "'");
      }
      o.display_w = int(w), o.display_h = int(h);
    } else if (a == "--dpi") {
      if (!ini::parseInt(v, n) || n < 20 || n > 1200) usage("--dpi needs 20..1200, got '" + v + "'");
      o.dpi = int(n);
    } else if (a == "--jobs") {
      if (!ini::parseInt(v, n) || n < 1 || n > 64) usage("--jobs needs 1..64, got '" + v + "'");
      o.jobs = int(n);
    } else if (a == "--height-mm") {
      if (!ini::parseDouble(v, d) || d < 20 || d > 1000) usage("--height-mm needs 20..1000, got '" + v + "'");
      o.height_mm = d;
    } else if (a == "--paper") {
      if (v != "copy" && v != "book" && v != "art" && v != "seed") usage("--paper needs copy, book, art or seed");
      o.paper = v;
    } else if (a == "--cover") {
      if (v != "none" && v != "soft" && v != "hard") usage("--cover needs none, soft or hard");
      o.cover = v;
    } else {
      usage("unknown option " + a);
    }
  }
  if (o.pdf.empty() == o.images.empty()) usage("give one of --pdf or --images");
  if (o.display_w == 0) usage("--display WxH is required");
  if (o.out.empty()) usage("--out DIR is required");
  while (o.out.size() > 1 && o.out.back() == '/') o.out.pop_back();
  return o;
}

// Progress on stdout: one line per step when it is not a terminal (logs), else rewritten in place.
// Threads count steps through step(), which prints the running count, never a page number, so
// the lines do not depend on which thread finished first.
class Progress {
 public:
  explicit Progress(bool quiet) : quiet_(quiet), tty_(isatty(STDOUT_FILENO)) {}
  // One more step of `what` done.
  void step(const std::string& what, int total) {
    const std::lock_guard<std::mutex> lock(m_);
    if (what != what_) what_ = what, last_ = 0;
    report(++last_, total);
  }

 private:
  void report(int done, int total) {
    if (quiet_) return;
    // In a log, every page of a short book and every tenth of a long one.
    if (!tty_ && done != total && total > 20 && done % std::max(1, total / 10) != 0) return;
    std::cout << (tty_ ? "\r" : "") << "folio-pack: " << what_ << " " << done << "/" << total
              << (tty_ && done != total ? "" : "\n") << std::flush;
  }
  bool quiet_, tty_;
  std::mutex m_;
  std::string what_;
  int last_ = 0;
};

// Removes the partial output folder unless the work got to the end.
class PartialFolder {
 public:
  explicit PartialFolder(std::string path) : path_(std::move(path)) {}
  ~PartialFolder() {
    if (!done_) {
      std::error_code ec;
      fs::remove_all(path_, ec);
    }
  }
  PartialFolder(const PartialFolder&) = delete;
  PartialFolder& operator=(const PartialFolder&) = delete;
  const std::string& path() const { return path_; }
  void keep() { done_ = true; }

 private:
  std::string path_;
  bool done_ = false;
};

// Natural order: digit runs compare as numbers, so page2 < page10.
bool naturalLess(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      std::string na = a.substr(i, ie - i), nb = b.substr(j, je - j);
      na.erase(0, std::min(na.find_first_not_of('0'), na.size()));
      nb.erase(0, std::min(nb.find_first_not_of('0'), nb.size()));
      if (na.size() != nb.size()) return na.size() < nb.size();
      if (na != nb) return na < nb;
      i = ie, j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i, ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

std::vector<std::string> imageFiles(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir, 0, "no such folder of images");
  std::vector<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if ((ext == ".png" || ext == ".jpg" || ext == ".jpeg") && e.is_regular_file(ec)) {
      names.push_back(e.path().filename().string());
    }
  }
  if (ec) throw InputError(dir, 0, "cannot list the folder: " + ec.message());
  if (names.empty()) throw InputError(dir, 0, "no PNG or JPEG images in the folder");
  std::sort(names.begin(), names.end(), naturalLess);
  for (std::string& n : names) n = dir + "/" + n;
  return names;
}

struct PdfInfo {
  int pages = 0;
  double width_pt = 0, height_pt = 0;  // first page
};

[[noreturn]] void popplerFailed(const std::string& pdf, const std::string& tool, const ChildResult& r) {
  if (!r.started) throw InputError(tool, 0, "cannot run it; install poppler-utils");
  const std::string why = mainErrorLine(r.err);
  throw InputError(pdf, 0, "poppler cannot read this PDF (" + tool + " exit " +
                               std::to_string(r.exit_code) + (why.empty() ? "" : ": " + why) + ")");
}

PdfInfo pdfInfo(const std::string& pdf, const std::string& scratch) {
  const ChildResult r = runChild({"pdfinfo", pdf}, scratch);
  if (!r.started || r.exit_code != 0) popplerFailed(pdf, "pdfinfo", r);
  PdfInfo info;
  std::istringstream in(r.out);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("Pages:", 0) == 0) {
      info.pages = std::atoi(line.c_str() + 6);
    } else if (line.rfind("Page size:", 0) == 0) {
      std::sscanf(line.c_str() + 10, "%lf x %lf", &info.width_pt, &info.height_pt);
    }
  }
  if (info.pages <= 0) throw InputError(pdf, 0, "the PDF has no pages");
  return info;
}

// pdftoppm for one run of pages: its settings, and where each worker keeps its files.
struct PdfRenderer {
  std::string pdf;
  int dpi = 0;
  bool gray = false;
  std::string raw_dir, scratch_dir;  // per worker: raw_dir/wK for pages, scratch_dir/wK for pdftoppm's output

  // Renders pages first..last (1-based) as PPM, or PGM when gray: uncompressed, as a PNG costs
  // pdftoppm ten times the rendering only to be decoded at once. Returns the files in page
  // order, in the worker's own folder; keep_going() false stops pdftoppm (returns no files).
  std::vector<std::string> render(int first, int last, int worker, const std::function<bool()>& keep_going) const {
    const std::string dir = raw_dir + "/w" + std::to_string(worker);
    const std::string scratch = scratch_dir + "/w" + std::to_string(worker);
    fs::create_directories(dir);
    fs::create_directories(scratch);
    std::vector<std::string> argv = {"pdftoppm", "-r", std::to_string(dpi), "-f", std::to_string(first),
                                     "-l", std::to_string(last)};
    if (gray) argv.push_back("-gray");
    argv.push_back(pdf);
    argv.push_back(dir + "/p");
    const ChildResult r = runChild(argv, scratch, keep_going);
    if (r.stopped) return {};
    if (!r.started || r.exit_code != 0) popplerFailed(pdf, "pdftoppm", r);
    std::vector<std::string> files;
    for (const fs::directory_entry& e : fs::directory_iterator(dir)) files.push_back(e.path().string());
    std::sort(files.begin(), files.end(), naturalLess);
    const int want = last - first + 1;
    if (int(files.size()) != want) {
      const std::string why = mainErrorLine(r.err);
      throw InputError(pdf, 0, "pdftoppm rendered " + std::to_string(files.size()) + " of the " + std::to_string(want) +
                                   " pages " + std::to_string(first) + ".." + std::to_string(last) + (why.empty() ? "" : ": " + why));
    }
    return files;
  }
};

// No pixel's channels differ by more than 2 of 255 (alpha aside): a page without colour, as a
// PDF's text pages render. Such pages are written gray: a third of the file, and a book of only
// gray pages gets one-channel textures in folio (a third of the texture memory and uploads).
bool colourless(const Image& in) {
  if (in.channels < 3) return true;
  for (std::size_t p = 0, n = std::size_t(in.width) * in.height; p < n; ++p) {
    const std::uint8_t* s = &in.pixels[p * in.channels];
    if (std::max({s[0], s[1], s[2]}) - std::min({s[0], s[1], s[2]}) > 2) return false;
  }
  return true;
}

// Flattens alpha onto white and drops colour where asked for (--gray) or there is none: page
// images are opaque paper.
Image paperColours(Image in, bool gray) {
  const int out_c = (gray || colourless(in)) ? 1 : 3;
  if (in.channels == out_c) return in;  // moved, not copied
  Image out{in.width, in.height, out_c, std::vector<std::uint8_t>(std::size_t(in.width) * in.height * out_c)};
  for (std::size_t p = 0; p < std::size_t(in.width) * in.height; ++p) {
    const std::uint8_t* s = &in.pixels[p * in.channels];
    double rgb[3] = {double(s[0]), double(s[in.channels >= 3 ? 1 : 0]), double(s[in.channels >= 3 ? 2 : 0])};
    if (in.channels == 4) {
      for (double& v : rgb) v = v * s[3] / 255.0 + 255.0 * (1.0 - s[3] / 255.0);
    }
    if (out_c == 1) {
      out.pixels[p] = std::uint8_t(std::lround(0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2]));
    } else {
      for (int c = 0; c < 3; ++c) out.pixels[p * 3 + c] = std::uint8_t(std::lround(rgb[c]));
    }
  }
  return out;
}

// Scales to fit w x h keeping the aspect, centred on white.
Image fitPage(const Image& in, int w, int h) {
  const double scale = std::min(double(w) / in.width, double(h) / in.height);
  const int sw = std::clamp(int(std::lround(in.width * scale)), 1, w);
  const int sh = std::clamp(int(std::lround(in.height * scale)), 1, h);
  const Image scaled = resized(in, sw, sh);
  if (sw == w && sh == h) return scaled;
  Image page{w, h, in.channels, std::vector<std::uint8_t>(std::size_t(w) * h * in.channels, 255)};
  const int ox = (w - sw) / 2, oy = (h - sh) / 2;
  for (int y = 0; y < sh; ++y) {
    std::copy_n(&scaled.pixels[std::size_t(y) * sw * in.channels], std::size_t(sw) * in.channels,
                &page.pixels[(std::size_t(y + oy) * w + ox) * in.channels]);
  }
  return page;
}

std::string fixed(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

// The page images' size for a display and a page aspect (width / height): at least the page on
// screen at rest through the reader's default camera and at least the page textures, so that
// neither the decoder nor the screen enlarges it.
struct PageChoice {
  int width = 0, height = 0;
  view::CameraView camera = view::CameraView::Spread;
  view::PagePixels on_screen, texture;
};

PageChoice choosePageSize(int display_w, int display_h, double aspect) {
  PageChoice c;
  c.camera = view::defaultView(float(display_w) / float(display_h));
  // Metres only for the camera fits (which scale with the book): an A-series height.
  const float h = 0.210f, hw = float(h * aspect);
  c.on_screen = view::pageOnScreen(c.camera, hw, h, display_w, display_h);
  c.texture = view::texturePageOnScreen(hw, h, display_w, display_h, c.camera);
  const double need_w = std::max(c.on_screen.width, c.texture.width);
  const double need_h = std::max(c.on_screen.height, c.texture.height);
  c.width = std::max(1, int(std::ceil(std::max(need_w, need_h * aspect) - 1e-3)));
  c.height = std::max(1, int(std::lround(c.width / aspect)));
  return c;
}

std::string describe(const PageChoice& c, int display_w, int display_h) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "pages rendered at %dx%d px (%s camera at %dx%d: page %.0fx%.0f px on screen; page textures "
                "up to %.0fx%.0f)",
                c.width, c.height, view::viewName(c.camera), display_w, display_h, c.on_screen.width,
                c.on_screen.height, c.texture.width, c.texture.height);
  return buf;
}

int run(int argc, char** argv) {
  const auto started = std::chrono::steady_clock::now();
  const Options o = parseArgs(argc, argv);
  std::error_code ec;
  if (fs::exists(o.out, ec)) throw InputError(o.out, 0, "already exists; folio-pack writes a new book folder");
  const fs::path parent = fs::path(o.out).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec)) throw InputError(parent.string(), 0, "no such folder to write the book into");
  if (!o.pdf.empty() && !fs::is_regular_file(o.pdf, ec)) throw InputError(o.pdf, 0, "no such PDF file");

  std::signal(SIGINT, onStopSignal);
  std::signal(SIGTERM, onStopSignal);
  PartialFolder partial(o.out + ".partial-" + std::to_string(getpid()));
  fs::create_directories(partial.path() + "/pages");
  Progress progress(o.quiet);
  const int workers = o.jobs > 0 ? o.jobs : defaultWorkers();

  // The pages' source: a PDF rendered run by run, or image files. The first page's pixel size
  // sets the book's page, so for a PDF it is rendered before the others start.
  std::vector<std::string> sources;  // images only
  PdfRenderer pdf;
  std::string first_page;            // PDF: page 1 rendered, waiting to be written
  ImageInfo first;
  double mm_per_px = 0;              // PDF only: the scale that turns pixels into millimetres
  int n = 0;
  if (!o.pdf.empty()) {
    const PdfInfo info = pdfInfo(o.pdf, partial.path());
    int dpi = o.dpi;
    if (dpi == 0 && info.width_pt > 0 && info.height_pt > 0) {
      // 1.5 x the pages' pixels, so the area filter has samples to average.
      const PageChoice c = choosePageSize(o.display_w, o.display_h, info.width_pt / info.height_pt);
      const double need = std::max(c.width / info.width_pt, c.height / info.height_pt);
      dpi = std::clamp(int(std::ceil(72.0 * 1.5 * need)), 20, 1200);
    }
    if (dpi == 0) dpi = 150;
    pdf = PdfRenderer{o.pdf, dpi, o.gray, partial.path() + "/raw", partial.path() + "/work"};
    n = info.pages;
    mm_per_px = 25.4 / dpi;
  } else {
    sources = imageFiles(o.images);
    n = int(sources.size());
  }
  if (n > 10000) throw InputError(o.pdf.empty() ? o.images : o.pdf, 0, std::to_string(n) + " pages; a book has at most 10000");
  if (!o.pdf.empty()) {
    const std::vector<std::string> one = pdf.render(1, 1, 0, [] { return !g_interrupted; });
    stopIfInterrupted();
    first_page = one.at(0);
    first = probePnm(first_page);
  } else {
    first = probeImage(sources[0]);
  }

  // The book's page: the first page's aspect, the size folio shows it at rest (choosePageSize).
  const double aspect = double(first.width) / first.height;
  if (aspect < 1.0 / 3.0 || aspect > 1.0 / 0.3) {
    throw InputError(o.pdf.empty() ? sources[0] : o.pdf, 0,
                     "page aspect width/height " + fixed(aspect) + " is outside what a book page can be (0.33..3.3)");
  }
  const PageChoice choice = choosePageSize(o.display_w, o.display_h, aspect);
  const int page_w = choice.width, page_h = choice.height;
  if (!o.quiet) std::cout << "folio-pack: " << describe(choice, o.display_w, o.display_h) << "\n" << std::flush;
  double height_mm = o.height_mm;
  if (height_mm == 0) height_mm = mm_per_px > 0 ? first.height * mm_per_px : 210.0;
  double width_mm = height_mm * page_w / page_h;
  // Keep both within the book file's 20..1000 mm, at the same aspect.
  const double fix = std::max({1.0, 20.0 / width_mm, 20.0 / height_mm}) * std::min({1.0, 1000.0 / width_mm, 1000.0 / height_mm});
  width_mm *= fix, height_mm *= fix;

  // Each worker holds one page image at a time (a PDF's worker also up to `per` rendered pages
  // on disk); "wrote page" counts finished pages, so the lines are the same with any --jobs.
  const std::string pattern = n > 999 ? "pages/%04d.png" : "pages/%03d.png";
  std::atomic<int> gray_pages{0};
  auto writePage = [&](Image source, int i) {
    const Image page = fitPage(paperColours(std::move(source), o.gray), page_w, page_h);
    if (page.channels == 1) ++gray_pages;
    writePng(partial.path() + "/" + book::formatPagePath(pattern, i + 1), page);
    progress.step("wrote page", n);
  };
  std::atomic<bool> stop{false};
  if (!o.pdf.empty()) {
    writePage(loadPnm(first_page), 0);
    fs::remove(first_page);
    // Runs of pages 2..n, a few per worker (so a slow stretch of the PDF does not leave a core
    // idle) and at most 4 pages long (the rendered pages wait uncompressed on disk).
    const int rest = n - 1;
    const int per = std::clamp((rest + 4 * workers - 1) / (4 * workers), 1, 4);
    const int runs = (rest + per - 1) / per;
    runJobs(runs, workers, [&](int run, int worker) {
      const int from = 2 + run * per, to = std::min(n, from + per - 1);
      const std::vector<std::string> files = pdf.render(from, to, worker, [&] { return !g_interrupted && !stop; });
      for (std::size_t k = 0; k < files.size() && !g_interrupted; ++k) {
        writePage(loadPnm(files[k]), from - 1 + int(k));
        fs::remove(files[k]);
      }
    }, stop);
  } else {
    runJobs(n, workers, [&](int i, int) {
      if (g_interrupted) return;
      writePage(loadImage(sources[std::size_t(i)]), i);
    }, stop);
  }
  stopIfInterrupted();
  fs::remove_all(partial.path() + "/raw", ec);
  fs::remove_all(partial.path() + "/work", ec);

  const int leaves = (n + 1) / 2;
  std::ostringstream ini;
  ini << "# Made by folio-pack from " << (o.pdf.empty() ? o.images : o.pdf) << " for a " << o.display_w
      << "x" << o.display_h << " display. Format: src/book/book_file.h.\n\n"
      << "[book]\nleaves = " << leaves << "\nwidth_mm = " << fixed(width_mm) << "\nheight_mm = " << fixed(height_mm)
      << "\npaper = " << o.paper << (o.rtl ? "\ndirection = rtl" : "") << "\n\n[cover]\ntype = " << o.cover << "\n\n[pages]\npattern = " << pattern
      << "  # " << page_w << "x" << page_h << " px\ncount = " << n << "\n";
  if (n % 2) ini << "fill = blank          # an odd page count: the last verso is blank\n";
  {
    std::ofstream f(partial.path() + "/book.ini");
    f << ini.str();
    if (!f.flush()) throw InputError(partial.path() + "/book.ini", 0, "cannot write");
  }
  // The folder must load as the reader will load it before it gets its name.
  const book::BookFolder check = book::loadBookFolder(partial.path());
  if (!check.warnings.empty()) throw std::runtime_error("folio-pack wrote a book with problems: " + check.warnings[0]);

  stopIfInterrupted();
  fs::rename(partial.path(), o.out, ec);
  if (ec) throw InputError(o.out, 0, "cannot rename the finished folder to it: " + ec.message());
  partial.keep();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  char timing[96];
  std::snprintf(timing, sizeof timing, "%.1f s (%.2f s a page, %d job%s)", seconds, seconds / n, workers,
                workers == 1 ? "" : "s");
  std::cout << "folio-pack: " << o.out << ": pages " << n << " (" << gray_pages.load() << " gray), leaves " << leaves << ", " << page_w << "x" << page_h
            << " px, " << fixed(width_mm) << " x " << fixed(height_mm) << " mm, packed in " << timing << "\n";
  return 0;
}

}  // namespace
}  // namespace folio::pack

int main(int argc, char** argv) {
  try {
    return folio::pack::run(argc, argv);
  } catch (const folio::InputError& e) {
    std::cout << std::flush;
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "folio-pack: " << e.what() << "\n";
    return 1;
  }
}
