// BookMesh's index buffer: the triangles of every part, built once (book_mesh.h). The vertex
// layout they index is book_mesh.cpp's (sizes in book_mesh_layout.h).
#include <cstdint>
#include <vector>

#include "mesh/book_mesh.h"
#include "mesh/book_mesh_layout.h"

namespace folio::mesh {
namespace {

using layout::bottomCount;
using layout::prismVertices;
using layout::topCount;

// Index writer: triangles, optionally with reversed winding (the left block is the right one
// mirrored in X, so the same ring order runs clockwise there).
struct Tris {
  std::vector<std::uint16_t>& out;
  bool flip = false;
  void tri(int a, int b, int c) {
    out.push_back(std::uint16_t(a));
    out.push_back(std::uint16_t(flip ? c : b));
    out.push_back(std::uint16_t(flip ? b : c));
  }
  // Side face of a ring segment P -> Q extruded along +Z (lo at z0, hi at z1): outward for a
  // ring that runs counter-clockwise seen from +Z.
  void side(int p_lo, int p_hi, int q_lo, int q_hi) {
    tri(p_lo, q_lo, q_hi);
    tri(p_lo, q_hi, p_hi);
  }
};

// Indices of such a prism at vertex v; the ring runs counter-clockwise seen from +Z (clockwise
// with t.flip). Caps: the strip between the chains, lower k / upper k = ring k / 2n-1-k.
void prismIndices(Tris& t, int v, int n) {
  const int r = 2 * n;
  for (int k = 0; k < r; ++k) t.side(v + 4 * k, v + 4 * k + 1, v + 4 * k + 2, v + 4 * k + 3);
  const int c0 = v + 4 * r, c1 = c0 + r;
  for (int k = 0; k + 1 < n; ++k) {
    const int a = k, b = k + 1, c = r - 2 - k, d = r - 1 - k;
    t.tri(c1 + a, c1 + b, c1 + c);  // z1 cap, outward +Z: ring order
    t.tri(c1 + a, c1 + c, c1 + d);
    t.tri(c0 + a, c0 + c, c0 + b);  // z0 cap, outward -Z: reversed
    t.tri(c0 + a, c0 + d, c0 + c);
  }
}

}  // namespace

void BookMesh::buildIndices() {
  const int nx = qx_ + 1, ny = qy_ + 1, nxy = nx * ny;
  indices_.clear();
  Tris t{indices_};
  auto begin = [&](Part p) { ranges_[int(p)].part = p; ranges_[int(p)].first_index = int(indices_.size()); };
  auto end = [&](Part p) { full_count_[int(p)] = int(indices_.size()) - ranges_[int(p)].first_index; };

  // A thin page (the active page, the travelling leaf) at vertex P: front grid (outward +Y
  // while it lies on the right block), back grid, rim.
  auto sheet = [&](int P, Part front_part, Part back_part, Part rim_part) {
    auto front = [&](int i, int j) { return P + i * ny + j; };
    auto back = [&](int i, int j) { return P + nxy + i * ny + j; };
    begin(front_part);
    for (int i = 0; i < qx_; ++i)
      for (int j = 0; j < qy_; ++j) {
        t.tri(front(i, j), front(i, j + 1), front(i + 1, j + 1));
        t.tri(front(i, j), front(i + 1, j + 1), front(i + 1, j));
      }
    end(front_part);
    begin(back_part);
    for (int i = 0; i < qx_; ++i)
      for (int j = 0; j < qy_; ++j) {
        t.tri(back(i, j), back(i + 1, j + 1), back(i, j + 1));
        t.tri(back(i, j), back(i + 1, j), back(i + 1, j + 1));
      }
    end(back_part);
    // Rim vertices come in (front, back) pairs: binding side (i = 0) and fore-edge (i = QX) by
    // j, head (j = 0) and tail (j = QY) by i.
    const int rim = P + 2 * nxy;
    auto rimF = [&](int side, int k) {
      const int base = side < 2 ? rim + side * 2 * ny : rim + 4 * ny + (side - 2) * 2 * nx;
      return base + 2 * k;
    };
    begin(rim_part);
    for (int j = 0; j < qy_; ++j) {
      // Fore-edge, outward +X on the right block: F_j, F_j+1, B_j+1 / F_j, B_j+1, B_j.
      const int f0 = rimF(1, j), f1 = rimF(1, j + 1);
      t.tri(f0, f1, f1 + 1);
      t.tri(f0, f1 + 1, f0 + 1);
      const int g0 = rimF(0, j), g1 = rimF(0, j + 1);  // binding side, outward -X
      t.tri(g0, g1 + 1, g1);
      t.tri(g0, g0 + 1, g1 + 1);
    }
    for (int i = 0; i < qx_; ++i) {
      const int h0 = rimF(2, i), h1 = rimF(2, i + 1);  // head, outward -Z
      t.tri(h0, h1, h1 + 1);
      t.tri(h0, h1 + 1, h0 + 1);
      const int k0 = rimF(3, i), k1 = rimF(3, i + 1);  // tail, outward +Z
      t.tri(k0, k1 + 1, k1);
      t.tri(k0, k0 + 1, k1 + 1);
    }
    end(rim_part);
  };
  sheet(groups_[kPage].first_vertex, Part::PageFront, Part::PageBack, Part::PageRim);

  // Blocks. Ring of the profile, counter-clockwise seen from +Z for the right block:
  // bottom B0 -> Bm, fore-edge Bm -> Tm, top Tm -> T0, binding face T0 -> B0.
  for (int s = 0; s < 2; ++s) {
    const Part top = s == 0 ? Part::LeftTop : Part::RightTop;
    const Part edges = s == 0 ? Part::LeftEdges : Part::RightEdges;
    const Part bottom = s == 0 ? Part::LeftBottom : Part::RightBottom;
    const int chain = chain_[s];
    if (chain < 2) {
      for (Part p : {top, edges, bottom}) {
        begin(p);
        end(p);
      }
      continue;
    }
    t.flip = s == 0;
    const int nt = topCount(chain), nb = bottomCount(chain), m = chain - 1, A = kBindingArc;
    const int G = groups_[s == 0 ? kLeft : kRight].first_vertex;
    const int vt = G, vb = G + 2 * nt, vbind = vb + 2 * nb, vfore = vbind + 4, vcap0 = vfore + 4,
              vcap1 = vcap0 + nb + nt;
    begin(top);
    for (int a = 0; a + 1 < nt; ++a)  // ring direction T_{a+1} -> T_a
      t.side(vt + 2 * (a + 1), vt + 2 * (a + 1) + 1, vt + 2 * a, vt + 2 * a + 1);
    end(top);
    begin(edges);
    t.side(vfore, vfore + 1, vfore + 2, vfore + 3);  // Bm -> Tm
    for (int cap = 0; cap < 2; ++cap) {
      const int c = cap == 0 ? vcap0 : vcap1;
      auto B = [&](int k) { return c + k; };
      auto T = [&](int a) { return c + nb + a; };
      // Seen from +Z the ring is counter-clockwise: the far cap (z = H) keeps its order, the
      // near one (z = 0, outward -Z) is reversed.
      const bool keep = cap == 1;
      auto face = [&](int a, int b, int d) { keep ? t.tri(a, b, d) : t.tri(a, d, b); };
      for (int a = 0; a < A; ++a) face(B(0), T(a + 1), T(a));
      for (int k = 0; k < m; ++k) {
        face(B(k), B(k + 1), T(A + k + 1));
        face(B(k), T(A + k + 1), T(A + k));
      }
    }
    end(edges);
    begin(bottom);
    for (int k = 0; k + 1 < nb; ++k) t.side(vb + 2 * k, vb + 2 * k + 1, vb + 2 * k + 2, vb + 2 * k + 3);
    t.side(vbind, vbind + 1, vbind + 2, vbind + 3);  // T0 -> B0
    end(bottom);
    t.flip = false;
  }

  // Boards: a hard cover's two boards and spine strip (boxes); a soft cover's two strips under
  // the blocks (clockwise on the left, the mirror image) and its spine strip.
  begin(Part::Boards);
  int v = groups_[kBoards].first_vertex;
  if (cover_ == 2)
    for (int b = 0; b < 3; ++b, v += prismVertices(2)) prismIndices(t, v, 2);
  if (soft_cover_) {
    t.flip = true;
    prismIndices(t, v, chain_[0]);
    v += prismVertices(chain_[0]);
    t.flip = false;
    prismIndices(t, v, chain_[1]);
    v += prismVertices(chain_[1]);
    prismIndices(t, v, 2);
  }
  end(Part::Boards);

  // The travelling leaf: the same topology as the active page (empty for a validation sheet).
  if (groups_[kTransit].vertex_count > 0) {
    sheet(groups_[kTransit].first_vertex, Part::TransitFront, Part::TransitBack, Part::TransitRim);
  } else {
    for (Part p : {Part::TransitFront, Part::TransitBack, Part::TransitRim}) {
      begin(p);
      end(p);
    }
  }
}

}  // namespace folio::mesh
