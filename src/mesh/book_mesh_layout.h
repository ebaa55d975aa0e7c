#pragma once
// How BookMesh lays its vertex buffer out (book_mesh.cpp writes the vertices every frame,
// book_mesh_topology.cpp the indices once): the sizes both sides must agree on.
#include "mesh/book_mesh.h"

namespace folio::mesh::layout {

// Block profile sizes: bottom = the chain's nodes, top = spine point, arc, one per outer node.
inline int bottomCount(int chain) { return chain; }
inline int topCount(int chain) { return 1 + BookMesh::kBindingArc + (chain - 1); }
inline int blockVertices(int chain) {
  if (chain < 2) return 0;
  const int nt = topCount(chain), nb = bottomCount(chain);
  return 2 * nt + 2 * nb + 8 + 2 * (nb + nt);
}
// A prism over an XY ring of 2n points (a lower chain of n, then an upper chain of n walked
// back), extruded along Z: 2n side quads of four vertices, then the two caps of 2n. A box is n = 2.
inline int prismVertices(int n) { return 6 * 2 * n; }

}  // namespace folio::mesh::layout
