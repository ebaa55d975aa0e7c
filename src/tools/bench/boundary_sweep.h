#pragma once
// The stability boundary: the sample turn, then rest, with one knob pushed at a time (time step,
// all weights, paper mass), in float and double; a row per run says whether it stayed stable.
#include <string>
#include <vector>

#include "book/book_file.h"
#include "input/touch_event.h"

namespace folio::bench {

struct BoundaryRow {
  std::string precision, knob;
  double value = 0;
  bool stable = false;
  double residual_max = 0, stretch_max = 0, rest_s = -1;
  long nonfinite = 0;
};

// Stable = no non-finite step, constraint residual < 0.2 after the page's first 3 steps, stretch
// < 0.5, back at rest within 8 s of the last event, no leaf lost. A line per run on stderr.
std::vector<BoundaryRow> boundarySweep(const book::SceneSpec& base,
                                       const std::vector<input::TouchEvent>& turn, float aspect,
                                       bool tiny);

}  // namespace folio::bench
