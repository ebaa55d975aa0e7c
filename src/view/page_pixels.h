#pragma once
// How many screen pixels a page covers at rest through a book camera: what page images
// (folio-pack) and page textures (the renderer's cache) are sized by, so that neither is
// magnified on screen at rest.
#include <optional>

#include "view/camera.h"

namespace folio::view {

struct PagePixels {
  float width = 0.0f;   // binding to fore-edge, through the page's middle
  float height = 0.0f;  // head to tail, through the page's middle
};

// The right page (X in [0, hw], Z in [0, H], on the table) through cam on a screen_w x screen_h
// screen.
PagePixels pageOnScreen(const Camera& cam, float book_half_width, float page_height, int screen_w,
                        int screen_h);

// The cameras the renderer's page textures are sized for (render/renderer.h,
// pageTextureExtent): the largest page on screen through these.
inline constexpr CameraView kTextureViews[] = {CameraView::Spread, CameraView::Reading};

// The same through Camera::forBook(view, ...) for that screen.
PagePixels pageOnScreen(CameraView view, float book_half_width, float page_height, int screen_w,
                        int screen_h);

// The largest page on screen (each side on its own) through kTextureViews and, if given, the
// camera on screen: the size of the renderer's page textures where the driver takes any size
// (before its memory budget, render/renderer.h).
PagePixels texturePageOnScreen(float book_half_width, float page_height, int screen_w, int screen_h,
                               std::optional<CameraView> on_screen = std::nullopt);

}  // namespace folio::view
