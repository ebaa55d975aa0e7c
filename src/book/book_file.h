#pragma once
// Reads a book/scene file (INI-like: sections, key = value, # comments) into a SceneSpec.
// Every error throws folio::InputError naming file:line.
//
// Sections and keys (every key is optional and defaults to book_spec.h; exactly one of [book]
// or [sheet] must be present):
//   [book]    leaves 1..5000, width_mm 20..1000, height_mm 20..1000 (height/width 0.3..3),
//             open_at_leaf 0..leaves (default leaves / 2), paper = copy|book|art|seed,
//             direction = ltr|rtl (default ltr; rtl: binding on the right, for manga, Arabic,
//             Hebrew; folio shows it mirrored, see book_spec.h)
//   [sheet]   width_mm 20..1000 (along X from the clamp), height_mm 20..1000, clamp = none|x0,
//             clamp_angle_deg -89..89, paper; a validation scene, takes no [cover] or [binding]
//   [paper]   grammage_gsm 20..2000, bending_stiffness_mNm 0.001..100000, thickness_um 20..5000,
//             opacity 0.3..1 (ISO 2471: how much of the verso shows through, 1 - opacity; copy
//             0.93, book 0.90, art 0.97) (override the preset's values)
//   [cover]   type = none|soft|hard (its defaults, see coverDefaults), then thickness_mm
//             0.05..10, grammage_gsm 20..2000, bending_stiffness_mNm 0.001..100000 (soft/hard only)
//   [binding] glue 0..1000 (multiplier of the preset's glue)
//   [sim]     grid (one of kBuiltInGrids, e.g. 11x8), midline_nodes 5..63, dt 0.0005..0.2,
//             newton_iterations 1..50, precision = float|double, constraint_hessian = true|false,
//             contact = auto|project|step (book_spec.h: the contacts after or inside the step)
//   [weights] bend3d, bend2d, glue, iso3d, pos: 0..1e7 (override the seed's weights)
//   [pages]   (books only: the page images of a book folder, see book_folder.h)
//             pattern = pages/%03d.png (default; relative to the folder, no '..', one %d or
//             %0Nd with N 1..9, %% for a '%'), first 0..1000000 (file number of the first image,
//             default 1), count 1..10000 (default 2 * leaves), fill = error|blank (default error).
//             count may not exceed 2 * leaves (images no page can show); fewer images than pages
//             is an error unless fill = blank, which leaves the pages after the last image blank
//             (e.g. an odd page count: the last verso blank).
#include <string>
#include <string_view>

#include "book/book_spec.h"

namespace folio::book {

// Parses text that came from `source_name` (used in messages). Applies the paper preset first,
// then the [paper] overrides, then validates ranges. Throws InputError on any problem.
SceneSpec parseSceneText(std::string_view text, const std::string& source_name);

// Reads and parses a file; a missing or unreadable file is an InputError too.
SceneSpec loadSceneFile(const std::string& path);

// The file name of page image number n for a [pages] pattern: "pages/%03d.png", 7 ->
// "pages/007.png". The pattern must be one parseSceneText accepted.
std::string formatPagePath(const std::string& pattern, int n);

// Paper presets by name: copy, book, art, seed. Returns false for an unknown name.
bool paperPreset(std::string_view name, PaperSpec& out);

// The values a [cover] of this type starts from: soft 0.3 mm, 250 g/m^2, 8 mN*m;
// hard 2.0 mm, 1200 g/m^2, 2000 mN*m; none all zero.
CoverSpec coverDefaults(CoverType type);

}  // namespace folio::book
