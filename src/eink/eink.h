#pragma once
// E-ink output: what to draw and commit each frame (the update policy), ordered dithering to the
// panel's 2 or 16 grays (a GLSL ES 1.00 snippet for the renderer's last pass plus the CPU reference
// the tests use), and damage-rectangle arithmetic (a world box seen through the camera -> pixels).
// Portable: no GL, DRM or Linux headers. Behind the choices: waveforms A2 (~120 ms, 2 levels) and
// GC16 (~450 ms, 16 grays, flashing); drivers such as rockchip-ebc update only inside FB_DAMAGE_CLIPS.
//
// The frame loop, with an e-ink panel:
//   eink::UpdatePolicy policy(options);                   // once, at start-up
//   each frame: eink::FrameInput in{moved, damage, turn_completed, refresh_requested};
//               eink::Update u = policy.next(in);
//               if (!u.draw) sleep until input;            // nothing changes: nothing drawn
//               else { scissor u.region; last pass dithers to u.levels; display.present(&u.region); }
#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "core/rect.h"

namespace folio::eink {

// ---------------------------------------------------------------------------------------------
// Update policy

// Gray levels of a frame's last pass: 2 (the panel's fast black/white mode) or 16 (full fidelity;
// the 16 grays are the multiples of 17 in 8 bits).
enum class Levels : int { kMono = 2, kGray16 = 16 };

struct PolicyOptions {
  int width = 0, height = 0;         // display pixels; > 0
  int full_refresh_every = 6;        // page turns between flashing full refreshes; 0 = only on request
  bool animate = true;               // false: a turn draws nothing while moving, then its result
  int fast_frame_every = 1;          // while moving, draw every k-th frame (>= 1; panel ~120 ms/A2)
  Levels rest_levels = Levels::kGray16;  // levels of the update at rest (kMono for a 2-level mode)
};

// What the caller knows about one frame (one call of UpdatePolicy::next per rendered-or-not frame).
struct FrameInput {
  bool moving = false;           // something (a page, the camera) moved during this frame
  Rect damage;                   // pixels that changed this frame (see damageRect); may be empty
  bool turn_completed = false;   // a page turn finished (landed on a block) during this frame
  bool refresh_requested = false;  // the user asked for a full refresh ("refresh now")
};

enum class UpdateKind {
  kNone,         // draw nothing, commit nothing (the panel keeps what it shows)
  kFast,         // a moving frame: 2 levels, only `region`
  kRest,         // motion ended (or a still change): rest_levels, the union of all that moved
  kFullRefresh,  // the whole display at rest_levels, flashing: clears ghosting. Over KMS this is a
                 // commit damaging the whole plane; the panel driver picks the (flashing) waveform.
};

struct Update {
  UpdateKind kind = UpdateKind::kNone;
  bool draw = false;             // kind != kNone
  Levels levels = Levels::kGray16;
  // Redraw (scissor) exactly this and commit it as the damage (FB_DAMAGE_CLIPS); the whole display
  // for kFullRefresh; empty for kNone. Always inside [0, width) x [0, height).
  Rect region;
};

// Per-frame decisions; allocation-free. Rules:
//  - the first frame is a full refresh, moving or not (the panel's content is unknown);
//  - while moving (and animate): kFast frames (every fast_frame_every-th) of this frame's damage
//    united with the previous drawn frame's (so what the mover left behind is cleared);
//    frames skipped in between add their damage to the next drawn one;
//  - while moving without animation: nothing is drawn;
//  - the first still frame after motion: one kRest update of the union of everything that moved
//    since the last rest update (and this frame's damage);
//  - a still frame with damage (e.g. a page image arrived): kRest of that damage;
//  - every full_refresh_every-th completed turn, and on refresh_requested, the next rest update is a
//    kFullRefresh instead (a request while moving waits until motion ends);
//  - otherwise kNone.
class UpdatePolicy {
 public:
  explicit UpdatePolicy(const PolicyOptions& options);  // throws std::invalid_argument on bad options

  Update next(const FrameInput& in);

  // A full refresh at the next still frame (same as FrameInput::refresh_requested).
  void requestRefresh() { refresh_pending_ = true; }
  int turnsSinceFullRefresh() const { return turns_since_refresh_; }
  const PolicyOptions& options() const { return options_; }

 private:
  Update make(UpdateKind kind, Levels levels, const Rect& region) const;

  PolicyOptions options_;
  Rect screen_;
  Rect moved_since_rest_;   // union of all damage since the last rest update
  Rect pending_fast_;       // damage of skipped moving frames not yet drawn
  Rect last_fast_;          // region of the last kFast frame (cleared by the next one)
  int moving_frames_ = 0;   // frames of the current motion
  int turns_since_refresh_ = 0;
  bool first_ = true;            // the first frame is a full refresh, moving or not
  bool refresh_pending_ = false;
  bool was_moving_ = false;
};

// ---------------------------------------------------------------------------------------------
// Ordered dithering (8x8 Bayer)

// Bayer index matrix, row-major, top row first: a permutation of 0..63.
const std::array<std::uint8_t, 64>& bayer8x8();

// The threshold texture for the GLSL snippet: 8x8 GL_LUMINANCE bytes, row-major, row 0 = pixel rows
// 0, 8, 16, ... from the top. byte = 4 * index + 2; the snippet uses thresholds (byte - 0.5) / 255,
// in (0, 1), never making gray * (levels - 1) + threshold an integer for an 8-bit gray.
// Upload with GL_NEAREST filtering and GL_REPEAT wrapping (8 is a power of two: fine in ES 2.0).
const std::array<std::uint8_t, 64>& ditherThresholdTexture();

// One pixel, exactly what the snippet computes: gray in [0, 1] (values outside are clamped),
// (x, y) from the top-left; returns the output byte: k * 255 / (levels - 1), e.g. 17 k for 16 levels.
std::uint8_t ditherPixel(float gray, int x, int y, Levels levels);

// A whole 8-bit gray image (stride in bytes >= width); in and out may be the same buffer.
void ditherImage(const std::uint8_t* in, int width, int height, int stride, Levels levels,
                 std::uint8_t* out, int out_stride);

// GLSL ES 1.00 fragment-shader source to paste before the last pass's main(): declares
//   uniform sampler2D u_folio_dither;   // the threshold texture above (highp where available)
//   uniform float u_folio_levels;       // 2.0 or 16.0
//   float folio_luma(vec3 srgb);        // Rec. 709 weights on the encoded values
//   float folio_dither(float gray, vec2 pixel);  // pixel = top-left-origin pixel center:
//       vec2(gl_FragCoord.x, framebuffer_height - gl_FragCoord.y)
// and returns the quantized gray (k / (levels - 1)); write it to all three channels. With a highp
// gray (GL_FRAGMENT_PRECISION_HIGH) the result equals ditherPixel exactly; fp16 may differ at ties.
// No integer or bit operations; float math and one texture lookup only.
const char* ditherGlsl();

// ---------------------------------------------------------------------------------------------
// Damage rectangles

struct DamageOptions {
  int margin = 2;  // pixels added on every side (antialiasing, shadows' soft edge)
  int align = 1;   // grow outwards to multiples of this (>= 1; e.g. 8 keeps the dither tile phase)
};

// Pixel rectangle (top-left origin, y down) covering the world box [lo, hi] seen through view_proj
// (GL clip conventions, as view::Camera::viewProjection()), grown by the margin, aligned, and
// clipped to the display. A box reaching behind the camera (some corner w <= 0) covers the whole
// display (conservative). An empty box (lo > hi on some axis) gives an empty rectangle.
Rect damageRect(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, const Eigen::Matrix4f& view_proj,
                int width, int height, const DamageOptions& options = {});

// The pieces, for callers that unite damage in pixels first.
Rect grown(const Rect& r, int margin);                    // empty stays empty
Rect alignedOut(const Rect& r, int align);                // empty stays empty
Rect clippedTo(const Rect& r, int width, int height);

}  // namespace folio::eink
