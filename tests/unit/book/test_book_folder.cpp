// Book folders: book.ini + page images, checked from the image headers.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "book/book_folder.h"
#include "core/error.h"
#include "image/image.h"

namespace folio::book {
namespace {

namespace fs = std::filesystem;

class BookFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() /
            ("folio_test_book_folder_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name())))
               .string();
    fs::remove_all(dir_);
    fs::create_directories(dir_ + "/pages");
  }
  void TearDown() override { fs::remove_all(dir_); }

  void writeIni(const std::string& text) { std::ofstream(dir_ + "/book.ini") << text; }
  // A gray page whose every pixel is its number, so a test can tell pages apart.
  void writePage(int number, int w, int h) {
    char name[32];
    std::snprintf(name, sizeof name, "/pages/%03d.png", number);
    writePng(dir_ + name, Image{w, h, 1, std::vector<std::uint8_t>(std::size_t(w) * h, std::uint8_t(number))});
  }
  std::string page(int number) const {
    char name[32];
    std::snprintf(name, sizeof name, "/pages/%03d.png", number);
    return dir_ + name;
  }
  std::string dir_;
};

// f() throws an InputError whose message starts with "<file>: " and contains part.
template <class F>
void expectInputError(F&& f, const std::string& file, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "expected an InputError naming " << file;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(file + ":", 0), 0u) << msg;
    EXPECT_NE(msg.find(part), std::string::npos) << msg << "\n  missing: " << part;
  }
}

// 100 x 150 mm pages: 40 x 60 px images have the same aspect.
const char* kIni = "[book]\nleaves = 3\nwidth_mm = 100\nheight_mm = 150\n[pages]\n";

TEST_F(BookFolderTest, PagesAreNumberedLeafByLeaf) {
  writeIni(kIni);
  for (int n = 1; n <= 6; ++n) writePage(n, 40, 60);
  const BookFolder b = loadBookFolder(dir_);
  EXPECT_EQ(b.dir, dir_);
  EXPECT_EQ(b.book_file, dir_ + "/book.ini");
  ASSERT_EQ(b.pages.size(), 6u);
  EXPECT_EQ(b.page_width_px, 40);
  EXPECT_EQ(b.page_height_px, 60);
  EXPECT_TRUE(b.warnings.empty());
  for (int leaf = 0; leaf < 3; ++leaf) {
    for (bool verso : {false, true}) {
      const PageImage& p = b.pages[std::size_t(pageImageIndex(leaf, verso))];
      const int number = 2 * leaf + (verso ? 2 : 1);  // pages are counted from 1
      EXPECT_EQ(p.state, PageImage::State::Ok);
      EXPECT_EQ(p.path, page(number));
      EXPECT_EQ(loadImage(p.path).pixels[0], number);
      EXPECT_EQ(p.width, 40);
      EXPECT_EQ(p.channels, 1);
    }
  }
}

TEST_F(BookFolderTest, TheBookFileItselfOrATrailingSlashNameTheSameBook) {
  writeIni(kIni);
  for (int n = 1; n <= 6; ++n) writePage(n, 40, 60);
  EXPECT_EQ(loadBookFolder(dir_ + "/book.ini").pages[5].path, page(6));
  EXPECT_EQ(loadBookFolder(dir_ + "/").pages[5].path, page(6));
}

TEST_F(BookFolderTest, PatternAndFirstNumberChooseTheFiles) {
  writeIni("[book]\nleaves = 1\nwidth_mm = 100\nheight_mm = 150\n[pages]\npattern = scan-%d.png\nfirst = 0\n");
  writePng(dir_ + "/scan-0.png", Image{40, 60, 1, std::vector<std::uint8_t>(40 * 60, 0)});
  writePng(dir_ + "/scan-1.png", Image{40, 60, 1, std::vector<std::uint8_t>(40 * 60, 0)});
  const BookFolder b = loadBookFolder(dir_);
  EXPECT_EQ(b.pages[0].path, dir_ + "/scan-0.png");
  EXPECT_EQ(b.pages[1].state, PageImage::State::Ok);
}

TEST_F(BookFolderTest, FillBlankLeavesThePagesAfterTheImagesBlank) {
  writeIni(std::string(kIni) + "count = 5\nfill = blank\n");
  for (int n = 1; n <= 5; ++n) writePage(n, 40, 60);
  const BookFolder b = loadBookFolder(dir_);
  ASSERT_EQ(b.pages.size(), 6u);
  EXPECT_EQ(b.pages[4].state, PageImage::State::Ok);
  EXPECT_EQ(b.pages[5].state, PageImage::State::Blank);
  EXPECT_TRUE(b.pages[5].path.empty());
  EXPECT_TRUE(b.warnings.empty());
}

TEST_F(BookFolderTest, NoPagesSectionIsABlankBookWithOneWarning) {
  writeIni("[book]\nleaves = 2\n");
  const BookFolder b = loadBookFolder(dir_);
  ASSERT_EQ(b.pages.size(), 4u);
  for (const PageImage& p : b.pages) EXPECT_EQ(p.state, PageImage::State::Blank);
  ASSERT_EQ(b.warnings.size(), 1u);
  EXPECT_NE(b.warnings[0].find("no [pages] section"), std::string::npos);
}

TEST_F(BookFolderTest, MissingAndCorruptImagesAreWarningsNotErrors) {
  writeIni(kIni);
  for (int n : {1, 2, 4, 6}) writePage(n, 40, 60);
  std::ofstream(page(5)) << "not an image at all";
  const BookFolder b = loadBookFolder(dir_);
  EXPECT_EQ(b.pages[2].state, PageImage::State::Missing);
  EXPECT_EQ(b.pages[4].state, PageImage::State::Unreadable);
  EXPECT_EQ(b.pages[5].state, PageImage::State::Ok);
  ASSERT_EQ(b.warnings.size(), 2u);  // one each, in page order
  EXPECT_EQ(b.warnings[0].rfind(page(3) + ": page image missing", 0), 0u) << b.warnings[0];
  EXPECT_EQ(b.warnings[1].rfind(page(5) + ": not a PNG or JPEG", 0), 0u) << b.warnings[1];
  EXPECT_EQ(b.pages[2].warning, b.warnings[0]);
}

TEST_F(BookFolderTest, ATruncatedImageProbesFineAndFailsWhenDecoded) {
  writeIni(kIni);
  for (int n = 1; n <= 6; ++n) writePage(n, 40, 60);
  fs::resize_file(page(2), 60);  // signature + IHDR survive, the pixel data does not
  const BookFolder b = loadBookFolder(dir_);
  EXPECT_EQ(b.pages[1].state, PageImage::State::Ok);
  EXPECT_THROW(loadImage(b.pages[1].path), InputError);
}

TEST_F(BookFolderTest, AnImageOfAnotherSizeIsAnErrorNamingIt) {
  writeIni(kIni);
  for (int n = 1; n <= 6; ++n) writePage(n, n == 4 ? 80 : 40, n == 4 ? 120 : 60);
  expectInputError([&] { loadBookFolder(dir_); }, page(4),
                   "page image is 80x120, but " + page(1) + " is 40x60");
}

TEST_F(BookFolderTest, AnImageOfTheWrongAspectIsAnErrorNamingIt) {
  writeIni(kIni);
  for (int n = 1; n <= 6; ++n) writePage(n, 60, 60);
  expectInputError([&] { loadBookFolder(dir_); }, page(1), "page image is 60x60");
  // Within the tolerance (41 px for 40: 2.5 % off is not, 1 px in 100 is).
  for (int n = 1; n <= 6; ++n) writePage(n, 101, 150);
  EXPECT_NO_THROW(loadBookFolder(dir_));
  for (int n = 1; n <= 6; ++n) writePage(n, 41, 60);
  EXPECT_THROW(loadBookFolder(dir_), InputError);
}

TEST_F(BookFolderTest, FolderErrorsNameTheFolder) {
  expectInputError([&] { loadBookFolder(dir_ + "/nothere"); }, dir_ + "/nothere",
                   "no such book folder");
  expectInputError([&] { loadBookFolder(dir_); }, dir_, "not a book folder: it has no book.ini");
  writeIni("[sheet]\n");
  expectInputError([&] { loadBookFolder(dir_); }, dir_ + "/book.ini", "[sheet]");
  writeIni("[book]\nleaves = 3\n[pages]\ncount = 4\n");
  expectInputError([&] { loadBookFolder(dir_); }, dir_ + "/book.ini:4", "count = 4 page images");
}

}  // namespace
}  // namespace folio::book

namespace folio::book {
namespace {

// The committed sample book is a complete book folder: every page image present, readable and
// of the page's aspect (scripts/make-sample-book.sh regenerates it).
TEST(SampleBookFolder, EveryPageImageIsThere) {
  const BookFolder b = loadBookFolder(FOLIO_SOURCE_DIR "/assets/sample");
  ASSERT_TRUE(b.scene.book.has_value());
  EXPECT_EQ(b.pages.size(), std::size_t(2 * b.scene.book->leaves));
  EXPECT_TRUE(b.warnings.empty()) << b.warnings.front();
  for (const PageImage& p : b.pages) {
    EXPECT_EQ(p.state, PageImage::State::Ok) << p.path;
    EXPECT_EQ(p.channels, 1) << p.path;  // gray: e-ink pages
  }
  EXPECT_EQ(b.page_width_px, 990);
  EXPECT_EQ(b.page_height_px, 1404);
  // Pages differ from each other (a real book, not one image repeated): the title page and the
  // contents page decode to different pixels.
  EXPECT_NE(loadImage(b.pages[0].path).pixels, loadImage(b.pages[2].path).pixels);
}

}  // namespace
}  // namespace folio::book
