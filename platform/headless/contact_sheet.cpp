#include "platform/headless/contact_sheet.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace folio::platform {

Image contactSheet(const std::vector<Image>& frames, int columns, int thumb_width, int gap) {
  if (frames.empty()) return {};
  const Image& first = frames.front();
  for (const Image& f : frames)
    if (f.width != first.width || f.height != first.height || f.channels != first.channels)
      throw std::invalid_argument("contact sheet: frames differ in size or channels");
  columns = std::clamp(columns, 1, int(frames.size()));
  thumb_width = std::max(1, thumb_width);
  const int thumb_height = std::max(1, int(double(thumb_width) * first.height / first.width + 0.5));
  const int rows = (int(frames.size()) + columns - 1) / columns;
  Image sheet;
  sheet.channels = first.channels;
  sheet.width = gap + columns * (thumb_width + gap);
  sheet.height = gap + rows * (thumb_height + gap);
  sheet.pixels.assign(std::size_t(sheet.width) * sheet.height * sheet.channels, 40);
  if (sheet.channels == 4)  // opaque gaps
    for (std::size_t i = 3; i < sheet.pixels.size(); i += 4) sheet.pixels[i] = 255;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Image thumb = resized(frames[k], thumb_width, thumb_height);
    const int x0 = gap + int(k % columns) * (thumb_width + gap);
    const int y0 = gap + int(k / columns) * (thumb_height + gap);
    const std::size_t row_bytes = std::size_t(thumb_width) * thumb.channels;
    for (int y = 0; y < thumb_height; ++y)
      std::memcpy(&sheet.pixels[(std::size_t(y0 + y) * sheet.width + x0) * sheet.channels],
                  &thumb.pixels[std::size_t(y) * row_bytes], row_bytes);
  }
  return sheet;
}

std::vector<int> contactSheetPicks(int total, int count) {
  std::vector<int> picks;
  if (total <= 0 || count <= 0) return picks;
  count = std::min(count, total);
  for (int i = 0; i < count; ++i)
    picks.push_back(count == 1 ? 0 : int((long long)i * (total - 1) / (count - 1)));
  return picks;
}

}  // namespace folio::platform
