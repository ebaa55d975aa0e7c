#pragma once
// The book as triangles (seed Sec. 3.5): the simulation's nodes turned into one interleaved vertex
// buffer and one static uint16 index buffer, redone every frame without allocating.
//
//  - Active page: its nodes offset by +-n*t/2 (n = activeLeaves(), t = leaf thickness) along the
//    vertex normals, the two sheets joined by a closed rim. Each row of nodes from the binding to
//    the fore-edge is length-adapted to the page width (the soft isometry may stretch it).
//  - Travelling leaf (setTransit, mesh/transit_leaf.h): while the grip changes by a leaf, that
//    leaf is drawn as one more page of one leaf's thickness (+-t/2 round its own nodes, moved
//    by its offset along the normals), built exactly as the active page. Absent otherwise, and
//    then it costs nothing but an empty range.
//  - Page blocks, as the simulation hands them over (sim::BlockSurface): the midline polyline is
//    the block's BOTTOM (the sim keeps it on the table or the boards); the top is the one the
//    page's contacts use, glued to the binding edge at the block's share of it and offset by the
//    block's thickness along the node normals. From the binding edge to the first outer node the
//    top is the simulation's straight top surface (the one a page in hand lies on, so the page
//    never sinks into the drawn block), with kBindingArc more points along it. Top and bottom are each
//    length-adapted to the page width, so the block's fore-edge shows the sheared profile of a
//    real book. The profile is extruded along Z over [0, H] and closed at both ends.
//  - Hard cover: the two boards (centre line binding node -> cover node, thickness
//    cover_thickness, reaching cover_overhang past the leaves at head and tail) and a spine strip
//    under the binding edge, each a closed box. A soft cover (the simulation has no nodes for
//    it; the blocks rest cover_thickness above the table) is a card of that thickness under
//    each block, flush with its bottom leaf, and the spine strip; it is drawn as Boards too.
//
// World frame as in view/camera.h (X across, Y up, Z along the binding, pages span Z in [0, H],
// Z = 0 is the head of the page, nearer the top of the screen).
//
// Page images. Which image each part shows is book/leaf_images.h's (the one place the leaf ->
// image numbering lives), from leftLeaves(), activeLeaves() and the book's leaves:
// DrawRange::page carries it for PageFront, PageBack, LeftTop and RightTop (and the travelling
// leaf's own recto and verso, as its TransitLeaf names them, for TransitFront and TransitBack),
// and is -1 for parts without an image; images() keeps the whole answer (the images a turn shows
// next too). An image number past the book's last page is the renderer's to handle (blank paper).
//
// Texture coordinates. Image parts: uv = (0, 0) at the image's top-left (row 0 as stored), u to
// the right, v down; v = z / H. u runs from the binding (0) to the fore-edge (1) on right-facing
// sides (PageFront, TransitFront, RightTop) and from the fore-edge (0) to the binding (1) on
// left-facing ones (PageBack, TransitBack, LeftTop). Edge parts (LeftEdges, RightEdges, PageRim,
// TransitRim): u runs along the edge (0..1: z / H on the fore-edge, the profile's arc length / W
// on head and tail), v across the thickness from 0 (bottom leaf) to the number of leaves of that
// part (top leaf), so fract(v) stripes once per leaf. v reaches a few hundred: sample it with
// highp (or use fract in the vertex shader's precision) on GLES2. Boards and block bottoms: uv =
// position in metres (x or z along the face, for a tiled cloth/board texture).
//
// Buffers are sized once in the constructor from the grid, the blocks' sizes and the cover; the
// topology never changes, so the index buffer is static (upload once). Parts that do not exist
// this frame (no active page, an empty block) have index_count 0 in ranges().
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "book/leaf_images.h"
#include "mesh/transit_leaf.h"
#include "sim/simulation.h"

namespace folio::mesh {

// Interleaved, 32 bytes: glVertexAttribPointer(stride = sizeof(Vertex), offsets 0, 12, 24).
struct Vertex {
  float pos[3];
  float normal[3];
  float uv[2];
};
static_assert(sizeof(Vertex) == 32, "interleaved vertex layout is part of the API");

enum class Part : std::uint8_t {
  PageFront,   // active page, side facing up on the right block (recto of its first leaf)
  PageBack,    // active page, other side (verso of its last leaf)
  PageRim,     // active page's four thin edges (stripes: n leaves)
  LeftTop,     // left block's top leaf (its verso)
  LeftEdges,   // left block's fore-edge, head and tail (stripes: L leaves)
  LeftBottom,  // left block's underside and binding face (hidden on a table; plain paper)
  RightTop,    // right block's top leaf (its recto)
  RightEdges,
  RightBottom,
  Boards,      // hard cover: two boards and the spine strip; soft cover: the card under each
               // block and the spine strip (empty without a cover)
  TransitFront,  // a leaf travelling between a block and the grip (TransitLeaf): its recto
  TransitBack,   // its verso
  TransitRim,    // its four thin edges (one leaf)
};
inline constexpr int kPartCount = 13;

struct DrawRange {
  Part part;
  int page;         // 0-based image index, -1 for parts without an image
  int first_index;  // into indices(); fixed at construction
  int index_count;  // 0 when the part is absent this frame
};

// A run of vertices rewritten by the last update() (for glBufferSubData).
struct VertexSpan {
  int first = 0;
  int count = 0;
};

class BookMesh {
 public:
  // Extra points of each block's top between the binding edge and the first outer node.
  static constexpr int kBindingArc = 5;
  // Screen damage thresholds (see changedBox()): 20 um is a fraction of a pixel for a book
  // filling a 1872-pixel display (about 170 um a pixel).
  static constexpr float kDamageTolerance = 20e-6f;
  static constexpr float kNormalTolerance = 2e-3f;

  // Sizes every buffer for `sim` and builds the first frame. Works for book scenes and for a
  // validation sheet (no midline: the page alone). After construction changedSpans() covers
  // every vertex and changedBox() the whole book (the first upload).
  explicit BookMesh(const sim::Simulation& sim);

  // The leaf travelling between a block and the grip for the next update() (copied; an inactive
  // one only clears it). Book scenes only: a validation sheet never shows one.
  void setTransit(const TransitLeaf& leaf);

  // Rebuilds the vertices from the simulation's current nodes (and the travelling leaf's, as
  // last set). Returns true when anything the renderer shows changed (vertex data or ranges);
  // false for a book at rest. Allocates nothing. Non-finite nodes (a failed step) leave that part
  // as it was last drawn.
  bool update(const sim::Simulation& sim);

  const Vertex* vertices() const { return vertices_.data(); }
  int vertexCount() const { return int(vertices_.size()); }
  const std::uint16_t* indices() const { return indices_.data(); }
  int indexCount() const { return int(indices_.size()); }

  // One range per Part, in Part order (ranges()[int(part)].part == part).
  std::span<const DrawRange> ranges() const { return ranges_; }
  const DrawRange& range(Part part) const { return ranges_[int(part)]; }
  // The page images of this frame (book/leaf_images.h), with the active page counted when it is
  // drawn (a validation sheet, which has no active page, is drawn as one leaf).
  const book::LeafImages& images() const { return images_; }

  // Vertex runs rewritten by the last update() (at most one per group: page, left block, right
  // block, boards, travelling leaf), ascending and disjoint; empty when nothing changed.
  std::span<const VertexSpan> changedSpans() const { return {spans_.data(), std::size_t(span_count_)}; }
  // World-space box of what changed on screen in the last update(): every triangle with a corner
  // that moved, where it was drawn and where it is now (a page that vanished damages where it
  // was). A corner counts as moved once it is kDamageTolerance from where it was last damaged
  // (or its normal turned by more than about kNormalTolerance rad), so sub-pixel creep of a
  // block does not damage the screen every frame but never adds up to more than that. Empty
  // (isEmpty()) when nothing changed on screen.
  const Eigen::AlignedBox3f& changedBox() const { return changed_box_; }
  // Box of everything drawn this frame.
  const Eigen::AlignedBox3f& bookBox() const { return book_box_; }

 private:
  enum Group { kPage, kLeft, kRight, kBoards, kTransit, kGroups };
  struct GroupInfo {
    int first_vertex = 0, vertex_count = 0;
    bool visible = false;
    Eigen::AlignedBox3f box;  // of its vertices when last visible
  };

  void readBlocks(const sim::Simulation& sim);
  bool blocksFinite() const;
  void buildIndices();
  void writePage(const sim::Simulation& sim);
  void writeTransit(const sim::Simulation& sim);
  void writeSheet(GroupInfo& g, const sim::SimParams& p, int leaves, float offset);
  void writeBlock(const sim::Simulation& sim, sim::Side side);
  void writeBoards(const sim::Simulation& sim);
  void setRanges(const sim::Simulation& sim);

  // Sizes (fixed at construction).
  int qx_ = 0, qy_ = 0, cover_ = 0;
  int chain_[2] = {0, 0};  // midline nodes of each block's chain, binding node first
  bool book_ = false;      // blocks to draw (a validation sheet has none)
  bool soft_cover_ = false;
  std::array<sim::BlockSurface, 2> blocks_;  // left, right, as of the last update

  std::vector<Vertex> vertices_, previous_;  // now, and as last reported in changedSpans()
  std::vector<Vertex> shown_;                 // as last counted in changedBox()
  std::vector<std::uint8_t> moved_;
  std::vector<std::uint16_t> indices_;
  std::array<DrawRange, kPartCount> ranges_{};
  TransitLeaf transit_;  // as last set (only `active` when it is not)
  book::LeafImages images_;
  std::array<int, kPartCount> full_count_{};  // index count of each part when present
  std::array<GroupInfo, kGroups> groups_{};
  std::array<VertexSpan, kGroups> spans_{};
  int span_count_ = 0;
  Eigen::AlignedBox3f changed_box_, book_box_;

  // Scratch (sized once): node positions, normals, profiles.
  std::vector<Eigen::Vector3f> nodes_, normals_, top_, bottom_;
  std::vector<Eigen::Vector2f> profile_top_, profile_bottom_;
  std::vector<float> profile_top_s_, profile_bottom_s_;
};

}  // namespace folio::mesh
