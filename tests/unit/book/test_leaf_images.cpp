// Leaf -> page image numbering (src/book/leaf_images.h): the surfaces of a book at rest and with
// a page in the hand, at both ends of the book, with a stack in the hand, and a one-leaf book.
#include "book/leaf_images.h"

#include <gtest/gtest.h>

#include <array>
#include <set>

namespace folio::book {
namespace {

using Ahead = std::array<int, 4>;

TEST(LeafImages, RectoAndVerso) {
  EXPECT_EQ(rectoImage(0), 0);
  EXPECT_EQ(versoImage(0), 1);
  EXPECT_EQ(rectoImage(5), 10);
  EXPECT_EQ(versoImage(5), 11);
}

TEST(LeafImages, ClosedAtTheFront) {  // L = 0
  const LeafImages r = leafImages(0, 0, 8, false);
  EXPECT_EQ(r.left_top, -1);
  EXPECT_EQ(r.right_top, 0);
  EXPECT_EQ(r.page_front, -1);
  EXPECT_EQ(r.page_back, -1);
  EXPECT_EQ(r.held, 0);
  EXPECT_EQ(r.ahead, (Ahead{1, 2, -1, -1}));
}

TEST(LeafImages, FirstLeafInTheHand) {
  const LeafImages r = leafImages(0, 1, 8, true);
  EXPECT_EQ(r.left_top, -1);
  EXPECT_EQ(r.page_front, 0);
  EXPECT_EQ(r.page_back, 1);
  EXPECT_EQ(r.right_top, 2);
  EXPECT_EQ(r.held, 1);
  EXPECT_EQ(r.ahead, (Ahead{3, 4, -1, -1}));
}

TEST(LeafImages, OpenInTheMiddle) {
  const LeafImages r = leafImages(4, 0, 8, false);
  EXPECT_EQ(r.left_top, 7);
  EXPECT_EQ(r.right_top, 8);
  EXPECT_EQ(r.ahead, (Ahead{9, 10, 6, 5}));
}

TEST(LeafImages, ClosedAtTheBack) {  // L = N
  const LeafImages r = leafImages(8, 0, 8, false);
  EXPECT_EQ(r.left_top, 15);
  EXPECT_EQ(r.right_top, -1);
  EXPECT_EQ(r.ahead, (Ahead{-1, -1, 14, 13}));
}

TEST(LeafImages, LastLeafInTheHand) {
  const LeafImages r = leafImages(7, 1, 8, true);
  EXPECT_EQ(r.left_top, 13);
  EXPECT_EQ(r.page_front, 14);
  EXPECT_EQ(r.page_back, 15);
  EXPECT_EQ(r.right_top, -1);
  EXPECT_EQ(r.ahead, (Ahead{-1, -1, 12, 11}));
}

TEST(LeafImages, AStackInTheHand) {  // n > 1: leaves 2, 3, 4
  const LeafImages r = leafImages(2, 3, 8, true);
  EXPECT_EQ(r.left_top, 3);
  EXPECT_EQ(r.page_front, 4);
  EXPECT_EQ(r.page_back, 9);  // verso of leaf 4
  EXPECT_EQ(r.right_top, 10);
  EXPECT_EQ(r.held, 3);
  EXPECT_EQ(r.ahead, (Ahead{11, 12, 2, 1}));
  // The whole right block lifted.
  const LeafImages all = leafImages(2, 6, 8, true);
  EXPECT_EQ(all.page_back, 15);
  EXPECT_EQ(all.right_top, -1);
  EXPECT_EQ(all.ahead, (Ahead{-1, -1, 2, 1}));
}

TEST(LeafImages, ActivePageHoldsAtLeastOneLeaf) {
  const LeafImages r = leafImages(3, 0, 8, true);
  EXPECT_EQ(r.held, 1);
  EXPECT_EQ(r.page_front, 6);
  EXPECT_EQ(r.page_back, 7);
  EXPECT_EQ(r.right_top, 8);
  // Without an active page its count is ignored.
  const LeafImages none = leafImages(3, 5, 8, false);
  EXPECT_EQ(none.held, 0);
  EXPECT_EQ(none.right_top, 6);
}

TEST(LeafImages, OneLeafBook) {  // N = 1
  const LeafImages front = leafImages(0, 0, 1, false);
  EXPECT_EQ(front.left_top, -1);
  EXPECT_EQ(front.right_top, 0);
  EXPECT_EQ(front.ahead, (Ahead{1, -1, -1, -1}));
  const LeafImages held = leafImages(0, 1, 1, true);
  EXPECT_EQ(held.page_front, 0);
  EXPECT_EQ(held.page_back, 1);
  EXPECT_EQ(held.left_top, -1);
  EXPECT_EQ(held.right_top, -1);
  EXPECT_EQ(held.ahead, (Ahead{-1, -1, -1, -1}));
  const LeafImages back = leafImages(1, 0, 1, false);
  EXPECT_EQ(back.left_top, 1);
  EXPECT_EQ(back.right_top, -1);
  EXPECT_EQ(back.ahead, (Ahead{-1, -1, 0, -1}));
}

TEST(LeafImages, EverySurfaceOfEveryStateIsConsistent) {
  for (int N = 1; N <= 6; ++N)
    for (int L = 0; L <= N; ++L)
      for (int n = 0; L + n <= N; ++n) {
        const bool active = n > 0;
        const LeafImages r = leafImages(L, n, N, active);
        const int shown[] = {r.left_top, r.page_front, r.page_back, r.right_top};
        std::set<int> distinct;
        for (int i : shown) {
          EXPECT_GE(i, -1);
          EXPECT_LT(i, 2 * N);
          if (i >= 0) distinct.insert(i);
        }
        // Facing surfaces are consecutive images: the left top's verso faces the next recto.
        const int facing_left = active ? r.page_front : r.right_top;
        if (r.left_top >= 0 && facing_left >= 0) {
          EXPECT_EQ(r.left_top + 1, facing_left);
        }
        if (active && r.right_top >= 0) {
          EXPECT_EQ(r.page_back + 1, r.right_top);
        }
        EXPECT_EQ(r.left_top >= 0, L > 0);
        EXPECT_EQ(r.right_top >= 0, L + n < N);
        // Prefetched images are never shown ones and never outside the book.
        for (int i : r.ahead) {
          EXPECT_LT(i, 2 * N);
          if (i >= 0) {
            EXPECT_EQ(distinct.count(i), 0u) << N << " " << L << " " << n;
          }
        }
      }
}

// Finger bookmarking from the right block: the grip (leaves L..L+n-1) gains or gives back its
// last leaf, the right block's top leaf before it was added; the left block does not change.
TEST(LeafImages, GripChangeFromTheRight) {
  EXPECT_EQ(gripEdgeLeaf(4, 1, false), 4);
  EXPECT_EQ(gripEdgeLeaf(4, 3, false), 6);
  // 1 -> 2 with L = 4: leaf 5 joins (it was the right block's top, showing image 10).
  const TransitImages add = gripChangeLeaf(4, 1, 2, false, 8);
  EXPECT_EQ(add.leaf, 5);
  EXPECT_EQ(add.recto, 10);
  EXPECT_EQ(add.verso, 11);
  EXPECT_EQ(add.recto, leafImages(4, 1, 8, true).right_top);
  EXPECT_EQ(add.verso, leafImages(4, 2, 8, true).page_back);
  // 3 -> 2: leaf 6 goes back and becomes the right block's top.
  const TransitImages back = gripChangeLeaf(4, 3, 2, false, 8);
  EXPECT_EQ(back.leaf, 6);
  EXPECT_EQ(back.recto, leafImages(4, 2, 8, true).right_top);
  EXPECT_EQ(back.verso, leafImages(4, 3, 8, true).page_back);
}

// From the left block: the grip gains or gives back its first leaf, and the left block shrinks
// or grows by it.
TEST(LeafImages, GripChangeFromTheLeft) {
  EXPECT_EQ(gripEdgeLeaf(3, 2, true), 3);
  // A page of leaf 4 taken from the left (L = 4 after it was lifted); 1 -> 2 takes leaf 3, L = 3.
  const TransitImages add = gripChangeLeaf(3, 1, 2, true, 8);
  EXPECT_EQ(add.leaf, 3);
  EXPECT_EQ(add.verso, 7);
  EXPECT_EQ(add.verso, leafImages(4, 1, 8, true).left_top);  // it lay on top of the left block
  EXPECT_EQ(add.recto, leafImages(3, 2, 8, true).page_front);
  // 2 -> 1 gives leaf 3 back: L = 3 -> 4.
  const TransitImages back = gripChangeLeaf(4, 2, 1, true, 8);
  EXPECT_EQ(back.leaf, 3);
  EXPECT_EQ(back.verso, leafImages(4, 1, 8, true).left_top);
}

TEST(LeafImages, GripChangeEdgeCases) {
  EXPECT_EQ(gripChangeLeaf(4, 2, 2, false, 8).leaf, -1);  // nothing changed
  EXPECT_EQ(gripChangeLeaf(4, 0, 1, false, 8).leaf, -1);  // no grip
  EXPECT_EQ(gripChangeLeaf(3, 4, 5, false, 8).leaf, 7);  // the book's last leaf
  // Several leaves at once (a long press whose steps fell due together): the deepest, next to
  // the block.
  EXPECT_EQ(gripChangeLeaf(2, 1, 4, false, 8).leaf, 5);
  EXPECT_EQ(gripChangeLeaf(1, 1, 3, true, 8).leaf, 1);
  EXPECT_EQ(gripChangeLeaf(3, 3, 1, true, 8).leaf, 1);
  // Outside the book: none.
  EXPECT_EQ(gripChangeLeaf(6, 2, 3, false, 8).leaf, -1);
  EXPECT_EQ(gripChangeLeaf(-1, 1, 2, true, 8).recto, -1);
  // Every one-leaf change of every grip from either side names a leaf of the larger grip that
  // lies against the block, and adding then removing names the same leaf.
  for (int N = 1; N <= 6; ++N)
    for (int L = 0; L <= N; ++L)
      for (int n = 1; L + n + 1 <= N; ++n) {
        const TransitImages r_add = gripChangeLeaf(L, n, n + 1, false, N);
        EXPECT_EQ(r_add.leaf, L + n);
        EXPECT_EQ(gripChangeLeaf(L, n + 1, n, false, N).leaf, r_add.leaf);
        if (L >= 1) {
          const TransitImages l_add = gripChangeLeaf(L - 1, n, n + 1, true, N);
          EXPECT_EQ(l_add.leaf, L - 1);
          EXPECT_EQ(gripChangeLeaf(L, n + 1, n, true, N).leaf, l_add.leaf);
        }
      }
}

}  // namespace
}  // namespace folio::book
