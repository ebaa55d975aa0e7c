#pragma once
// Show-through: how much of a leaf's other side, and of the leaf below, a page shows. The seed's
// Eq. 15-17 split the light entering a leaf (after Fresnel) into k_d, diffusely reflected on
// its side, and k_t, through to the other side, with e^{-alpha t} the part that gets through.
// We take that part from the paper's ISO 2471 opacity O = R0 / R_inf (the leaf's reflectance
// over black over its reflectance on a pad of the same paper), with no absorption in the paper
// mass (the seed's k_d + k_t = 1 - F): one leaf lets T = 1 - O through, n leaves T^n.
//
// At rest on a block the light that got through crosses the verso's print (linear albedo a_v at
// the same point of the leaf: its image mirrored) and comes back from the leaves below, the pad
// of the opacity measurement, so the leaf's diffuse weight is O + T a_v: 1 on white, O where the
// verso is black. Show-through strength, 1 - (weight over a black verso) / (over a white one),
// is therefore 1 - O: 0.10 for book paper (O 0.90), 0.07 copy (0.93), 0.03 art (0.97).
//
// The leaf below is the pad: it gives back its paper's whiteness, never its print. Its print
// could darken the page by at most T a_v (light that went through this leaf and its verso's ink,
// twice), no more than 1 - O; the renderer leaves that out, so a page never samples another
// leaf's image and the leaf below contributes 0.
//
// A page in the hand has the room behind it: diffuse weight 1 - T^n on its side, T^n of the
// light on its other side comes through its print (Eq. 16); lying on a block it blends into the
// block's weight above (renderer's shaders.cpp), so a page put down looks as it did before.
#include <algorithm>
#include <cmath>

namespace folio::render {

struct ShowThrough {
  float diffuse = 1.0f;   // k_d / (1 - F): reflected on this side
  float transmit = 0.0f;  // k_t / (1 - F) = e^{-alpha t}: through to the other side
};

// n >= 1 leaves of paper of this opacity (clamped to [0, 1]).
inline ShowThrough showThrough(double opacity, int leaves) {
  const double o = std::fmin(1.0, std::fmax(0.0, opacity));
  const double t = std::pow(1.0 - o, std::max(1, leaves));
  return {float(1.0 - t), float(t)};
}

}  // namespace folio::render
