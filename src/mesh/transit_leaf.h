#pragma once
// A single leaf on its way between a page block and the grip in hand (finger bookmarking and a
// long press's growth, seed Sec. 4.1): the simulation changes the grip at once, only the picture
// of the leaf that joined or left it travels. Whoever knows the gesture (the reader) works out
// its nodes and images each frame and hands them to the mesh (BookMesh::setTransit), which draws
// it as one more thin page of one leaf's thickness. A plain value: no heap, no reader, no
// simulation in it.
#include <Eigen/Core>
#include <array>

namespace folio::mesh {

struct TransitLeaf {
  static constexpr int kMaxNodes = 23 * 17;  // the largest built-in page grid (22x16 quads)

  bool active = false;  // false: no leaf travels (nothing else is read)
  // The leaf's grid nodes in metres, laid out as the active page's: node (i, j) (i across from
  // the binding, j along it) at i * (grid_y + 1) + j. The mesh reads the first
  // (grid_x + 1) * (grid_y + 1).
  std::array<Eigen::Vector3f, kMaxNodes> nodes{};
  // The leaf's mid-surface lies this far from the nodes along the front normal (the side that
  // faces up while a page lies on the right block), in metres: where it sits in a grip of
  // several leaves, whose nodes are the grip's mid-surface.
  float offset = 0.0f;
  int recto_image = -1;  // shown on the front (book/leaf_images.h numbering; -1: none)
  int verso_image = -1;  // shown on the back
};

}  // namespace folio::mesh
