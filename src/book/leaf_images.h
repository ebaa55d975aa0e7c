#pragma once
// Which page image shows on which surface of the book: the one place the leaf -> image numbering
// lives (the mesh labels its parts with it, the renderer prefetches with it, the reader may ask).
//
// Leaves are numbered 0..N-1 from the front of the book; leaf k has recto = image 2k and
// verso = image 2k+1 (a book folder holds 2N images, index = image number). With L leaves on
// the left block and an active page of n leaves (leaves L..L+n-1):
//  - the left block's top shows the verso of leaf L-1: image 2L-1 (none when L = 0);
//  - the active page's front (the side facing up while it lies on the right block) shows the
//    recto of its first leaf, image 2L; its back the verso of its last leaf, image 2(L+n)-1;
//  - the right block's top shows the recto of its top leaf: image 2(L+n), 2L without an active
//    page (none when the right block is empty, L+n = N).
// -1 means "no image": the surface does not exist.
//
// Finger bookmarking and a long press change the grip one leaf at a time: the leaf that joins
// or leaves it is the grip's leaf next to the block it came from (gripChangeLeaf), the one shown
// travelling between the block and the hand.
#include <array>

namespace folio::book {

constexpr int rectoImage(int leaf) { return 2 * leaf; }
constexpr int versoImage(int leaf) { return 2 * leaf + 1; }
// The other side of the same leaf (recto <-> verso); -1 for -1.
constexpr int otherSideImage(int image) { return image < 0 ? -1 : image ^ 1; }

struct LeafImages {
  int page_front = -1;  // active page, side facing up on the right block
  int page_back = -1;   // active page, other side
  int left_top = -1;    // left block's top leaf
  int right_top = -1;   // right block's top leaf
  int held = 0;         // leaves in the active page (0 without one)
  // Images a turn shows next, to have ready before it starts: forward, the verso of the right
  // block's top leaf and the recto under it; back, the recto of the left block's top leaf and
  // the verso under it. -1 where there is no such leaf.
  std::array<int, 4> ahead{-1, -1, -1, -1};
};

// The images of a book of total_leaves leaves with left_leaves on the left and, when
// has_active_page, an active page of active_leaves (at least 1 is assumed: a page in the hand
// always holds a leaf). Counts out of range are not corrected: the numbers follow the rule above.
LeafImages leafImages(int left_leaves, int active_leaves, int total_leaves, bool has_active_page);

// The leaf of a grip of `grip` leaves (leaves left_leaves .. left_leaves + grip - 1) that lies
// against the block the grip came from: its last leaf when taken from the right block, its first
// when taken from the left one.
constexpr int gripEdgeLeaf(int left_leaves, int grip, bool from_left) {
  return from_left ? left_leaves : left_leaves + (grip > 1 ? grip : 1) - 1;
}

// A leaf that moves between the grip and its block, with its two images (-1: none).
struct TransitImages {
  int leaf = -1;
  int recto = -1;  // the side facing up while the leaf lies on the right block
  int verso = -1;
};

// The leaf that leaves or joins the grip when it changes from grip_before to grip_after leaves
// (both >= 1), left_leaves_after being the left block's leaves after the change (taking leaves
// from the left block shrinks it, giving them back grows it): the edge leaf of the larger grip.
// A change of several leaves at once gives the deepest of them (nearest the block). leaf = -1
// when nothing changed or the leaf would lie outside a book of total_leaves leaves.
TransitImages gripChangeLeaf(int left_leaves_after, int grip_before, int grip_after, bool from_left,
                             int total_leaves);

}  // namespace folio::book
