#include "mesh/book_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "mesh/book_mesh_layout.h"

namespace folio::mesh {
namespace {

using layout::blockVertices;
using layout::bottomCount;
using layout::prismVertices;
using layout::topCount;

using V2 = Eigen::Vector2f;
using V3 = Eigen::Vector3f;

// d turned 90 degrees counter-clockwise (seen from +Z).
V2 leftOf(const V2& d) { return V2(-d[1], d[0]); }

void put(Vertex& v, const V3& p, const V3& n, float u, float t) {
  v.pos[0] = p[0];
  v.pos[1] = p[1];
  v.pos[2] = p[2];
  v.normal[0] = n[0];
  v.normal[1] = n[1];
  v.normal[2] = n[2];
  v.uv[0] = u;
  v.uv[1] = t;
}

V3 at(const V2& p, float z) { return V3(p[0], p[1], z); }
V3 flat(const V2& n) { return V3(n[0], n[1], 0.0f); }

// Moves the last point of a polyline (every `stride`-th element of pts) along its last segment
// so the polyline is `length` long (seed Sec. 3.5, segment length adaptation). The last segment
// keeps at least a quarter of its length so a polyline much longer than the page cannot fold
// back on itself.
template <class V>
void adaptLength(V* pts, int count, float length, int stride = 1) {
  if (count < 2) return;
  float sum = 0;
  for (int k = 0; k + 1 < count; ++k) sum += (pts[(k + 1) * stride] - pts[k * stride]).norm();
  const V last = pts[(count - 1) * stride] - pts[(count - 2) * stride];
  const float seg = last.norm();
  if (seg <= 0.0f) return;
  const float delta = std::max(length - sum, -0.75f * seg);
  pts[(count - 1) * stride] += (delta / seg) * last;
}

bool softCover(const sim::Simulation& sim) {
  return sim.coverCount() == 0 && sim.params().cover == book::CoverType::Soft && sim.params().cover_thickness > 0.0;
}

// Vertices of a prism over an XY ring of 2n points (layout::prismVertices; its indices are
// book_mesh_topology.cpp's prismIndices): flat side normals (outward: right of the ring's direction, mirrored
// for a clockwise ring), uv in metres for a tiled material.
Vertex* writePrism(Vertex* v, const V2* ring, int n, float z0, float z1, float mirror) {
  const int r = 2 * n;
  float walked = 0.0f;
  for (int k = 0; k < r; ++k) {
    const V2 a = ring[k], b = ring[(k + 1) % r];
    const V2 e = b - a;
    const float el = e.norm();
    const V3 nrm = flat(el > 0.0f ? V2(-mirror * leftOf(e / el)) : V2(0.0f, -1.0f));
    put(v[4 * k + 0], at(a, z0), nrm, walked, z0);
    put(v[4 * k + 1], at(a, z1), nrm, walked, z1);
    put(v[4 * k + 2], at(b, z0), nrm, walked + el, z0);
    put(v[4 * k + 3], at(b, z1), nrm, walked + el, z1);
    walked += el;
  }
  v += 4 * r;
  for (int k = 0; k < r; ++k) {
    put(v[k], at(ring[k], z0), V3(0.0f, 0.0f, -1.0f), ring[k][0], ring[k][1]);
    put(v[r + k], at(ring[k], z1), V3(0.0f, 0.0f, 1.0f), ring[k][0], ring[k][1]);
  }
  return v + 2 * r;
}

}  // namespace

BookMesh::BookMesh(const sim::Simulation& sim)
    : qx_(sim.gridX()), qy_(sim.gridY()), cover_(sim.coverCount()) {
  readBlocks(sim);
  // A validation sheet has no blocks (count 0); a book's every chain has two nodes or more.
  book_ = blocks_[0].count >= 2 && blocks_[1].count >= 2;
  if (book_) {
    chain_[0] = blocks_[0].count;
    chain_[1] = blocks_[1].count;
  }
  const int nx = qx_ + 1, ny = qy_ + 1;
  groups_[kPage].vertex_count = 2 * nx * ny + 4 * ny + 4 * nx;
  groups_[kLeft].vertex_count = blockVertices(chain_[0]);
  groups_[kRight].vertex_count = blockVertices(chain_[1]);
  soft_cover_ = softCover(sim) && book_;
  groups_[kBoards].vertex_count = cover_ == 2 ? 3 * prismVertices(2)
                                  : soft_cover_ ? prismVertices(chain_[0]) + prismVertices(chain_[1]) + prismVertices(2)
                                                : 0;
  // The travelling leaf: a page of its own (book scenes only), whose nodes come in a TransitLeaf.
  if (nx * ny > TransitLeaf::kMaxNodes)
    throw std::length_error("BookMesh: page grid larger than a TransitLeaf holds");
  groups_[kTransit].vertex_count = book_ ? groups_[kPage].vertex_count : 0;
  int first = 0;
  for (auto& g : groups_) {
    g.first_vertex = first;
    first += g.vertex_count;
  }
  // uint16 indices: the largest built-in grid (22x16) with 63 midline nodes needs under 2,000.
  if (first > 65536) throw std::length_error("BookMesh: more vertices than 16-bit indices can address");
  vertices_.assign(std::size_t(first), Vertex{});
  moved_.assign(std::size_t(first), 0);

  const int scratch = std::max({nx * ny, 2 * topCount(std::max(chain_[0], chain_[1])), 8});
  nodes_.resize(std::size_t(nx * ny));
  normals_.resize(std::size_t(nx * ny));
  top_.resize(std::size_t(nx * ny));
  bottom_.resize(std::size_t(nx * ny));
  profile_top_.resize(std::size_t(scratch));
  profile_bottom_.resize(std::size_t(scratch));
  profile_top_s_.resize(std::size_t(scratch));
  profile_bottom_s_.resize(std::size_t(scratch));

  buildIndices();
  writePage(sim);
  writeBlock(sim, sim::Side::Left);
  writeBlock(sim, sim::Side::Right);
  writeBoards(sim);
  writeTransit(sim);
  setRanges(sim);
  previous_ = vertices_;
  shown_ = vertices_;
  span_count_ = 0;
  changed_box_.setEmpty();
  book_box_.setEmpty();
  for (int g = 0; g < kGroups; ++g) {
    if (groups_[g].vertex_count > 0) spans_[span_count_++] = {groups_[g].first_vertex, groups_[g].vertex_count};
    if (groups_[g].visible) book_box_.extend(groups_[g].box);
  }
  changed_box_ = book_box_;
}

// ---------------------------------------------------------------- geometry (every frame)

void BookMesh::writePage(const sim::Simulation& sim) {
  GroupInfo& g = groups_[kPage];
  const bool was = g.visible;
  g.visible = sim.hasActivePage() || !book_;  // a validation sheet is always drawn
  if (!g.visible) return;
  const int nx = qx_ + 1, ny = qy_ + 1;
  bool finite = true;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const Eigen::Vector3d x = sim.pageNode(i, j);
      finite = finite && x.allFinite();
      nodes_[std::size_t(i * ny + j)] = x.cast<float>();
    }
  if (!finite) {  // a failed step: keep showing the last good frame (if there is one)
    g.visible = was;
    return;
  }
  writeSheet(g, sim.params(), std::max(sim.activeLeaves(), 1), 0.0f);
}

void BookMesh::setTransit(const TransitLeaf& leaf) {
  transit_.active = leaf.active && groups_[kTransit].vertex_count > 0;
  if (!transit_.active) return;
  const std::size_t n = std::size_t((qx_ + 1) * (qy_ + 1));
  std::copy_n(leaf.nodes.begin(), n, transit_.nodes.begin());
  transit_.offset = leaf.offset;
  transit_.recto_image = leaf.recto_image;
  transit_.verso_image = leaf.verso_image;
}

void BookMesh::writeTransit(const sim::Simulation& sim) {
  GroupInfo& g = groups_[kTransit];
  const bool was = g.visible;
  g.visible = transit_.active;
  if (!g.visible) return;
  const std::size_t n = std::size_t((qx_ + 1) * (qy_ + 1));
  bool finite = std::isfinite(transit_.offset);
  for (std::size_t k = 0; k < n; ++k) {
    nodes_[k] = transit_.nodes[k];
    finite = finite && nodes_[k].allFinite();
  }
  if (!finite) {  // as the page: the last good frame
    g.visible = was;
    return;
  }
  writeSheet(g, sim.params(), 1, transit_.offset);
}

void BookMesh::writeSheet(GroupInfo& g, const sim::SimParams& p, int leaves, float offset) {
  const int nx = qx_ + 1, ny = qy_ + 1, nxy = nx * ny;
  const float half = 0.5f * float(leaves) * float(p.leaf_thickness);
  const float width = float(p.width);
  auto node = [&](int i, int j) -> const V3& { return nodes_[std::size_t(i * ny + j)]; };
  // Vertex normals from central differences (one-sided at the border); dv x du faces up on
  // the right block (du = +X, dv = +Z).
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const V3 du = node(std::min(i + 1, qx_), j) - node(std::max(i - 1, 0), j);
      const V3 dv = node(i, std::min(j + 1, qy_)) - node(i, std::max(j - 1, 0));
      V3 n = dv.cross(du);
      const float len = n.norm();
      n = len > 0.0f ? V3(n / len) : V3(0.0f, 1.0f, 0.0f);
      normals_[std::size_t(i * ny + j)] = n;
      top_[std::size_t(i * ny + j)] = node(i, j) + (offset + half) * n;
      bottom_[std::size_t(i * ny + j)] = node(i, j) + (offset - half) * n;
    }
  // Each row from the binding to the fore-edge is as long as the page, on both sheets.
  for (int j = 0; j < ny; ++j) {
    adaptLength(&top_[std::size_t(j)], nx, width, ny);
    adaptLength(&bottom_[std::size_t(j)], nx, width, ny);
  }
  Vertex* v = vertices_.data() + g.first_vertex;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const std::size_t k = std::size_t(i * ny + j);
      const float u = float(i) / float(qx_), t = float(j) / float(qy_);
      put(v[k], top_[k], normals_[k], u, t);
      put(v[nxy + k], bottom_[k], -normals_[k], 1.0f - u, t);
    }
  // Rim: (front, back) pairs; normal along the sheet, out of the edge.
  Vertex* rim = v + 2 * nxy;
  const float n_leaves = float(leaves);
  for (int side = 0; side < 2; ++side) {
    const int i = side == 0 ? 0 : qx_, inner = side == 0 ? 1 : qx_ - 1;
    for (int j = 0; j < ny; ++j) {
      const std::size_t k = std::size_t(i * ny + j);
      V3 out = node(i, j) - node(inner, j);
      out -= out.dot(normals_[k]) * normals_[k];
      const float len = out.norm();
      out = len > 0.0f ? V3(out / len) : V3(side == 0 ? -1.0f : 1.0f, 0.0f, 0.0f);
      const float u = float(j) / float(qy_);
      put(rim[side * 2 * ny + 2 * j], top_[k], out, u, n_leaves);
      put(rim[side * 2 * ny + 2 * j + 1], bottom_[k], out, u, 0.0f);
    }
  }
  rim += 4 * ny;
  for (int side = 0; side < 2; ++side) {
    const int j = side == 0 ? 0 : qy_, inner = side == 0 ? 1 : qy_ - 1;
    for (int i = 0; i < nx; ++i) {
      const std::size_t k = std::size_t(i * ny + j);
      V3 out = node(i, j) - node(i, inner);
      out -= out.dot(normals_[k]) * normals_[k];
      const float len = out.norm();
      out = len > 0.0f ? V3(out / len) : V3(0.0f, 0.0f, side == 0 ? -1.0f : 1.0f);
      const float u = float(i) / float(qx_);
      put(rim[side * 2 * nx + 2 * i], top_[k], out, u, n_leaves);
      put(rim[side * 2 * nx + 2 * i + 1], bottom_[k], out, u, 0.0f);
    }
  }
  g.box.setEmpty();
  for (int k = 0; k < g.vertex_count; ++k) g.box.extend(Eigen::Map<const V3>(v[k].pos));
}

void BookMesh::readBlocks(const sim::Simulation& sim) {
  sim.blockSurface(sim::Side::Left, blocks_[0]);
  sim.blockSurface(sim::Side::Right, blocks_[1]);
}

bool BookMesh::blocksFinite() const {
  for (const sim::BlockSurface& b : blocks_)
    for (int k = 0; k < b.count; ++k)
      if (!b.midline[k].allFinite() || !b.top[k].allFinite()) return false;
  return true;
}

void BookMesh::writeBlock(const sim::Simulation& sim, sim::Side side) {
  const int s = side == sim::Side::Left ? 0 : 1;
  GroupInfo& g = groups_[s == 0 ? kLeft : kRight];
  const int chain = chain_[s];
  const int leaves = s == 0 ? sim.leftLeaves() : sim.rightLeaves();
  const bool was = g.visible;
  g.visible = chain >= 2 && leaves > 0;
  if (chain < 2) return;
  if (!blocksFinite()) {  // a failed step: keep the last good frame
    g.visible = was && g.visible;
    return;
  }
  const sim::BlockSurface& b = blocks_[s];
  const sim::SimParams& p = sim.params();
  const float W = float(p.width), H = float(p.height);
  const int nt = topCount(chain), nb = bottomCount(chain), m = chain - 1, A = kBindingArc;
  // The mirror image of the right block's frame: outward normals of the ring's pieces.
  const float mirror = s == 0 ? -1.0f : 1.0f;

  // Bottom: the chain itself.
  V2* bot = profile_bottom_.data();
  for (int k = 0; k < nb; ++k) bot[k] = b.midline[k].cast<float>();
  // Top: the simulation's (glued to the binding edge at the block's share of it, then the outer
  // nodes offset along their normals). From the binding edge to the first outer node the top is
  // the straight surface the simulation lays a page on, its kBindingArc points spread along it.
  // A rounded profile here rose above that surface by up to the thickness, and a page lying on a thick block
  // sank under it: the block's next leaf showed through the page near the binding.
  V2* top = profile_top_.data();
  top[0] = b.top[0].cast<float>();
  for (int k = 1; k <= m; ++k) top[A + k] = b.top[k].cast<float>();
  for (int a = 1; a <= A; ++a) {
    const float f = float(a) / float(A + 1);
    top[a] = (1.0f - f) * top[0] + f * top[A + 1];
  }
  // Top and bottom leaves are as long as the page: the fore-edge shears.
  adaptLength(bot, nb, W);
  adaptLength(top, nt, W);
  float* st = profile_top_s_.data();
  float* sb = profile_bottom_s_.data();
  st[0] = sb[0] = 0.0f;
  for (int a = 1; a < nt; ++a) st[a] = st[a - 1] + (top[a] - top[a - 1]).norm();
  for (int k = 1; k < nb; ++k) sb[k] = sb[k - 1] + (bot[k] - bot[k - 1]).norm();

  // Smooth outward normals along a profile: central differences, outward side of the
  // direction of travel (mirror * left for the top, which faces the leaves' outside; the
  // bottom faces the other way).
  auto profileNormal = [&](const V2* pts, int count, int k, float sign) -> V2 {
    const V2 d = pts[std::min(k + 1, count - 1)] - pts[std::max(k - 1, 0)];
    const float len = d.norm();
    return len > 0.0f ? V2(sign * mirror * leftOf(d / len)) : V2(0.0f, sign);
  };
  const float stripes = float(leaves);
  Vertex* v = vertices_.data() + g.first_vertex;
  for (int a = 0; a < nt; ++a) {
    const V3 n = flat(profileNormal(top, nt, a, 1.0f));
    const float u = s == 0 ? 1.0f - st[a] / W : st[a] / W;
    put(v[2 * a], at(top[a], 0.0f), n, u, 0.0f);
    put(v[2 * a + 1], at(top[a], H), n, u, 1.0f);
  }
  v += 2 * nt;
  for (int k = 0; k < nb; ++k) {
    const V3 n = flat(profileNormal(bot, nb, k, -1.0f));
    put(v[2 * k], at(bot[k], 0.0f), n, sb[k], 0.0f);
    put(v[2 * k + 1], at(bot[k], H), n, sb[k], H);
  }
  v += 2 * nb;
  // Flat faces of ring segments P -> Q: outward is right of the direction (mirrored on the left).
  auto ringOut = [&](const V2& from, const V2& to, const V2& fallback) -> V3 {
    const V2 d = to - from;
    const float len = d.norm();
    return flat(len > 0.0f ? V2(-mirror * leftOf(d / len)) : fallback);
  };
  {  // binding face T0 -> B0 (glued to the spine)
    const V3 n = ringOut(top[0], bot[0], V2(0.0f, -1.0f));
    const float w = (top[0] - bot[0]).norm();
    put(v[0], at(top[0], 0.0f), n, w, 0.0f);
    put(v[1], at(top[0], H), n, w, H);
    put(v[2], at(bot[0], 0.0f), n, 0.0f, 0.0f);
    put(v[3], at(bot[0], H), n, 0.0f, H);
  }
  v += 4;
  {  // fore-edge Bm -> Tm
    const V3 n = ringOut(bot[nb - 1], top[nt - 1], V2(mirror, 0.0f));
    put(v[0], at(bot[nb - 1], 0.0f), n, 0.0f, 0.0f);
    put(v[1], at(bot[nb - 1], H), n, 1.0f, 0.0f);
    put(v[2], at(top[nt - 1], 0.0f), n, 0.0f, stripes);
    put(v[3], at(top[nt - 1], H), n, 1.0f, stripes);
  }
  v += 4;
  for (int cap = 0; cap < 2; ++cap) {  // head (z = 0) and tail (z = H): the profile itself
    const float z = cap == 0 ? 0.0f : H;
    const V3 n(0.0f, 0.0f, cap == 0 ? -1.0f : 1.0f);
    for (int k = 0; k < nb; ++k) put(v[k], at(bot[k], z), n, sb[k] / W, 0.0f);
    for (int a = 0; a < nt; ++a) put(v[nb + a], at(top[a], z), n, st[a] / W, stripes);
    v += nb + nt;
  }
  g.box.setEmpty();
  const Vertex* w = vertices_.data() + g.first_vertex;
  for (int k = 0; k < g.vertex_count; ++k) g.box.extend(Eigen::Map<const V3>(w[k].pos));
}

void BookMesh::writeBoards(const sim::Simulation& sim) {
  GroupInfo& g = groups_[kBoards];
  const bool was = g.visible;
  g.visible = (cover_ == 2 && book_) || soft_cover_;
  if (!g.visible) return;
  if (!blocksFinite() || (cover_ == 2 && (!sim.coverNode(0).allFinite() || !sim.coverNode(1).allFinite()))) {
    g.visible = was;
    return;
  }
  const sim::SimParams& p = sim.params();
  const float h = 0.5f * float(p.cover_thickness);
  // The binding edge: from the left block's binding node to the right one's.
  const V2 e1 = blocks_[0].midline[0].cast<float>(), e2 = blocks_[1].midline[0].cast<float>();
  auto blockSide = [&](const V2& from, const V2& to, float mirror) {  // normal towards the leaves
    const V2 d = to - from;
    const float len = d.norm();
    return len > 0.0f ? V2(mirror * leftOf(d / len)) : V2(0.0f, 1.0f);
  };
  // A box of thickness 2h round the segment a -> b, counter-clockwise from +Z.
  auto box = [&](Vertex* v, const V2& a, const V2& b, float z0, float z1) {
    const V2 l = blockSide(a, b, 1.0f);
    const V2 ring[4] = {a - h * l, b - h * l, b + h * l, a + h * l};
    return writePrism(v, ring, 2, z0, z1, 1.0f);
  };
  Vertex* v = vertices_.data() + g.first_vertex;
  // Both kinds of cover: the spine strip lies under the binding edge.
  const V2 up = blockSide(e1, e2, 1.0f);
  if (cover_ == 2) {
    // The simulation's board runs from the binding node (where the block rests on it) to the
    // cover node (its middle, lying on the table); the mesh's board hangs below the binding
    // node by half its thickness at that end, so its top carries the block and it meets the
    // spine strip. Boards reach cover_overhang past the leaves at head and tail.
    const float over = float(p.cover_overhang), z0 = -over, z1 = float(p.height) + over;
    const V2 c0 = sim.coverNode(0).head<2>().cast<float>(), c1 = sim.coverNode(1).head<2>().cast<float>();
    v = box(v, e1 - h * blockSide(e1, c0, -1.0f), c0, z0, z1);
    v = box(v, e2 - h * blockSide(e2, c1, 1.0f), c1, z0, z1);
    box(v, e1 - h * up, e2 - h * up, z0, z1);
  } else {
    // A soft cover: a card under each block, flush with its leaves (the block's bottom leaf,
    // length-adapted, is the card's top), and the spine strip.
    const float H = float(p.height);
    for (int s = 0; s < 2; ++s) {
      const int n = chain_[s];
      const float mirror = s == 0 ? -1.0f : 1.0f;
      V2* upper = profile_top_.data();  // scratch
      V2* ring = profile_bottom_.data();
      for (int k = 0; k < n; ++k) upper[k] = blocks_[s].midline[k].cast<float>();
      auto normalAt = [&](int k) {  // chain normal towards the leaves, averaged at inner nodes
        const int a = std::min(std::max(k - 1, 0), n - 2), b = std::min(k, n - 2);
        const V2 na = blockSide(upper[a], upper[a + 1], mirror), nb = blockSide(upper[b], upper[b + 1], mirror);
        const V2 m = na + nb;
        return m.squaredNorm() > 0.0f ? V2(m.normalized()) : na;
      };
      for (int k = 0; k < n; ++k) ring[k] = upper[k] - 2.0f * h * normalAt(k);
      adaptLength(upper, n, float(p.width));
      adaptLength(ring, n, float(p.width));
      for (int k = 0; k < n; ++k) ring[n + k] = upper[n - 1 - k];
      v = writePrism(v, ring, n, 0.0f, H, mirror);
    }
    box(v, e1 - h * up, e2 - h * up, 0.0f, H);
  }
  g.box.setEmpty();
  const Vertex* w = vertices_.data() + g.first_vertex;
  for (int k = 0; k < g.vertex_count; ++k) g.box.extend(Eigen::Map<const V3>(w[k].pos));
}

void BookMesh::setRanges(const sim::Simulation& sim) {
  auto set = [&](Part part, bool present, int page) {
    DrawRange& r = ranges_[int(part)];
    r.index_count = present ? full_count_[int(part)] : 0;
    r.page = present ? page : -1;
  };
  const bool page = groups_[kPage].visible, left = groups_[kLeft].visible, right = groups_[kRight].visible;
  images_ = book::leafImages(sim.leftLeaves(), sim.activeLeaves(), sim.params().leaves, page);
  set(Part::PageFront, page, images_.page_front);
  set(Part::PageBack, page, images_.page_back);
  set(Part::PageRim, page, -1);
  set(Part::LeftTop, left, images_.left_top);
  set(Part::LeftEdges, left, -1);
  set(Part::LeftBottom, left, -1);
  set(Part::RightTop, right, images_.right_top);
  set(Part::RightEdges, right, -1);
  set(Part::RightBottom, right, -1);
  set(Part::Boards, groups_[kBoards].visible, -1);
  const bool transit = groups_[kTransit].visible;
  set(Part::TransitFront, transit, transit_.recto_image);
  set(Part::TransitBack, transit, transit_.verso_image);
  set(Part::TransitRim, transit, -1);
}

bool BookMesh::update(const sim::Simulation& sim) {
  std::array<bool, kGroups> was{};
  for (int g = 0; g < kGroups; ++g) was[g] = groups_[g].visible;
  const std::array<DrawRange, kPartCount> old_ranges = ranges_;
  readBlocks(sim);
  writePage(sim);
  writeBlock(sim, sim::Side::Left);
  writeBlock(sim, sim::Side::Right);
  writeBoards(sim);
  writeTransit(sim);
  setRanges(sim);

  // Vertex spans: exact, for the upload.
  span_count_ = 0;
  book_box_.setEmpty();
  for (int g = 0; g < kGroups; ++g) {
    GroupInfo& gi = groups_[g];
    const std::size_t bytes = std::size_t(gi.vertex_count) * sizeof(Vertex);
    Vertex* now = vertices_.data() + gi.first_vertex;
    Vertex* before = previous_.data() + gi.first_vertex;
    if (gi.visible && bytes > 0 && std::memcmp(now, before, bytes) != 0) {
      spans_[span_count_++] = {gi.first_vertex, gi.vertex_count};
      std::memcpy(before, now, bytes);
    }
    if (gi.visible) book_box_.extend(gi.box);
  }

  // Damage: triangles with a corner that moved past the tolerance, before and after.
  changed_box_.setEmpty();
  auto extendShown = [&](int first, int count) {
    for (int v = first; v < first + count; ++v) changed_box_.extend(Eigen::Map<const V3>(shown_[std::size_t(v)].pos));
  };
  for (int g = 0; g < kGroups; ++g) {
    const GroupInfo& gi = groups_[g];
    if (was[g] && !gi.visible) extendShown(gi.first_vertex, gi.vertex_count);  // where it was
    if (!gi.visible) continue;
    if (!was[g])  // appeared: only where it is now
      std::copy(vertices_.begin() + gi.first_vertex, vertices_.begin() + gi.first_vertex + gi.vertex_count,
                shown_.begin() + gi.first_vertex);
    for (int v = gi.first_vertex; v < gi.first_vertex + gi.vertex_count; ++v) {
      const Vertex& a = vertices_[std::size_t(v)];
      const Vertex& b = shown_[std::size_t(v)];
      const V3 dp = Eigen::Map<const V3>(a.pos) - Eigen::Map<const V3>(b.pos);
      const V3 dn = Eigen::Map<const V3>(a.normal) - Eigen::Map<const V3>(b.normal);
      moved_[std::size_t(v)] = !was[g] || dp.squaredNorm() > kDamageTolerance * kDamageTolerance ||
                               dn.squaredNorm() > kNormalTolerance * kNormalTolerance;
    }
  }
  for (const DrawRange& r : ranges_)
    for (int k = r.first_index; k < r.first_index + r.index_count; k += 3) {
      const std::uint16_t* t = indices_.data() + k;
      if (!(moved_[t[0]] | moved_[t[1]] | moved_[t[2]])) continue;
      for (int c = 0; c < 3; ++c) {
        changed_box_.extend(Eigen::Map<const V3>(vertices_[t[c]].pos));
        changed_box_.extend(Eigen::Map<const V3>(shown_[t[c]].pos));
      }
    }
  for (int g = 0; g < kGroups; ++g) {
    const GroupInfo& gi = groups_[g];
    if (!gi.visible) continue;
    for (int v = gi.first_vertex; v < gi.first_vertex + gi.vertex_count; ++v)
      if (moved_[std::size_t(v)]) shown_[std::size_t(v)] = vertices_[std::size_t(v)];
  }

  bool ranges_changed = false;
  for (int k = 0; k < kPartCount; ++k)
    ranges_changed |= ranges_[k].index_count != old_ranges[k].index_count || ranges_[k].page != old_ranges[k].page;
  if (ranges_changed) {
    // A part's image changed (a page number moved on): its whole surface is damaged.
    for (int k = 0; k < kPartCount; ++k)
      if (ranges_[k].page != old_ranges[k].page && ranges_[k].index_count > 0)
        for (int i = ranges_[k].first_index; i < ranges_[k].first_index + ranges_[k].index_count; ++i) {
          changed_box_.extend(Eigen::Map<const V3>(vertices_[indices_[std::size_t(i)]].pos));
        }
  }
  return span_count_ > 0 || ranges_changed || !changed_box_.isEmpty();
}

}  // namespace folio::mesh
