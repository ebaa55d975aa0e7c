#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "book/book_file.h"
#include "core/error.h"

namespace folio::book {
namespace {

// Runs f and expects an InputError at `line` whose message starts with "file:line: " (or
// "file: " for line 0) and contains `part`.
template <class F>
void expectInputError(F&& f, const std::string& file, int line, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "expected an InputError at line " << line << " containing: " << part;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    const std::string prefix = line > 0 ? file + ":" + std::to_string(line) + ": " : file + ": ";
    EXPECT_EQ(msg.rfind(prefix, 0), 0u) << msg;
    EXPECT_EQ(e.line(), line) << msg;
    EXPECT_NE(msg.find(part), std::string::npos) << msg << "\n  missing: " << part;
  }
}

SceneSpec parse(const std::string& text) { return parseSceneText(text, "t.ini"); }

TEST(BookFile, SampleBookParses) {
  const SceneSpec s = loadSceneFile(FOLIO_SOURCE_DIR "/assets/sample/book.ini");
  ASSERT_TRUE(s.book.has_value());
  EXPECT_FALSE(s.sheet.has_value());
  EXPECT_EQ(s.book->leaves, 24);
  EXPECT_DOUBLE_EQ(s.book->width_mm, 148.0);
  EXPECT_DOUBLE_EQ(s.book->height_mm, 210.0);
  EXPECT_EQ(s.book->open_at_leaf, 12);
  EXPECT_EQ(s.paper.preset, "book");
  EXPECT_DOUBLE_EQ(s.paper.grammage_gsm, 70.0);
  EXPECT_DOUBLE_EQ(s.paper.bending_stiffness_mNm, 0.20);
  EXPECT_DOUBLE_EQ(s.paper.thickness_um, 95.0);
  EXPECT_DOUBLE_EQ(s.paper.opacity, 0.90);
  EXPECT_EQ(s.cover.type, CoverType::Soft);
  EXPECT_DOUBLE_EQ(s.cover.thickness_mm, 0.3);
  EXPECT_DOUBLE_EQ(s.cover.grammage_gsm, 250.0);
  EXPECT_DOUBLE_EQ(s.cover.bending_stiffness_mNm, 8.0);
  EXPECT_EQ(s.sim.grid_x, 11);
  EXPECT_EQ(s.sim.grid_y, 8);
  EXPECT_EQ(s.sim.midline_nodes, 15);
  EXPECT_NEAR(s.sim.dt, 1.0 / 60.0, 1e-6);
  EXPECT_EQ(s.sim.newton_iterations, 1);
  EXPECT_EQ(s.sim.precision, Precision::Float);
  EXPECT_FALSE(s.sim.constraint_hessian);
  EXPECT_DOUBLE_EQ(s.glue, 1.0);
  EXPECT_FALSE(s.overrides.any());
  ASSERT_TRUE(s.pages.has_value());
  EXPECT_EQ(s.pages->pattern, "pages/%03d.png");
  EXPECT_EQ(s.pages->count, 48);
}

TEST(BookFile, EmptyBookSectionTakesTheDefaults) {
  const SceneSpec s = parse("[book]\n");
  EXPECT_EQ(s.source, "t.ini");
  ASSERT_TRUE(s.book.has_value());
  EXPECT_EQ(s.book->leaves, 200);
  EXPECT_EQ(s.book->open_at_leaf, 100);
  EXPECT_EQ(s.book->direction, Direction::Ltr);
  EXPECT_DOUBLE_EQ(s.book->width_mm, 148.0);
  EXPECT_DOUBLE_EQ(s.book->height_mm, 210.0);
  EXPECT_EQ(s.paper.preset, "copy");
  EXPECT_DOUBLE_EQ(s.paper.grammage_gsm, 80.0);
  EXPECT_DOUBLE_EQ(s.paper.opacity, 0.93);  // the default preset is applied too
  EXPECT_EQ(s.cover.type, CoverType::None);
  EXPECT_DOUBLE_EQ(s.cover.thickness_mm, 0.0);
  EXPECT_DOUBLE_EQ(s.glue, 1.0);
  EXPECT_EQ(s.sim.grid_x, 11);
  EXPECT_EQ(s.sim.grid_y, 8);
  EXPECT_DOUBLE_EQ(s.sim.dt, 1.0 / 60.0);
  EXPECT_EQ(s.sim.precision, Precision::Float);
  EXPECT_DOUBLE_EQ(s.seed_weights.bend3d, 120.0);
  EXPECT_DOUBLE_EQ(s.seed_weights.pos, 400.0);
  EXPECT_FALSE(s.overrides.any());
}

TEST(BookFile, OpenAtLeafDefaultsToTheMiddle) {
  EXPECT_EQ(parse("[book]\nleaves = 51\n").book->open_at_leaf, 25);
  EXPECT_EQ(parse("[book]\nleaves = 1\n").book->open_at_leaf, 0);
  EXPECT_EQ(parse("[book]\nleaves = 10\nopen_at_leaf = 10\n").book->open_at_leaf, 10);
  EXPECT_EQ(parse("[book]\nopen_at_leaf = 0\nleaves = 5000\n").book->open_at_leaf, 0);
}

TEST(BookFile, EveryKeyIsRead) {
  const SceneSpec s = parseSceneText(
      "[book]\nleaves = 120\nwidth_mm = 170\nheight_mm = 240\nopen_at_leaf = 7\npaper = art\n"
      "direction = rtl\n"
      "[paper]\ngrammage_gsm = 115\nbending_stiffness_mNm = 0.6\nthickness_um = 105\n"
      "[cover]\ntype = hard\nthickness_mm = 2.5\ngrammage_gsm = 1300\nbending_stiffness_mNm = "
      "2500\n"
      "[binding]\nglue = 2.5\n"
      "[sim]\ngrid = 16x12\nmidline_nodes = 21\ndt = 0.01\nnewton_iterations = 3\n"
      "precision = double\nconstraint_hessian = true\n"
      "[weights]\nbend3d = 150\nbend2d = 250\nglue = 700\niso3d = 5000\npos = 450\n",
      "full.ini");
  EXPECT_EQ(s.book->leaves, 120);
  EXPECT_DOUBLE_EQ(s.book->width_mm, 170.0);
  EXPECT_DOUBLE_EQ(s.book->height_mm, 240.0);
  EXPECT_EQ(s.book->open_at_leaf, 7);
  EXPECT_EQ(s.book->direction, Direction::Rtl);
  EXPECT_EQ(parse("[book]\ndirection = ltr\n").book->direction, Direction::Ltr);
  EXPECT_EQ(s.paper.preset, "art");
  EXPECT_DOUBLE_EQ(s.paper.grammage_gsm, 115.0);
  EXPECT_DOUBLE_EQ(s.paper.bending_stiffness_mNm, 0.6);
  EXPECT_DOUBLE_EQ(s.paper.thickness_um, 105.0);
  EXPECT_DOUBLE_EQ(s.paper.opacity, 0.97);  // the preset's, [paper] did not set it
  EXPECT_EQ(s.cover.type, CoverType::Hard);
  EXPECT_DOUBLE_EQ(s.cover.thickness_mm, 2.5);
  EXPECT_DOUBLE_EQ(s.cover.grammage_gsm, 1300.0);
  EXPECT_DOUBLE_EQ(s.cover.bending_stiffness_mNm, 2500.0);
  EXPECT_DOUBLE_EQ(s.glue, 2.5);
  EXPECT_EQ(s.sim.grid_x, 16);
  EXPECT_EQ(s.sim.grid_y, 12);
  EXPECT_EQ(s.sim.midline_nodes, 21);
  EXPECT_DOUBLE_EQ(s.sim.dt, 0.01);
  EXPECT_EQ(s.sim.newton_iterations, 3);
  EXPECT_EQ(s.sim.precision, Precision::Double);
  EXPECT_TRUE(s.sim.constraint_hessian);
  EXPECT_DOUBLE_EQ(s.seed_weights.bend3d, 150.0);
  EXPECT_DOUBLE_EQ(s.seed_weights.bend2d, 250.0);
  EXPECT_DOUBLE_EQ(s.seed_weights.glue, 700.0);
  EXPECT_DOUBLE_EQ(s.seed_weights.iso3d, 5000.0);
  EXPECT_DOUBLE_EQ(s.seed_weights.pos, 450.0);
  EXPECT_EQ(s.overrides.pos, 450.0);
}

TEST(BookFile, PresetComesFirstWhereverItStands) {
  // [paper] before [book], the cover values before their type: the explicit values still win.
  const SceneSpec s = parse(
      "[paper]\ngrammage_gsm = 90\nopacity = 0.95\n"
      "[cover]\nthickness_mm = 1.5\ntype = hard\n"
      "[book]\npaper = art\n");
  EXPECT_EQ(s.paper.preset, "art");
  EXPECT_DOUBLE_EQ(s.paper.grammage_gsm, 90.0);
  EXPECT_DOUBLE_EQ(s.paper.opacity, 0.95);  // over the preset's 0.97
  EXPECT_DOUBLE_EQ(s.paper.bending_stiffness_mNm, 0.70);
  EXPECT_DOUBLE_EQ(s.paper.thickness_um, 110.0);
  EXPECT_EQ(s.cover.type, CoverType::Hard);
  EXPECT_DOUBLE_EQ(s.cover.thickness_mm, 1.5);
  EXPECT_DOUBLE_EQ(s.cover.grammage_gsm, 1200.0);
  EXPECT_DOUBLE_EQ(s.cover.bending_stiffness_mNm, 2000.0);
}

TEST(BookFile, PaperPresets) {
  struct Expect {
    const char* name;
    double gsm, stiffness, um, opacity;
  };
  for (const Expect& x :
       {Expect{"copy", 80, 0.33, 100, 0.93}, Expect{"book", 70, 0.20, 95, 0.90},
        Expect{"art", 130, 0.70, 110, 0.97}, Expect{"seed", 80, 0.33, 100, 0.93}}) {
    SCOPED_TRACE(x.name);
    PaperSpec p;
    ASSERT_TRUE(paperPreset(x.name, p));
    EXPECT_EQ(p.preset, x.name);
    EXPECT_DOUBLE_EQ(p.grammage_gsm, x.gsm);
    EXPECT_DOUBLE_EQ(p.bending_stiffness_mNm, x.stiffness);
    EXPECT_DOUBLE_EQ(p.thickness_um, x.um);
    EXPECT_DOUBLE_EQ(p.opacity, x.opacity);
    // The same through a file.
    const SceneSpec s = parse(std::string("[book]\npaper = ") + x.name + "\n");
    EXPECT_EQ(s.paper.preset, x.name);
    EXPECT_DOUBLE_EQ(s.paper.bending_stiffness_mNm, x.stiffness);
  }
  PaperSpec untouched;
  untouched.grammage_gsm = 1.0;
  EXPECT_FALSE(paperPreset("newsprint", untouched));
  EXPECT_FALSE(paperPreset("Copy", untouched));
  EXPECT_DOUBLE_EQ(untouched.grammage_gsm, 1.0);
}

TEST(BookFile, CoverDefaults) {
  const CoverSpec soft = coverDefaults(CoverType::Soft);
  EXPECT_EQ(soft.type, CoverType::Soft);
  EXPECT_DOUBLE_EQ(soft.thickness_mm, 0.3);
  EXPECT_DOUBLE_EQ(soft.grammage_gsm, 250.0);
  EXPECT_DOUBLE_EQ(soft.bending_stiffness_mNm, 8.0);
  const CoverSpec hard = coverDefaults(CoverType::Hard);
  EXPECT_EQ(hard.type, CoverType::Hard);
  EXPECT_DOUBLE_EQ(hard.thickness_mm, 2.0);
  EXPECT_DOUBLE_EQ(hard.grammage_gsm, 1200.0);
  EXPECT_DOUBLE_EQ(hard.bending_stiffness_mNm, 2000.0);
  const CoverSpec none = parse("[book]\n[cover]\ntype = none\n").cover;
  EXPECT_EQ(none.type, CoverType::None);
  EXPECT_DOUBLE_EQ(none.thickness_mm, 0.0);
  EXPECT_DOUBLE_EQ(none.grammage_gsm, 0.0);
  EXPECT_DOUBLE_EQ(none.bending_stiffness_mNm, 0.0);
}

TEST(BookFile, SheetScene) {
  // A long, narrow cantilever strip: the page aspect limit is for books only.
  const SceneSpec s = parse(
      "[sheet]\nwidth_mm = 200\nheight_mm = 25\nclamp = x0\nclamp_angle_deg = -30\npaper = seed\n"
      "[paper]\nthickness_um = 120\n[sim]\ngrid = 22x16\n[weights]\nbend3d = 90\n");
  EXPECT_FALSE(s.book.has_value());
  ASSERT_TRUE(s.sheet.has_value());
  EXPECT_DOUBLE_EQ(s.sheet->width_mm, 200.0);
  EXPECT_DOUBLE_EQ(s.sheet->height_mm, 25.0);
  EXPECT_EQ(s.sheet->clamp, Clamp::X0);
  EXPECT_DOUBLE_EQ(s.sheet->clamp_angle_deg, -30.0);
  EXPECT_EQ(s.paper.preset, "seed");
  EXPECT_DOUBLE_EQ(s.paper.thickness_um, 120.0);
  EXPECT_EQ(s.sim.grid_x, 22);
  EXPECT_DOUBLE_EQ(s.seed_weights.bend3d, 90.0);
  EXPECT_DOUBLE_EQ(s.seed_weights.bend2d, 200.0);
  EXPECT_TRUE(s.overrides.any());
  EXPECT_EQ(s.overrides.bend3d, 90.0);
  EXPECT_FALSE(s.overrides.bend2d.has_value());

  const SceneSpec free_sheet = parse("[sheet]\nclamp = none\n");
  EXPECT_EQ(free_sheet.sheet->clamp, Clamp::None);
  EXPECT_EQ(parse("[sheet]\n").sheet->clamp, Clamp::X0);
}

TEST(BookFile, EveryBuiltInGridIsAccepted) {
  for (const auto& g : kBuiltInGrids) {
    const std::string grid = std::to_string(g[0]) + "x" + std::to_string(g[1]);
    SCOPED_TRACE(grid);
    const SceneSpec s = parse("[book]\n[sim]\ngrid = " + grid + "\n");
    EXPECT_EQ(s.sim.grid_x, g[0]);
    EXPECT_EQ(s.sim.grid_y, g[1]);
  }
}

TEST(BookFile, RangeLimitsAreInclusive) {
  const SceneSpec lo = parse(
      "[book]\nleaves = 1\nwidth_mm = 20\nheight_mm = 20\nopen_at_leaf = 1\n"
      "[paper]\ngrammage_gsm = 20\nbending_stiffness_mNm = 0.001\nthickness_um = 20\nopacity = 0.3\n"
      "[cover]\ntype = soft\nthickness_mm = 0.05\ngrammage_gsm = 20\nbending_stiffness_mNm = "
      "0.001\n"
      "[binding]\nglue = 0\n"
      "[sim]\nmidline_nodes = 5\ndt = 0.0005\nnewton_iterations = 1\n"
      "[weights]\nbend3d = 0\n");
  EXPECT_EQ(lo.book->leaves, 1);
  EXPECT_DOUBLE_EQ(lo.sim.dt, 0.0005);
  EXPECT_DOUBLE_EQ(lo.glue, 0.0);
  EXPECT_DOUBLE_EQ(lo.paper.opacity, 0.3);
  const SceneSpec hi = parse(
      "[book]\nleaves = 5000\nwidth_mm = 1000\nheight_mm = 1000\nopen_at_leaf = 5000\n"
      "[paper]\ngrammage_gsm = 2000\nbending_stiffness_mNm = 100000\nthickness_um = 5000\nopacity = 1\n"
      "[cover]\ntype = hard\nthickness_mm = 10\ngrammage_gsm = 2000\nbending_stiffness_mNm = "
      "100000\n"
      "[binding]\nglue = 1000\n"
      "[sim]\nmidline_nodes = 63\ndt = 0.2\nnewton_iterations = 50\n"
      "[weights]\npos = 1e7\n");
  EXPECT_EQ(hi.book->open_at_leaf, 5000);
  EXPECT_EQ(hi.sim.newton_iterations, 50);
  EXPECT_DOUBLE_EQ(hi.seed_weights.pos, 1e7);
  EXPECT_DOUBLE_EQ(hi.paper.opacity, 1.0);
  // Aspect limits 0.3 and 3, and the clamp angle limits.
  EXPECT_NO_THROW(parse("[book]\nwidth_mm = 100\nheight_mm = 30\n"));
  EXPECT_NO_THROW(parse("[book]\nwidth_mm = 100\nheight_mm = 300\n"));
  EXPECT_NO_THROW(parse("[sheet]\nclamp_angle_deg = -89\n"));
  EXPECT_NO_THROW(parse("[sheet]\nclamp_angle_deg = 89\n"));
}

struct BadScene {
  std::string text;
  int line;
  std::string part;
};

TEST(BookFile, MalformedScenesNameTheLine) {
  const std::string kLeaves = "'leaves' in [book]: expected an integer in 1..5000";
  const std::string kMm = "expected a number in 20..1000";
  const BadScene cases[] = {
      // Which scene.
      {"", 0, "no [book] or [sheet] section"},
      {"[sim]\ndt = 0.01\n", 0, "no [book] or [sheet] section"},
      {"[book]\nleaves = 200\n[sheet]\n", 3, "both [book] and [sheet]"},
      {"[sheet]\n\n[book]\n", 3, "both [book] and [sheet]"},
      {"[sheet]\n[cover]\ntype = soft\n", 2, "[cover] does not apply to a [sheet] scene"},
      {"[sheet]\n[binding]\nglue = 2\n", 2, "[binding] does not apply to a [sheet] scene"},
      // Names.
      {"[book]\n[page]\n", 2,
       "unknown section [page]; expected one of book, sheet, paper, cover, binding, sim, weights, "
       "pages"},
      {"[sheet]\n[pages]\n", 2, "[pages] does not apply to a [sheet] scene"},
      {"[book]\nfoo = 1\n", 2,
       "unknown key 'foo' in [book]; expected one of leaves, width_mm, height_mm, open_at_leaf, "
       "paper, direction"},
      {"[book]\nleaves = 4\ndirection = RTL\n", 3,
       "'direction' in [book]: expected one of ltr, rtl, got 'RTL'"},
      {"[book]\ndirection = right-to-left\n", 2, "expected one of ltr, rtl, got 'right-to-left'"},
      {"[sheet]\ndirection = rtl\n", 2, "unknown key 'direction' in [sheet]"},
      {"[sheet]\nleaves = 1\n", 2,
       "unknown key 'leaves' in [sheet]; expected one of width_mm, height_mm, clamp, "
       "clamp_angle_deg, paper"},
      {"[book]\n[sim]\ngrid_x = 11\n", 3, "unknown key 'grid_x' in [sim]"},
      {"[book]\n[weights]\nbend = 1\n", 3,
       "unknown key 'bend' in [weights]; expected one of bend3d, bend2d, glue, iso3d, pos"},
      {"[book]\nLeaves = 1\n", 2, "unknown key 'Leaves' in [book]"},
      // [book]
      {"[book]\nleaves = 0\n", 2, kLeaves + ", got '0'"},
      {"[book]\nleaves = 5001\n", 2, kLeaves + ", got '5001'"},
      {"[book]\nleaves = 1.5\n", 2, kLeaves},
      {"[book]\nleaves = 1e400\n", 2, kLeaves},
      {"[book]\nleaves = many\n", 2, kLeaves},
      {"[book]\nwidth_mm = 19.9\n", 2, "'width_mm' in [book]: " + kMm + ", got '19.9'"},
      {"[book]\nwidth_mm = 1000.1\n", 2, "'width_mm' in [book]: " + kMm},
      {"[book]\nheight_mm = nan\n", 2, "'height_mm' in [book]: " + kMm + ", got 'nan'"},
      {"[book]\nheight_mm = inf\n", 2, "'height_mm' in [book]: " + kMm},
      {"[book]\nheight_mm = 0x100\n", 2, "'height_mm' in [book]: " + kMm},
      {"[book]\nheight_mm = 210mm\n", 2, "'height_mm' in [book]: " + kMm},
      {"[book]\nwidth_mm = 100\nheight_mm = 400\n", 3,
       "page aspect height_mm/width_mm = 400/100 = 4 is outside 0.3..3"},
      {"[book]\nheight_mm = 25\nwidth_mm = 100\n", 3,
       "page aspect height_mm/width_mm = 25/100 = 0.25 is outside 0.3..3"},
      {"[book]\nwidth_mm = 50\n", 2, "page aspect height_mm/width_mm = 210/50"},
      {"[book]\nopen_at_leaf = 20\nleaves = 10\n", 2,
       "'open_at_leaf' in [book]: expected an integer in 0..leaves (0..10), got '20'"},
      {"[book]\nopen_at_leaf = -1\n", 2, "expected an integer in 0..leaves (0..200)"},
      {"[book]\nopen_at_leaf = 101\nleaves = 100\n", 2, "(0..100), got '101'"},
      {"[book]\npaper = newsprint\n", 2,
       "'paper' in [book]: expected one of copy, book, art, seed, got 'newsprint'"},
      {"[sheet]\npaper = Copy\n", 2, "'paper' in [sheet]: expected one of copy, book, art, seed"},
      // [paper]
      {"[book]\n[paper]\ngrammage_gsm = 19\n", 3, "expected a number in 20..2000, got '19'"},
      {"[book]\n[paper]\ngrammage_gsm = 2001\n", 3, "expected a number in 20..2000"},
      {"[book]\n[paper]\nbending_stiffness_mNm = 0.0009\n", 3,
       "'bending_stiffness_mNm' in [paper]: expected a number in 0.001..100000"},
      {"[book]\n[paper]\nbending_stiffness_mNm = 100001\n", 3,
       "expected a number in 0.001..100000"},
      {"[book]\n[paper]\nthickness_um = 19\n", 3, "expected a number in 20..5000"},
      {"[book]\n[paper]\nthickness_um = 5001\n", 3, "expected a number in 20..5000"},
      {"[book]\n[paper]\nopacity = 0.29\n", 3, "'opacity' in [paper]: expected a number in 0.3..1, got '0.29'"},
      {"[book]\n[paper]\nopacity = 1.01\n", 3, "expected a number in 0.3..1"},
      {"[book]\n[paper]\nopacity = 90%\n", 3, "expected a number in 0.3..1, got '90%'"},
      {"[book]\n[paper]\nopacity = nan\n", 3, "expected a number in 0.3..1"},
      // [cover]
      {"[book]\n[cover]\ntype = leather\n", 3,
       "'type' in [cover]: expected one of none, soft, hard, got 'leather'"},
      {"[book]\n[cover]\ntype = soft\nthickness_mm = 0.04\n", 4, "expected a number in 0.05..10"},
      {"[book]\n[cover]\ntype = hard\nthickness_mm = 10.5\n", 4, "expected a number in 0.05..10"},
      {"[book]\n[cover]\ntype = hard\ngrammage_gsm = 2500\n", 4, "expected a number in 20..2000"},
      {"[book]\n[cover]\nthickness_mm = 1\n", 3,
       "'thickness_mm' in [cover]: needs a cover: set type = soft or hard"},
      {"[book]\n[cover]\ntype = none\ngrammage_gsm = 300\n", 4, "needs a cover"},
      // [binding]
      {"[book]\n[binding]\nglue = -1\n", 3, "'glue' in [binding]: expected a number in 0..1000"},
      {"[book]\n[binding]\nglue = 1001\n", 3, "expected a number in 0..1000"},
      // [sim]
      {"[book]\n[sim]\ngrid = 12x8\n", 3,
       "'grid' in [sim]: expected one of the built-in grids 5x4, 8x6, 11x8, 16x12, 22x16, got "
       "'12x8'"},
      {"[book]\n[sim]\ngrid = 8x11\n", 3, "built-in grids"},
      {"[book]\n[sim]\ngrid = 11X8\n", 3, "built-in grids"},
      {"[book]\n[sim]\ngrid = 11 x 8\n", 3, "built-in grids"},
      {"[book]\n[sim]\ngrid = 11x\n", 3, "built-in grids"},
      {"[book]\n[sim]\ngrid = x8\n", 3, "built-in grids"},
      {"[book]\n[sim]\ngrid = 11x8x2\n", 3, "built-in grids"},
      {"[book]\n[sim]\ngrid = 11\n", 3, "built-in grids"},
      {"[book]\n[sim]\nmidline_nodes = 4\n", 3, "expected an integer in 5..63, got '4'"},
      {"[book]\n[sim]\nmidline_nodes = 64\n", 3, "expected an integer in 5..63"},
      {"[book]\n[sim]\ndt = 0.0004\n", 3, "'dt' in [sim]: expected a number in 0.0005..0.2"},
      {"[book]\n[sim]\ndt = 0.21\n", 3, "expected a number in 0.0005..0.2"},
      {"[book]\n[sim]\ndt = 1/60\n", 3, "expected a number in 0.0005..0.2, got '1/60'"},
      {"[book]\n[sim]\nnewton_iterations = 0\n", 3, "expected an integer in 1..50"},
      {"[book]\n[sim]\nnewton_iterations = 51\n", 3, "expected an integer in 1..50"},
      {"[book]\n[sim]\nprecision = half\n", 3, "expected one of float, double, got 'half'"},
      {"[book]\n[sim]\nconstraint_hessian = yes\n", 3, "expected true or false, got 'yes'"},
      // [weights]
      {"[book]\n[weights]\nbend3d = -1\n", 3,
       "'bend3d' in [weights]: expected a number in 0..10000000"},
      {"[book]\n[weights]\niso3d = 1.1e7\n", 3, "expected a number in 0..10000000"},
      // [sheet]
      {"[sheet]\nclamp = x1\n", 2, "'clamp' in [sheet]: expected one of none, x0, got 'x1'"},
      {"[sheet]\nclamp_angle_deg = 90\n", 2, "expected a number in -89..89, got '90'"},
      {"[sheet]\nclamp_angle_deg = -89.5\n", 2, "expected a number in -89..89"},
      {"[sheet]\nwidth_mm = 10\n", 2, "'width_mm' in [sheet]: " + kMm},
      // [pages]
      {"[book]\n[pages]\npattern = /abs/%03d.png\n", 3,
       "'pattern' in [pages]: must be relative to the book folder, got '/abs/%03d.png'"},
      {"[book]\n[pages]\npattern = ../other/%d.png\n", 3, "may not leave the book folder"},
      {"[book]\n[pages]\npattern = a/../../%d.png\n", 3, "may not leave the book folder"},
      {"[book]\n[pages]\npattern = pages/page.png\n", 3, "needs exactly one %d"},
      {"[book]\n[pages]\npattern = %d-%d.png\n", 3, "needs exactly one %d"},
      {"[book]\n[pages]\npattern = %s.png\n", 3, "only %d, %0Nd (N 1..9) and %% may follow"},
      {"[book]\n[pages]\npattern = %010d.png\n", 3, "only %d, %0Nd"},
      {"[book]\n[pages]\npattern = %d%\n", 3, "only %d, %0Nd"},
      {"[book]\n[pages]\nfirst = -1\n", 3, "'first' in [pages]: expected an integer in 0..1000000"},
      {"[book]\n[pages]\ncount = 0\n", 3, "'count' in [pages]: expected an integer in 1..10000"},
      {"[book]\n[pages]\nfill = white\n", 3, "'fill' in [pages]: expected one of error, blank"},
      {"[book]\n[pages]\nsize = 3\n", 3,
       "unknown key 'size' in [pages]; expected one of pattern, first, count, fill"},
      {"[book]\nleaves = 10\n[pages]\ncount = 21\n", 4,
       "count = 21 page images, but 10 leaves have 20 pages; raise leaves to 11"},
      {"[book]\nleaves = 10\n[pages]\ncount = 19\n", 4,
       "count = 19 page images, but 10 leaves have 20 pages; set leaves = 10, or fill = blank in "
       "[pages] to leave pages 20..20 blank"},
      {"[book]\n[pages]\ncount = 7\n[book]\n", 4, "duplicate section"},
      // Syntax errors come through with their line.
      {"[book]\nleaves 200\n", 2, "expected '[section]' or 'key = value'"},
      {"[book]\nleaves = 100\nleaves = 200\n", 3, "duplicate key 'leaves' in [book]"},
      {"[book]\nleaves = \x01\n", 2, "control character U+0001"},
      {"[book]\nleaves =\n", 2, "empty value"},
      {"paper = book\n[book]\n", 1, "outside any section"},
  };
  for (const BadScene& c : cases) {
    SCOPED_TRACE(c.text);
    expectInputError([&] { parseSceneText(c.text, "bad.ini"); }, "bad.ini", c.line, c.part);
  }
}

TEST(BookFile, LoadSceneFileUsesThePathInMessages) {
  const std::string dir = ::testing::TempDir();
  const std::string missing = dir + "/folio_no_such_book.ini";
  expectInputError([&] { loadSceneFile(missing); }, missing, 0, "cannot open");

  const std::string path = dir + "/folio_bad_book.ini";
  std::ofstream(path) << "[book]\n# comment\nleaves = -3\n";
  expectInputError([&] { loadSceneFile(path); }, path, 3, "expected an integer in 1..5000");
  std::filesystem::remove(path);
}

// The fuzz seeds say what they are: valid_* parse, invalid_* are rejected.
TEST(BookFile, FuzzCorpusSeedsAreWhatTheirNamesSay) {
  int seen = 0;
  for (const auto& f :
       std::filesystem::directory_iterator(FOLIO_SOURCE_DIR "/tests/fuzz/corpus/fuzz_book_file")) {
    const std::string name = f.path().filename().string();
    SCOPED_TRACE(name);
    if (name.starts_with("valid_")) {
      EXPECT_NO_THROW(loadSceneFile(f.path().string()));
      ++seen;
    } else if (name.starts_with("invalid_")) {
      EXPECT_THROW(loadSceneFile(f.path().string()), InputError);
      ++seen;
    }
  }
  EXPECT_GE(seen, 4);
}

}  // namespace
}  // namespace folio::book
