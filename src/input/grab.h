#pragma once
// Touch picking and drag targets for grabbing the active page (paper Sec. 3.3, "Positional
// objective", and Fig. 7). Pure geometry: no simulation state, no allocation.
//
// World frame as in view/camera.h: X across the book (left block X in [-W, 0], right block
// X in [0, W], binding at X = 0), Y up, Z along the binding, pages span Z in [0, H].
#include <Eigen/Core>

#include "view/camera.h"

namespace folio::input {

// The book seen from above: page width W, page height H and the (approximately flat) heights of
// the top surfaces of the two page blocks.
struct BookFootprint {
  float page_width = 0.0f;   // W: each block spans |X| in [0, W]
  float page_height = 0.0f;  // H: pages span Z in [0, H]
  float left_top_y = 0.0f;   // Y of the left block's top surface
  float right_top_y = 0.0f;  // Y of the right block's top surface
};

enum class BlockSide { None, Left, Right };

// How far past a block's outer edges (fore-edge, head, tail) a touch still lands on it: a
// fingertip is 15-20 mm wide and the panel reports the centre of its contact, so a finger centred
// this far outside the paper still covers the edge a reader takes a page by (a corner grab).
constexpr float kFingerReach = 0.010f;  // m

// Intersects the ray with the plane Y = left_top_y over X in [-W - reach, 0], Z in
// [-reach, H + reach] and with the plane Y = right_top_y over X in [0, W + reach], Z in
// [-reach, H + reach] (edges inclusive; the binding edge gets no reach, the blocks meet there);
// only hits in front of the ray origin count. If both are hit (possible near the binding when the
// heights differ), the nearer one along the ray wins. None if the ray misses both or any input is
// non-finite. The side faces of the blocks are not considered.
BlockSide pickBlock(const view::Ray& ray, const BookFootprint& book, float reach = 0.0f);

// Nodes of the active page, index i * (ny + 1) + j with i = 0..nx across from the binding and
// j = 0..ny along it. Finds the node closest to the ray (perpendicular distance to the half-line
// in front of the origin; ties go to the lower index; non-finite nodes are skipped), then moves
// it one row in from the page border by clamping i to [1, nx - 1] and j to [1, ny - 1] (the
// paper avoids positional constraints on the DOG boundary). Returns the index of that node,
// or -1 if nodes is null, nx < 2, ny < 2, the ray is non-finite or no node is finite.
int pickPageNode(const view::Ray& ray, const Eigen::Vector3f* nodes, int nx, int ny);

// A point of the page: the cell from node `node` = (i, j) to (i + 1, j + 1) and the bilinear
// coordinates a (across), b (along the binding) in [0, 1] inside it (Simulation::setGrabPoint).
struct PagePoint {
  int node = -1;
  float a = 0.0f, b = 0.0f;
};

// How far in from the border the held point stays, as a fraction of the page (width, height):
// one cell of the default 11x8 grid, so every grid holds the same point for the same touch (a
// finer grid's node row one cell in is nearer the edge), and never less than one cell.
constexpr float kHeldMarginAcross = 1.0f / 11.0f;
constexpr float kHeldMarginAlong = 1.0f / 8.0f;

// The point of the page under the ray: the front-most hit of the ray with the cells around the
// node pickPageNode's search finds nearest (each cell as its two triangles), in grid coordinates
// (u, v) = (i + a, j + b), clamped to [m, n - m] with m = max(1, n * kHeldMargin*) and given as
// the cell of interior corners holding it. A ray that misses those cells holds the nearest point
// of the same clamped range to that node. node -1 as pickPageNode; nx, ny < 3: pickPageNode's
// node itself (a = b = 0).
PagePoint pickPagePoint(const view::Ray& ray, const Eigen::Vector3f* nodes, int nx, int ny);

// Tent over the book onto which drag targets are projected (Fig. 7, dotted gray line):
// tent(x) = base_height + (apex_height - base_height) * max(0, 1 - |x| / half_span).
// Heights are absolute world Y.
struct TentParams {
  float apex_height = 0.0f;  // Y over the binding (x = 0)
  float half_span = 0.0f;    // |x| at which the tent reaches base_height
  float base_height = 0.0f;  // Y for |x| >= half_span
};

// Apex 0.6 * W above the higher block top, over the binding; falls linearly to
// base_height = higher block top + 5 mm at |x| = W.
TentParams defaultTent(const BookFootprint& book);

// tent(x) as defined above (half_span <= 0 is treated as a step: apex at x = 0 only).
float tentHeight(const TentParams& tent, float x);

// Target position for the grabbed node while the finger is at the screen point the ray goes
// through:
//  1. p~ = intersection of the ray with the plane through grab_origin with normal
//     camera_forward; if the ray is parallel to that plane or the intersection is behind the
//     ray origin, p~ = the point of the ray (t >= 0) closest to grab_origin;
//  1b. p~.x = grab_origin.x + x_gain * (p~.x - grab_origin.x): the page view (x_gain 2) lets a
//     swipe across the screen, which shows one page, carry the page across the whole book;
//  2. p~ is moved over the book: X clamped to [-W, W], Z clamped to [0, H];
//  3. projected onto the tent: Y = tentHeight(tent, X).
// The arithmetic is done in double, so any finite input (even huge or nearly parallel rays,
// a non-unit or zero ray direction, a zero camera_forward) gives a finite result on the tent
// inside the footprint. If any input (ray, grab_origin, camera_forward, book, tent) contains
// NaN or infinity, the function returns grab_origin unchanged (the target does not move; a
// non-finite grab_origin is then returned as is).
Eigen::Vector3f dragTarget(const view::Ray& ray, const Eigen::Vector3f& grab_origin,
                           const Eigen::Vector3f& camera_forward, const BookFootprint& book,
                           const TentParams& tent, float x_gain = 1.0f);

// target pulled toward anchor until it is at most reach from it (unchanged if already within,
// or if anything is non-finite or reach < 0): a finger cannot pull a point of paper farther from
// the binding than the paper reaches; pulled farther, the sheet shears and swings out of the
// book's footprint (a corner dragged to the far corner of the screen).
Eigen::Vector3f clampToReach(const Eigen::Vector3f& target, const Eigen::Vector3f& anchor, float reach);

}  // namespace folio::input
