#pragma once
// A contact sheet: frames shrunk to thumbnails and laid out in a grid in one image (for docs).
#include <vector>

#include "image/image.h"

namespace folio::platform {

// Frames in reading order (all with the same size and channels); columns >= 1; a thin dark gap of
// `gap` pixels separates the cells. thumb_width: width of a cell (height keeps the frames' aspect).
// Empty input gives an empty image.
Image contactSheet(const std::vector<Image>& frames, int columns, int thumb_width, int gap = 4);

// Picks `count` frame indices spread evenly over [0, total) including the first and the last.
std::vector<int> contactSheetPicks(int total, int count);

}  // namespace folio::platform
