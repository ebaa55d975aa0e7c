#pragma once
// The sample book's pictures, drawn procedurally into a box of a Canvas (no image files).
#include <string>

#include "tools/typeset/canvas.h"

namespace folio::typeset {

struct Box {
  double x = 0, y = 0, w = 0, h = 0;
};

// Draws figure `spec` into box; false for an unknown one. spec is a name, or name:T for the dog
// at turn fraction T in 0..1 (default 0.22). Names: dog (a turning page as a
// discrete orthogonal geodesic net), elastica (clamped heavy sheets at five loads), turn (side
// view of one page turning over the binding), eink (16 grays, a ramp, the ramp dithered to
// black and white), book (an open book seen from above the reader's eyes).
bool drawFigure(Canvas& c, const std::string& spec, Box box);
// Whether drawFigure knows spec (checked when the markup is read, before any page is drawn).
bool isFigure(const std::string& spec);

// The flip-book corner: a small page turned by fraction t in 0..1 of the way over.
void drawFlipCorner(Canvas& c, Box box, double t);

}  // namespace folio::typeset
