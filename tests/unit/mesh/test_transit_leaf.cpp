// The travelling leaf (BookMesh::setTransit, mesh/transit_leaf.h): drawn only while active, a
// closed thin surface of one leaf's thickness, exactly where its nodes say (the lying geometry at
// one end, the page in hand at the other), in the changed spans and the damage box, and no
// allocation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mesh/book_mesh.h"
#include "sim/simulation.h"
#include "support/alloc_counter.h"
#include "support/scenes.h"
#include "unit/mesh/mesh_checks.h"

namespace folio {
namespace {

using mesh::BookMesh;
using mesh::Part;
using mesh::TransitLeaf;
using sim::Side;

std::vector<test::Tri> transitTris(const BookMesh& m) {
  return test::trianglesOf(m, {Part::TransitFront, Part::TransitBack, Part::TransitRim});
}

// The page's nodes as the simulation has them now.
TransitLeaf leafAt(const sim::Simulation& s, float offset = 0.0f) {
  TransitLeaf t;
  t.active = true;
  const int nx = s.gridX() + 1, ny = s.gridY() + 1;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) t.nodes[std::size_t(i * ny + j)] = s.pageNode(i, j).cast<float>();
  t.offset = offset;
  t.recto_image = 12;
  t.verso_image = 13;
  return t;
}

// Positions of a part's vertices, in index order.
std::vector<Eigen::Vector3f> positions(const BookMesh& m, Part part) {
  std::vector<Eigen::Vector3f> out;
  const mesh::DrawRange& r = m.range(part);
  for (int k = r.first_index; k < r.first_index + r.index_count; ++k)
    out.emplace_back(m.vertices()[m.indices()[k]].pos);
  return out;
}

float maxDistance(const std::vector<Eigen::Vector3f>& a, const std::vector<Eigen::Vector3f>& b) {
  if (a.size() != b.size() || a.empty()) return 1e9f;
  float d = 0.0f;
  for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, (a[k] - b[k]).norm());
  return d;
}

class Transit : public ::testing::Test {
 protected:
  void SetUp() override {
    p = test::sampleBook();
    s = sim::createSimulation(p);
    for (int f = 0; f < 1200; ++f)
      if (s->step().at_rest) break;
  }
  // Lifts the right page part of the way through a turn (s of the test hand's arc).
  void lift(double upto, int frames = 20) {
    const int node = p.grid_x * (p.grid_y + 1) + p.grid_y / 2;
    for (int f = 0; f <= frames; ++f) {
      s->setGrab(0, node, test::turnArc(p, upto * f / frames, 0.5 * p.height));
      s->step();
    }
  }
  sim::SimParams p;
  std::unique_ptr<sim::Simulation> s;
};

TEST_F(Transit, ExistsOnlyWhileActiveAndDamagesWhereItIsAndWas) {
  BookMesh m(*s);
  ASSERT_TRUE(s->beginActivePage(Side::Right));
  m.update(*s);
  for (Part part : {Part::TransitFront, Part::TransitBack, Part::TransitRim})
    EXPECT_EQ(m.range(part).index_count, 0);
  const TransitLeaf lying = leafAt(*s);
  lift(0.3);
  m.update(*s);

  // Active: drawn with its own images, its vertices in a changed span, its box in the damage.
  m.setTransit(lying);
  EXPECT_TRUE(m.update(*s));
  for (Part part : {Part::TransitFront, Part::TransitBack, Part::TransitRim})
    EXPECT_GT(m.range(part).index_count, 0);
  EXPECT_EQ(m.range(Part::TransitFront).page, 12);
  EXPECT_EQ(m.range(Part::TransitBack).page, 13);
  EXPECT_EQ(m.range(Part::TransitRim).page, -1);
  const Eigen::AlignedBox3d box = test::boxOf(m, transitTris(m));
  EXPECT_TRUE(m.changedBox().cast<double>().contains(box.min()));
  EXPECT_TRUE(m.changedBox().cast<double>().contains(box.max()));
  EXPECT_TRUE(m.bookBox().cast<double>().contains(box.min()));
  const mesh::DrawRange& front = m.range(Part::TransitFront);
  const int some_vertex = m.indices()[front.first_index];
  bool in_span = false;
  for (const auto& sp : m.changedSpans()) in_span |= some_vertex >= sp.first && some_vertex < sp.first + sp.count;
  EXPECT_TRUE(in_span);
  // The same leaf again, nothing stepped: nothing changes.
  m.setTransit(lying);
  EXPECT_FALSE(m.update(*s));
  EXPECT_TRUE(m.changedSpans().empty());
  // Inactive again: gone, and where it was is damaged although no vertex of it was written.
  m.setTransit(TransitLeaf{});
  EXPECT_TRUE(m.update(*s));
  for (Part part : {Part::TransitFront, Part::TransitBack, Part::TransitRim})
    EXPECT_EQ(m.range(part).index_count, 0);
  EXPECT_TRUE(m.changedBox().cast<double>().contains(box.min()));
  EXPECT_TRUE(m.changedBox().cast<double>().contains(box.max()));
}

TEST_F(Transit, IsAClosedThinSurfaceOfOneLeaf) {
  BookMesh m(*s);
  ASSERT_TRUE(s->beginActivePage(Side::Right));
  ASSERT_TRUE(s->setActiveLeaves(3));  // the grip is thick; the leaf travelling is one leaf
  lift(0.35);
  m.setTransit(leafAt(*s, -float(p.leaf_thickness)));
  m.update(*s);
  const auto tris = transitTris(m);
  EXPECT_EQ(test::closedSurfaceProblem(m, tris), "");
  const double v = test::signedVolume(m, tris);
  EXPECT_NEAR(v / (p.leaf_thickness * p.width * p.height), 1.0, 0.15);
  EXPECT_EQ(test::normalsAgainstFaces(m, tris), 0);
  EXPECT_EQ(test::facesNotOutward(m, tris, 0.1 * p.leaf_thickness), 0);
  // The grip itself stays three leaves thick.
  const auto page = test::trianglesOf(m, {Part::PageFront, Part::PageBack, Part::PageRim});
  EXPECT_NEAR(test::signedVolume(m, page) / (3 * p.leaf_thickness * p.width * p.height), 1.0, 0.15);
  // Its rim stripes once: one leaf.
  float lo = 1e9f, hi = -1e9f;
  for (const auto& t : test::trianglesOf(m, {Part::TransitRim}))
    for (int c = 0; c < 3; ++c) {
      lo = std::min(lo, m.vertices()[t.v[c]].uv[1]);
      hi = std::max(hi, m.vertices()[t.v[c]].uv[1]);
    }
  EXPECT_EQ(lo, 0.0f);
  EXPECT_EQ(hi, 1.0f);
}

// The reader interpolates nodes between the lying geometry (s = 0) and the page (s = 1); the
// mesh puts the leaf exactly there: the page's own surfaces as they were when it was lifted, and
// as they are now.
TEST_F(Transit, LiesAtTheSavedGeometryAndAtThePage) {
  BookMesh m(*s);
  ASSERT_TRUE(s->beginActivePage(Side::Right));
  m.update(*s);
  const TransitLeaf lying = leafAt(*s);
  const auto lying_front = positions(m, Part::PageFront), lying_back = positions(m, Part::PageBack);
  ASSERT_FALSE(lying_front.empty());
  lift(0.3);
  m.update(*s);
  const TransitLeaf held = leafAt(*s);
  auto between = [&](float r) {
    TransitLeaf t = lying;
    for (std::size_t k = 0; k < t.nodes.size(); ++k) t.nodes[k] = lying.nodes[k] + r * (held.nodes[k] - lying.nodes[k]);
    return t;
  };
  m.setTransit(between(0.0f));
  m.update(*s);
  EXPECT_LT(maxDistance(positions(m, Part::TransitFront), lying_front), 1e-7f);
  EXPECT_LT(maxDistance(positions(m, Part::TransitBack), lying_back), 1e-7f);
  // Well away from the page now: the page has risen.
  EXPECT_GT(maxDistance(positions(m, Part::TransitFront), positions(m, Part::PageFront)), 0.02f);
  m.setTransit(between(1.0f));
  m.update(*s);
  EXPECT_LT(maxDistance(positions(m, Part::TransitFront), positions(m, Part::PageFront)), 1e-6f);
  EXPECT_LT(maxDistance(positions(m, Part::TransitBack), positions(m, Part::PageBack)), 1e-6f);
  // Half way: between the two, above the block and below the page at its fore-edge.
  m.setTransit(between(0.5f));
  m.update(*s);
  const Eigen::AlignedBox3d mid = test::boxOf(m, transitTris(m));
  const Eigen::AlignedBox3d page = test::boxOf(m, test::trianglesOf(m, {Part::PageFront}));
  EXPECT_GT(mid.max().y(), lying_front[0].y() + 0.01);
  EXPECT_LT(mid.max().y(), page.max().y() - 0.01);

  // In a grip of two, the offset moves the leaf to its place: half a leaf below the grip's
  // mid-surface its top face is that mid-surface, and its bottom face the grip's.
  ASSERT_TRUE(s->setActiveLeaves(2));
  m.setTransit(leafAt(*s, -0.5f * float(p.leaf_thickness)));
  m.update(*s);
  EXPECT_LT(maxDistance(positions(m, Part::TransitBack), positions(m, Part::PageBack)), 2e-6f);
}

TEST_F(Transit, ASheetNeverShowsOne) {
  const sim::SimParams sp = test::sceneFromText(
      "[sheet]\nwidth_mm = 150\nheight_mm = 100\nclamp = x0\n[sim]\ngrid = 8x6\n");
  auto sheet = sim::createSimulation(sp);
  BookMesh m(*sheet);
  m.setTransit(leafAt(*sheet));
  m.update(*sheet);
  EXPECT_EQ(m.range(Part::TransitFront).index_count, 0);
  EXPECT_GT(m.range(Part::PageFront).index_count, 0);
}

TEST_F(Transit, SettingAndMeshingItAllocatesNothing) {
  BookMesh m(*s);
  ASSERT_TRUE(s->beginActivePage(Side::Right));
  const TransitLeaf lying = leafAt(*s);
  TransitLeaf t = lying;
  const int node = p.grid_x * (p.grid_y + 1) + p.grid_y / 2;
  const long before = test::allocationCount();
  int shown = 0;
  for (int f = 0; f < 30; ++f) {
    s->setGrab(0, node, test::turnArc(p, 0.01 * f, 0.5 * p.height));
    s->step();
    const float r = float(f) / 15.0f;
    t.active = f < 15;
    const int nx = s->gridX() + 1, ny = s->gridY() + 1;
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < ny; ++j) {
        const std::size_t k = std::size_t(i * ny + j);
        t.nodes[k] = lying.nodes[k] + r * (s->pageNode(i, j).cast<float>() - lying.nodes[k]);
      }
    m.setTransit(t);
    m.update(*s);
    shown += m.range(Part::TransitFront).index_count > 0;
  }
  EXPECT_EQ(test::allocationCount() - before, 0);
  EXPECT_EQ(shown, 15);
}

}  // namespace
}  // namespace folio
