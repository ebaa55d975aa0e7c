// The [pages] section of a book file and page-file names.
#include <gtest/gtest.h>

#include <string>

#include "book/book_file.h"

namespace folio::book {
namespace {

TEST(PagesSection, AbsentMeansNoPageImages) {
  EXPECT_FALSE(parseSceneText("[book]\nleaves = 3\n", "t.ini").pages.has_value());
}

TEST(PagesSection, EmptySectionTakesTheDefaults) {
  const SceneSpec s = parseSceneText("[book]\nleaves = 12\n[pages]\n", "t.ini");
  ASSERT_TRUE(s.pages.has_value());
  EXPECT_EQ(s.pages->pattern, "pages/%03d.png");
  EXPECT_EQ(s.pages->first, 1);
  EXPECT_EQ(s.pages->count, 24);  // 2 * leaves
  EXPECT_FALSE(s.pages->fill_blank);
}

TEST(PagesSection, KeysAreRead) {
  // [pages] before [book]: count is checked against leaves wherever the sections stand.
  const SceneSpec s = parseSceneText(
      "[pages]\npattern = scans/p%d.jpg\nfirst = 0\ncount = 7\nfill = blank\n[book]\nleaves = 4\n",
      "t.ini");
  ASSERT_TRUE(s.pages.has_value());
  EXPECT_EQ(s.pages->pattern, "scans/p%d.jpg");
  EXPECT_EQ(s.pages->first, 0);
  EXPECT_EQ(s.pages->count, 7);
  EXPECT_TRUE(s.pages->fill_blank);
}

TEST(PagesSection, AnExactCountNeedsNoFill) {
  EXPECT_EQ(parseSceneText("[book]\nleaves = 4\n[pages]\ncount = 8\n", "t.ini").pages->count, 8);
}

TEST(PagesSection, PatternFormatting) {
  EXPECT_EQ(formatPagePath("pages/%03d.png", 7), "pages/007.png");
  EXPECT_EQ(formatPagePath("pages/%03d.png", 1234), "pages/1234.png");
  EXPECT_EQ(formatPagePath("p%d.jpg", 0), "p0.jpg");
  EXPECT_EQ(formatPagePath("p%4d.jpg", 12), "p  12.jpg");
  EXPECT_EQ(formatPagePath("100%%/%02d.png", 5), "100%/05.png");
  EXPECT_EQ(formatPagePath("%d", 42), "42");
}

}  // namespace
}  // namespace folio::book
