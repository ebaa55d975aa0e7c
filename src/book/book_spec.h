#pragma once
// A book (or a validation sheet) as described by its book file, resolved to physical units.
// Parsing and presets live in book_file.h; the simulation turns a SceneSpec into nodes.
#include <optional>
#include <string>

namespace folio::book {

enum class CoverType { None, Soft, Hard };
// Reading direction: Rtl books (manga, Arabic, Hebrew) bind on the right and turn toward it.
// The simulation stays left to right; folio shows an Rtl book through a mirrored camera
// (view/camera.h: setMirrored), the leaf counts and the saved position in reading order.
enum class Direction { Ltr, Rtl };
enum class Precision { Float, Double };
// Where the page meets the table and the blocks: pushed out after the step (the seed's cheap 2D
// collisions, right for one Newton iteration), or as a stiff one-sided potential inside the step
// (needed when Newton runs to convergence: there the projection after it compresses the page
// 15 %); auto is the projection at one iteration and the step's contacts at more.
enum class Contact { Auto, Project, Step };
enum class Clamp { None, X0 };

struct PaperSpec {
  std::string preset = "copy";        // copy | book | art | seed
  double grammage_gsm = 80.0;         // g/m^2
  double bending_stiffness_mNm = 0.33;  // bending stiffness per unit width, mN*m
  double thickness_um = 100.0;        // one leaf
  // ISO 2471 opacity of one leaf: its reflectance over black / over a pad of the same paper.
  // The renderer's show-through (render/show_through.h) comes from it; per preset, [paper] opacity.
  double opacity = 0.93;
};

struct CoverSpec {
  CoverType type = CoverType::None;
  double thickness_mm = 0.0;
  double grammage_gsm = 0.0;
  double bending_stiffness_mNm = 0.0;
};

// The seed's dimensionless weights (Wolf et al. 2021, Sec. 5). Only used as given when the paper
// preset is "seed" or when a [weights] section overrides one of them.
struct SeedWeights {
  double bend3d = 120.0;
  double bend2d = 200.0;
  double glue = 600.0;
  double iso3d = 4000.0;
  double pos = 400.0;
};

struct WeightOverrides {
  std::optional<double> bend3d, bend2d, glue, iso3d, pos;
  bool any() const { return bend3d || bend2d || glue || iso3d || pos; }
};

struct SimSpec {
  int grid_x = 11;             // quads across the page (from the binding or clamped edge)
  int grid_y = 8;              // quads along the binding
  int midline_nodes = 15;      // nodes of the two blocks' midline polyline, binding edge in the middle
  double dt = 1.0 / 60.0;      // s
  int newton_iterations = 1;   // 1..50
  bool constraint_hessian = false;
  Precision precision = Precision::Float;
  Contact contact = Contact::Auto;
};

struct BookPart {
  int leaves = 200;
  double width_mm = 148.0;     // along X, binding to fore-edge
  double height_mm = 210.0;    // along Z, along the binding
  int open_at_leaf = 100;      // leaves in the left block
  Direction direction = Direction::Ltr;
};

struct SheetPart {
  double width_mm = 148.0;     // along X, from the clamped edge
  double height_mm = 210.0;    // along Z
  Clamp clamp = Clamp::X0;
  double clamp_angle_deg = 0.0;  // 0 = horizontal, positive up
};

// Where a book folder's page images are (book_folder.h): image number i (0-based; leaf k's
// recto is 2k, its verso 2k + 1) is the file formatPagePath(pattern, first + i) in the folder.
struct PagesSpec {
  std::string pattern = "pages/%03d.png";  // relative, one %d (optionally %0Nd); %% is a '%'
  int first = 1;                           // file number of image 0
  int count = 0;                           // images; 2 * leaves unless the file says otherwise
  bool fill_blank = false;                 // count < 2 * leaves: the pages after them are blank
};

struct SceneSpec {
  std::string source;            // the file it came from, for messages
  std::optional<BookPart> book;  // exactly one of book / sheet is set
  std::optional<SheetPart> sheet;
  PaperSpec paper;
  CoverSpec cover;
  double glue = 1.0;             // multiplier of the preset's glue
  SimSpec sim;
  SeedWeights seed_weights;      // seed values with [weights] overrides applied
  WeightOverrides overrides;     // which of them the file set
  std::optional<PagesSpec> pages;  // books only, when the file has a [pages] section
};

// Grid sizes folio is built with (compile-time page templates).
inline constexpr int kBuiltInGrids[][2] = {{5, 4}, {8, 6}, {11, 8}, {16, 12}, {22, 16}};

}  // namespace folio::book
