// BookMesh geometry: closed and outward blocks, boards and page; sheared block ends of equal top
// and bottom length; thickness from the leaf count; UV ranges and page numbers; damage.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "mesh/book_mesh.h"
#include "reader/turn_lifecycle.h"
#include "sim/simulation.h"
#include "support/scenes.h"
#include "unit/mesh/mesh_checks.h"

namespace folio {
namespace {

using mesh::BookMesh;
using mesh::Part;
using sim::Side;

std::vector<test::Tri> solid(const BookMesh& m, Side side) {
  return side == Side::Left ? test::trianglesOf(m, {Part::LeftTop, Part::LeftEdges, Part::LeftBottom})
                            : test::trianglesOf(m, {Part::RightTop, Part::RightEdges, Part::RightBottom});
}

// Runs until the blocks are at rest (the sample book settles from its flat start).
void settle(sim::Simulation& s, int max_frames = 1200) {
  for (int f = 0; f < max_frames; ++f)
    if (s.step().at_rest) return;
}

// Turns the right block's top leaf over to the left with the test hand and lets it merge.
bool turnPage(sim::Simulation& s, BookMesh* m = nullptr) {
  const sim::SimParams& p = s.params();
  if (!s.beginActivePage(Side::Right)) return false;
  const int node = p.grid_x * (p.grid_y + 1) + (p.grid_y / 2);  // fore-edge, middle row
  for (int f = 0; f <= 45; ++f) {
    s.setGrab(0, node, test::turnArc(p, f / 45.0, 0.5 * p.height));
    s.step();
    if (m) m->update(s);
  }
  s.releaseGrab(0);
  reader::TurnLifecycle turns;  // merges the page once it lies still, as the reader does
  for (int f = 0; f < 1500 && s.hasActivePage(); ++f) {
    turns.step(s);
    if (m) m->update(s);
  }
  settle(s);
  return !s.hasActivePage();
}

// The profile of a part at z = 0: its edges with both ends on z = 0, walked into a polyline from
// the end nearest the binding (|x| smallest).
std::vector<Eigen::Vector2d> profileAtHead(const BookMesh& m, Part part) {
  const auto tris = test::trianglesOf(m, {part});
  std::map<std::array<float, 2>, std::set<std::array<float, 2>>> adj;
  for (const auto& t : tris)
    for (int c = 0; c < 3; ++c) {
      const float* a = m.vertices()[t.v[c]].pos;
      const float* b = m.vertices()[t.v[(c + 1) % 3]].pos;
      if (a[2] != 0.0f || b[2] != 0.0f) continue;
      const std::array<float, 2> ka{a[0], a[1]}, kb{b[0], b[1]};
      if (ka == kb) continue;
      adj[ka].insert(kb);
      adj[kb].insert(ka);
    }
  std::vector<Eigen::Vector2d> out;
  std::array<float, 2> start{};
  float best = 1e9f;
  for (const auto& [k, n] : adj)
    if (n.size() == 1 && std::abs(k[0]) < best) {
      best = std::abs(k[0]);
      start = k;
    }
  if (best == 1e9f) return out;
  std::set<std::array<float, 2>> seen;
  std::array<float, 2> cur = start;
  for (;;) {
    out.emplace_back(cur[0], cur[1]);
    seen.insert(cur);
    bool moved = false;
    for (const auto& nb : adj[cur])
      if (!seen.count(nb)) {
        cur = nb;
        moved = true;
        break;
      }
    if (!moved) break;
  }
  return out;
}

double length(const std::vector<Eigen::Vector2d>& pts, int from = 0) {
  double s = 0;
  for (std::size_t k = std::size_t(from) + 1; k < pts.size(); ++k) s += (pts[k] - pts[k - 1]).norm();
  return s;
}

double distanceToPolyline(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& line) {
  double best = 1e9;
  for (std::size_t k = 0; k + 1 < line.size(); ++k) {
    const Eigen::Vector2d a = line[k], d = line[k + 1] - a;
    const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + t * d - p).norm());
  }
  return best;
}

// Median distance of the bottom leaf's interior nodes to the top leaf (the block's thickness).
double measuredThickness(const BookMesh& m, Side side) {
  const auto top = profileAtHead(m, side == Side::Left ? Part::LeftTop : Part::RightTop);
  const auto bottom = profileAtHead(m, side == Side::Left ? Part::LeftBottom : Part::RightBottom);
  std::vector<double> d;
  // bottom[0] is the top's binding end (the binding face), bottom[1] the binding node.
  for (std::size_t k = 3; k + 2 < bottom.size(); ++k) d.push_back(distanceToPolyline(bottom[k], top));
  std::sort(d.begin(), d.end());
  return d.empty() ? 0.0 : d[d.size() / 2];
}

class MeshSampleBook : public ::testing::Test {
 protected:
  void SetUp() override {
    p = test::sampleBook();
    s = sim::createSimulation(p);
    settle(*s);
  }
  sim::SimParams p;
  std::unique_ptr<sim::Simulation> s;
};

TEST_F(MeshSampleBook, BlocksAreClosedAndOutward) {
  BookMesh m(*s);
  for (Side side : {Side::Left, Side::Right}) {
    SCOPED_TRACE(side == Side::Left ? "left" : "right");
    const auto tris = solid(m, side);
    EXPECT_EQ(test::closedSurfaceProblem(m, tris), "");
    // Volume: thickness x page width x page height (top and bottom both W long).
    const double T = (side == Side::Left ? s->leftLeaves() : s->rightLeaves()) * p.leaf_thickness;
    const double v = test::signedVolume(m, tris);
    EXPECT_GT(v, 0.0);
    EXPECT_NEAR(v / (T * p.width * p.height), 1.0, 0.1);
    EXPECT_EQ(test::facesNotOutward(m, tris, 1e-5), 0);
    EXPECT_EQ(test::normalsAgainstFaces(m, tris), 0);
  }
  // Absent parts: no active page.
  EXPECT_EQ(m.range(Part::PageFront).index_count, 0);
  EXPECT_EQ(m.range(Part::PageRim).index_count, 0);
  // The sample book's soft cover is drawn too (see SoftCoverLiesUnderTheBlocks).
  EXPECT_GT(m.range(Part::Boards).index_count, 0);
}

TEST_F(MeshSampleBook, SoftCoverLiesUnderTheBlocks) {
  ASSERT_EQ(p.cover, book::CoverType::Soft);
  BookMesh m(*s);
  const auto cover = test::trianglesOf(m, {Part::Boards});
  // Prisms over rings of 2n points have 8n - 4 triangles: left and right cards, spine strip.
  sim::BlockSurface left, right;
  s->blockSurface(Side::Left, left);
  s->blockSurface(Side::Right, right);
  const int nl = left.count, nr = right.count;
  ASSERT_EQ(int(cover.size()), (8 * nl - 4) + (8 * nr - 4) + 12);
  const std::size_t cut[4] = {0, std::size_t(8 * nl - 4), std::size_t(8 * nl - 4 + 8 * nr - 4), cover.size()};
  for (int b = 0; b < 3; ++b) {
    SCOPED_TRACE(b);
    const std::vector<test::Tri> piece(cover.begin() + cut[b], cover.begin() + cut[b + 1]);
    EXPECT_EQ(test::closedSurfaceProblem(m, piece), "");
    EXPECT_EQ(test::facesNotOutward(m, piece, 0.1 * p.cover_thickness), 0);
    EXPECT_EQ(test::normalsAgainstFaces(m, piece), 0);
    const Eigen::AlignedBox3d bb = test::boxOf(m, piece);
    EXPECT_NEAR(bb.min()[1], 0.0, 0.05 * p.cover_thickness);  // on the table
    EXPECT_NEAR(bb.min()[2], 0.0, 1e-7);                      // flush with the leaves
    EXPECT_NEAR(bb.max()[2], p.height, 1e-6);
    if (b < 2) {  // a card as large as a leaf
      EXPECT_NEAR(test::signedVolume(m, piece) / (p.cover_thickness * p.width * p.height), 1.0, 0.05);
    }
  }
}

TEST_F(MeshSampleBook, BlockEndsAreShearedWithEqualTopAndBottom) {
  BookMesh m(*s);
  for (Side side : {Side::Left, Side::Right}) {
    SCOPED_TRACE(side == Side::Left ? "left" : "right");
    const auto top = profileAtHead(m, side == Side::Left ? Part::LeftTop : Part::RightTop);
    const auto bottom = profileAtHead(m, side == Side::Left ? Part::LeftBottom : Part::RightBottom);
    ASSERT_GE(top.size(), 4u);
    ASSERT_GE(bottom.size(), 4u);
    // The bottom profile starts with the binding face (top's binding end -> binding node).
    EXPECT_LT((bottom[0] - top[0]).norm(), 1e-7);
    const double top_len = length(top), bottom_len = length(bottom, 1);
    EXPECT_NEAR(top_len, p.width, 1e-5);
    EXPECT_NEAR(bottom_len, p.width, 1e-5);
    // Sheared: the top leaf, wrapped round the binding, ends short of the bottom one, by about
    // a quarter turn of radius T (pi/2 T), measured along the bottom's last segment.
    const double T = (side == Side::Left ? s->leftLeaves() : s->rightLeaves()) * p.leaf_thickness;
    const Eigen::Vector2d bm = bottom.back(), dir = (bm - bottom[bottom.size() - 2]).normalized();
    const double shear = -(top.back() - bm).dot(dir);
    EXPECT_GT(shear, 0.8 * T);
    EXPECT_LT(shear, 2.2 * T);
    // From the binding edge to the first outer node the top is the simulation's top surface
    // (a page in hand lies on it): kBindingArc points on the straight line between them.
    const std::size_t A = BookMesh::kBindingArc;
    ASSERT_GT(top.size(), A + 1);
    const Eigen::Vector2d a = top[0], d = (top[A + 1] - top[0]).normalized();
    for (std::size_t k = 1; k <= A; ++k) {
      const Eigen::Vector2d r = top[k] - a;
      EXPECT_LT(std::abs(r.x() * d.y() - r.y() * d.x()), 1e-6) << "point " << k;
    }
    EXPECT_NEAR((top[A + 1] - bottom[2]).norm(), T, 0.02 * T);  // the first outer node, offset by T
  }
}

TEST_F(MeshSampleBook, ThicknessFollowsTheLeafCount) {
  BookMesh m(*s);
  const double tl = measuredThickness(m, Side::Left), tr = measuredThickness(m, Side::Right);
  EXPECT_NEAR(tl / (s->leftLeaves() * p.leaf_thickness), 1.0, 0.01);
  EXPECT_NEAR(tr / (s->rightLeaves() * p.leaf_thickness), 1.0, 0.01);
  const int left = s->leftLeaves();
  ASSERT_TRUE(turnPage(*s, &m));
  ASSERT_EQ(s->leftLeaves(), left + 1);
  m.update(*s);
  const double tl2 = measuredThickness(m, Side::Left), tr2 = measuredThickness(m, Side::Right);
  // One leaf moved from right to left: +-1 leaf thickness, to a tenth of a leaf.
  EXPECT_NEAR((tl2 - tl) / p.leaf_thickness, 1.0, 0.1);
  EXPECT_NEAR((tr2 - tr) / p.leaf_thickness, -1.0, 0.1);
  // The page numbers follow: left shows the verso of leaf L-1, right the recto of leaf L.
  EXPECT_EQ(m.range(Part::LeftTop).page, 2 * (left + 1) - 1);
  EXPECT_EQ(m.range(Part::RightTop).page, 2 * (left + 1));
  EXPECT_EQ(test::closedSurfaceProblem(m, solid(m, Side::Left)), "");
}

// Min and max of one uv coordinate over a part's triangles.
std::pair<float, float> uvRange(const BookMesh& m, Part part, int c) {
  float lo = 1e9f, hi = -1e9f;
  for (const auto& t : test::trianglesOf(m, {part}))
    for (int k = 0; k < 3; ++k) {
      lo = std::min(lo, m.vertices()[t.v[k]].uv[c]);
      hi = std::max(hi, m.vertices()[t.v[k]].uv[c]);
    }
  return {lo, hi};
}

// Sign of the correlation of a uv coordinate with a world axis over a part's vertices.
double uvTrend(const BookMesh& m, Part part, int c, int axis) {
  std::set<int> vs;
  for (const auto& t : test::trianglesOf(m, {part}))
    for (int k = 0; k < 3; ++k) vs.insert(t.v[k]);
  double su = 0, sx = 0, sux = 0, n = 0;
  for (int v : vs) {
    const double u = m.vertices()[v].uv[c], x = m.vertices()[v].pos[axis];
    su += u;
    sx += x;
    sux += u * x;
    n += 1;
  }
  return sux / n - (su / n) * (sx / n);
}

TEST_F(MeshSampleBook, TexturesCoverPagesAndStripeEdgesPerLeaf) {
  ASSERT_TRUE(s->beginActivePage(Side::Right));
  s->step();
  BookMesh m(*s);
  for (Part part : {Part::PageFront, Part::PageBack, Part::LeftTop, Part::RightTop}) {
    SCOPED_TRACE(int(part));
    for (int c = 0; c < 2; ++c) {
      const auto [lo, hi] = uvRange(m, part, c);
      EXPECT_NEAR(lo, 0.0f, 1e-5f);
      EXPECT_NEAR(hi, 1.0f, 1e-4f);
    }
    // v runs down the image from the head (Z = 0).
    EXPECT_GT(uvTrend(m, part, 1, 2), 0.0);
  }
  // u from the binding to the fore-edge on the right-hand sides (x grows with u while they lie
  // right), from the fore-edge to the binding on the left ones.
  EXPECT_GT(uvTrend(m, Part::PageFront, 0, 0), 0.0);
  EXPECT_GT(uvTrend(m, Part::RightTop, 0, 0), 0.0);
  EXPECT_GT(uvTrend(m, Part::LeftTop, 0, 0), 0.0);
  EXPECT_LT(uvTrend(m, Part::PageBack, 0, 0), 0.0);  // lying on the right, it faces down
  // Edge stripes: across the thickness 0..leaves of the part.
  const auto [l0, l1] = uvRange(m, Part::LeftEdges, 1);
  EXPECT_EQ(l0, 0.0f);
  EXPECT_EQ(l1, float(s->leftLeaves()));
  const auto [r0, r1] = uvRange(m, Part::RightEdges, 1);
  EXPECT_EQ(r0, 0.0f);
  EXPECT_EQ(r1, float(s->rightLeaves()));
  const auto [p0, p1] = uvRange(m, Part::PageRim, 1);
  EXPECT_EQ(p0, 0.0f);
  EXPECT_EQ(p1, 1.0f);
  // Page images: leaves L.. on the page, right block's top past it.
  const int L = s->leftLeaves();
  EXPECT_EQ(m.range(Part::PageFront).page, 2 * L);
  EXPECT_EQ(m.range(Part::PageBack).page, 2 * L + 1);
  EXPECT_EQ(m.range(Part::LeftTop).page, 2 * L - 1);
  EXPECT_EQ(m.range(Part::RightTop).page, 2 * L + 2);
  EXPECT_EQ(m.range(Part::Boards).page, -1);
  // Parts in Part order, ascending and disjoint, inside the index buffer; the parts drawn here
  // are contiguous (the absent travelling leaf's come last).
  int next = 0;
  for (int k = 0; k < mesh::kPartCount; ++k) {
    EXPECT_EQ(int(m.ranges()[k].part), k);
    if (k <= int(Part::Boards)) {
      EXPECT_EQ(m.ranges()[k].first_index, next);
    }
    EXPECT_GE(m.ranges()[k].first_index, next);
    next = m.ranges()[k].first_index + m.ranges()[k].index_count;
  }
  EXPECT_EQ(m.range(Part::TransitFront).index_count, 0);
  EXPECT_LE(next, m.indexCount());
  for (int k = 0; k < m.indexCount(); ++k) ASSERT_LT(int(m.indices()[k]), m.vertexCount());
}

TEST_F(MeshSampleBook, MidTurnPageIsClosedThinAndDamaged) {
  BookMesh m(*s);
  ASSERT_TRUE(s->beginActivePage(Side::Right));
  const int node = p.grid_x * (p.grid_y + 1) + p.grid_y / 2;
  Eigen::AlignedBox3d page_before;
  Eigen::AlignedBox3f book_before;
  page_before.setEmpty();
  for (int f = 0; f <= 22; ++f) {
    s->setGrab(0, node, test::turnArc(p, f / 45.0, 0.5 * p.height));
    s->step();
    if (f == 21) {
      m.update(*s);
      page_before = test::boxOf(m, test::trianglesOf(m, {Part::PageFront, Part::PageBack}));
      book_before = m.bookBox();
    }
  }
  EXPECT_TRUE(m.update(*s));
  const auto page = test::trianglesOf(m, {Part::PageFront, Part::PageBack, Part::PageRim});
  EXPECT_EQ(test::closedSurfaceProblem(m, page), "");
  // Thin and as large as a leaf: volume = t W H.
  const double v = test::signedVolume(m, page);
  EXPECT_NEAR(v / (p.leaf_thickness * p.width * p.height), 1.0, 0.15);
  EXPECT_EQ(test::normalsAgainstFaces(m, page), 0);
  EXPECT_EQ(test::facesNotOutward(m, page, 0.1 * p.leaf_thickness), 0);
  // Standing up mid-turn: the page rises well above the blocks.
  const Eigen::AlignedBox3d now = test::boxOf(m, page);
  EXPECT_GT(now.max()[1], 0.3 * p.width);
  // Each row from the binding is as long as the page on both sheets.
  const int ny = p.grid_y + 1;
  for (int j = 0; j < ny; ++j) {
    double front = 0;
    for (int i = 0; i < p.grid_x; ++i)
      front += (test::posOf(m, (i + 1) * ny + j) - test::posOf(m, i * ny + j)).norm();
    EXPECT_NEAR(front, p.width, 1e-5);
  }
  // The damage box holds where the page was and where it is.
  const Eigen::AlignedBox3f& d = m.changedBox();
  ASSERT_FALSE(d.isEmpty());
  EXPECT_TRUE(d.cast<double>().contains(now.min()) && d.cast<double>().contains(now.max()));
  EXPECT_TRUE(d.cast<double>().contains(page_before.min()) && d.cast<double>().contains(page_before.max()));
  const Eigen::AlignedBox3f both = m.bookBox().merged(book_before);
  EXPECT_TRUE(both.contains(d.min()) && both.contains(d.max()));
  // ... and not the whole book: the far ends of the blocks did not move.
  EXPECT_LT(d.volume(), m.bookBox().volume());
  // The changed spans include the page's vertices and lie inside the buffer.
  bool page_span = false;
  for (const auto& sp : m.changedSpans()) {
    EXPECT_GE(sp.first, 0);
    EXPECT_LE(sp.first + sp.count, m.vertexCount());
    page_span |= sp.first == 0 && sp.count > 0;
  }
  EXPECT_TRUE(page_span);
}

TEST_F(MeshSampleBook, NothingChangesAtRest) {
  BookMesh m(*s);
  EXPECT_FALSE(m.changedSpans().empty());  // the first upload
  m.update(*s);
  for (int f = 0; f < 10; ++f) {
    const sim::StepInfo info = s->step();
    ASSERT_TRUE(info.at_rest);
    EXPECT_FALSE(m.update(*s));
    EXPECT_TRUE(m.changedSpans().empty());
    EXPECT_TRUE(m.changedBox().isEmpty());
  }
  // ... and a page picked up is a change (the page appears over the right block).
  ASSERT_TRUE(s->beginActivePage(Side::Right));
  EXPECT_TRUE(m.update(*s));
  EXPECT_FALSE(m.changedBox().isEmpty());
  EXPECT_GT(m.range(Part::PageFront).index_count, 0);
}

TEST_F(MeshSampleBook, VanishingPageDamagesWhereItWas) {
  BookMesh m(*s);
  ASSERT_TRUE(s->beginActivePage(Side::Right));
  s->step();
  m.update(*s);
  const Eigen::AlignedBox3d page = test::boxOf(m, test::trianglesOf(m, {Part::PageFront}));
  // Let it lie until it merges back into the right block.
  bool merged = false;
  reader::TurnLifecycle turns;
  for (int f = 0; f < 1500 && !merged; ++f) {
    merged = turns.step(*s).merged;
    m.update(*s);
  }
  ASSERT_TRUE(merged);
  EXPECT_EQ(m.range(Part::PageFront).index_count, 0);
  EXPECT_TRUE(m.changedBox().cast<double>().contains(page.min()));
  EXPECT_TRUE(m.changedBox().cast<double>().contains(page.max()));
}

TEST(MeshHardCover, BoardsAreClosedBoxesPastTheLeaves) {
  const sim::SimParams p = test::sceneFromText(
      "[book]\nleaves = 120\nwidth_mm = 148\nheight_mm = 210\n[cover]\ntype = hard\n[sim]\ngrid = 8x6\n");
  auto s = sim::createSimulation(p);
  settle(*s);
  BookMesh m(*s);
  const auto boards = test::trianglesOf(m, {Part::Boards});
  ASSERT_EQ(boards.size(), 36u);
  for (int b = 0; b < 3; ++b) {
    const std::vector<test::Tri> box(boards.begin() + 12 * b, boards.begin() + 12 * (b + 1));
    EXPECT_EQ(test::closedSurfaceProblem(m, box), "");
    EXPECT_GT(test::signedVolume(m, box), 0.0);
    EXPECT_EQ(test::facesNotOutward(m, box, 1e-5), 0);
    EXPECT_EQ(test::normalsAgainstFaces(m, box), 0);
    const Eigen::AlignedBox3d bb = test::boxOf(m, box);
    EXPECT_NEAR(bb.min()[2], -p.cover_overhang, 1e-6);
    EXPECT_NEAR(bb.max()[2], p.height + p.cover_overhang, 1e-6);
  }
  // The two boards: thickness x (width + overhang) x (height + 2 overhang).
  for (int b = 0; b < 2; ++b) {
    const std::vector<test::Tri> box(boards.begin() + 12 * b, boards.begin() + 12 * (b + 1));
    const double expected = p.cover_thickness * (p.width + p.cover_overhang) * (p.height + 2 * p.cover_overhang);
    EXPECT_NEAR(test::signedVolume(m, box) / expected, 1.0, 0.1);
  }
  // The blocks rest on the boards: nothing of a block is lower than the boards' top at the
  // fore-edge side, and the blocks stay closed.
  for (Side side : {Side::Left, Side::Right}) EXPECT_EQ(test::closedSurfaceProblem(m, solid(m, side)), "");
  EXPECT_TRUE(m.bookBox().contains(test::boxOf(m, boards).min().cast<float>()));
}

TEST(MeshSheet, PageAloneWithoutBlocks) {
  const sim::SimParams p = test::sceneFromText(
      "[sheet]\nwidth_mm = 150\nheight_mm = 100\nclamp = x0\nclamp_angle_deg = 10\n[sim]\ngrid = 8x6\n");
  auto s = sim::createSimulation(p);
  for (int f = 0; f < 30; ++f) s->step();
  BookMesh m(*s);
  EXPECT_GT(m.range(Part::PageFront).index_count, 0);
  EXPECT_EQ(m.range(Part::LeftTop).index_count, 0);
  EXPECT_EQ(m.range(Part::RightEdges).index_count, 0);
  const auto page = test::trianglesOf(m, {Part::PageFront, Part::PageBack, Part::PageRim});
  EXPECT_EQ(test::closedSurfaceProblem(m, page), "");
  EXPECT_GT(test::signedVolume(m, page), 0.0);
}

TEST(MeshSizes, EveryBuiltInGridFitsUint16) {
  for (const char* grid : {"5x4", "8x6", "11x8", "16x12", "22x16"}) {
    SCOPED_TRACE(grid);
    const sim::SimParams p = test::sceneFromText(std::string("[book]\nleaves = 50\n[cover]\ntype = hard\n[sim]\ngrid = ") +
                                                 grid + "\nmidline_nodes = 63\n");
    auto s = sim::createSimulation(p);
    ASSERT_TRUE(s->beginActivePage(Side::Left));
    BookMesh m(*s);
    EXPECT_LE(m.vertexCount(), 65536);
    for (int k = 0; k < m.indexCount(); ++k) ASSERT_LT(int(m.indices()[k]), m.vertexCount());
    EXPECT_EQ(test::closedSurfaceProblem(m, solid(m, Side::Left)), "");
    EXPECT_EQ(test::closedSurfaceProblem(m, solid(m, Side::Right)), "");
    EXPECT_EQ(test::closedSurfaceProblem(m, test::trianglesOf(m, {Part::PageFront, Part::PageBack, Part::PageRim})), "");
  }
}

}  // namespace
}  // namespace folio
