#include "book/leaf_images.h"

#include <algorithm>

namespace folio::book {

LeafImages leafImages(int left_leaves, int active_leaves, int total_leaves, bool has_active_page) {
  const int L = left_leaves;
  const int n = has_active_page ? std::max(active_leaves, 1) : 0;
  const int images = 2 * total_leaves;
  auto image = [&](int i) { return i >= 0 && i < images ? i : -1; };
  LeafImages r;
  r.held = n;
  if (has_active_page) {
    r.page_front = rectoImage(L);
    r.page_back = versoImage(L + n - 1);
  }
  r.left_top = L > 0 ? versoImage(L - 1) : -1;
  r.right_top = L + n < total_leaves ? rectoImage(L + n) : -1;
  r.ahead = {image(versoImage(L + n)), image(rectoImage(L + n + 1)), image(rectoImage(L - 1)),
             image(versoImage(L - 2))};
  return r;
}

TransitImages gripChangeLeaf(int left_leaves_after, int grip_before, int grip_after, bool from_left,
                             int total_leaves) {
  TransitImages r;
  if (grip_before == grip_after || grip_before < 1 || grip_after < 1) return r;
  const int larger = std::max(grip_before, grip_after);
  // The left block's leaves while the larger grip was (or is) in the hand: a grip given back to
  // the left block made it grow by the difference.
  const int left = left_leaves_after - (from_left ? std::max(0, grip_before - grip_after) : 0);
  const int leaf = gripEdgeLeaf(left, larger, from_left);
  if (leaf < 0 || leaf >= total_leaves) return r;
  r.leaf = leaf;
  r.recto = rectoImage(leaf);
  r.verso = versoImage(leaf);
  return r;
}

}  // namespace folio::book
