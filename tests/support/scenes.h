#pragma once
// Scenes and scripted hands shared by the simulation tests.
#include <cmath>
#include <string>

#include "book/book_file.h"
#include "sim/params.h"

namespace folio::test {

// The reference paperback the simulation tests are tuned on: the sample book as it was for
// issue 2 (200 leaves of "book" paper, A5, opened at 100, soft cover, 11x8 float). Kept here
// as text since assets/sample/book.ini became the 24-leaf manual with page images (issue 4);
// that file has its own tests (test_book_file, page_turns.sh, test_frame_alloc).
inline constexpr const char* kReferencePaperback =
    "[book]\nleaves = 200\nwidth_mm = 148\nheight_mm = 210\nopen_at_leaf = 100\npaper = book\n"
    "[cover]\ntype = soft\n"
    "[sim]\ngrid = 11x8\nmidline_nodes = 15\ndt = 0.0166667\nnewton_iterations = 1\n"
    "precision = float\n";

inline sim::SimParams sampleBook() {
  return sim::deriveParams(book::parseSceneText(kReferencePaperback, "reference-paperback.ini"));
}

inline sim::SimParams sceneFromText(const std::string& text) {
  return sim::deriveParams(book::parseSceneText(text, "test-scene.ini"));
}

#ifdef FOLIO_SOURCE_DIR
// The bundled sample book (assets/sample/book.ini, 24 leaves) read as folio reads it.
inline sim::SimParams sampleBookFile() {
  return sim::deriveParams(book::loadSceneFile(FOLIO_SOURCE_DIR "/assets/sample/book.ini"));
}
#endif

// The reference paperback with another leaf count, opened in the middle (the file's default):
// the book file's range is 1..5000 leaves.
inline sim::SimParams paperbackWithLeaves(int leaves) {
  return sceneFromText("[book]\nleaves = " + std::to_string(leaves) +
                       "\nwidth_mm = 148\nheight_mm = 210\npaper = book\n[cover]\ntype = soft\n"
                       "[sim]\ngrid = 11x8\nmidline_nodes = 15\ndt = 0.0166667\n"
                       "newton_iterations = 1\nprecision = float\n");
}

// A hand that turns the page right to left: the grabbed node follows an arc over the binding,
// s in [0, 1] from the right block (s = 0) to the left one (s = 1).
inline Eigen::Vector3d turnArc(const sim::SimParams& p, double s, double z) {
  constexpr double kPi = 3.14159265358979323846;
  const double r = 0.85 * p.width;
  return {r * std::cos(kPi * s), 0.01 + 0.6 * r * std::sin(kPi * s), z};
}

}  // namespace folio::test
