// BookMesh at the edges of the book and of the simulation: an empty block, the first page
// turned onto it, several leaves held at once, and non-finite nodes from a failed step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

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

std::vector<test::Tri> pageSolid(const BookMesh& m) {
  return test::trianglesOf(m, {Part::PageFront, Part::PageBack, Part::PageRim});
}

TEST(MeshEdgeCases, EmptyLeftBlockThenFirstLeafTurned) {
  const sim::SimParams p = test::sceneFromText("[book]\nleaves = 40\nopen_at_leaf = 0\n[sim]\ngrid = 8x6\n");
  auto s = sim::createSimulation(p);
  BookMesh m(*s);
  EXPECT_EQ(m.range(Part::LeftTop).index_count, 0);
  EXPECT_EQ(m.range(Part::LeftEdges).index_count, 0);
  EXPECT_EQ(m.range(Part::LeftTop).page, -1);
  EXPECT_EQ(m.range(Part::RightTop).page, 0);  // recto of leaf 0
  ASSERT_TRUE(s->beginActivePage(Side::Right));
  const int node = p.grid_x * (p.grid_y + 1) + p.grid_y / 2;
  for (int f = 0; f <= 45; ++f) {
    s->setGrab(0, node, test::turnArc(p, f / 45.0, 0.5 * p.height));
    s->step();
    m.update(*s);
    if (f == 20) {
      EXPECT_EQ(m.range(Part::PageFront).page, 0);
      EXPECT_EQ(m.range(Part::PageBack).page, 1);
      EXPECT_EQ(m.range(Part::RightTop).page, 2);
    }
  }
  s->releaseGrab(0);
  reader::TurnLifecycle turns;  // merges the page once it lies still, as the reader does
  for (int f = 0; f < 1500 && s->hasActivePage(); ++f) {
    turns.step(*s);
    m.update(*s);
  }
  ASSERT_EQ(s->leftLeaves(), 1);
  m.update(*s);
  ASSERT_GT(m.range(Part::LeftTop).index_count, 0);
  EXPECT_EQ(m.range(Part::LeftTop).page, 1);  // verso of leaf 0
  const auto left = test::trianglesOf(m, {Part::LeftTop, Part::LeftEdges, Part::LeftBottom});
  EXPECT_EQ(test::closedSurfaceProblem(m, left), "");
  EXPECT_NEAR(test::signedVolume(m, left) / (p.leaf_thickness * p.width * p.height), 1.0, 0.1);
}

TEST(MeshEdgeCases, SeveralLeavesHeldMakeAThickPage) {
  const sim::SimParams p = test::sampleBook();
  auto s = sim::createSimulation(p);
  const int L = s->leftLeaves();
  ASSERT_TRUE(s->beginActivePage(Side::Right, 12));
  s->step();
  BookMesh m(*s);
  const auto page = pageSolid(m);
  EXPECT_EQ(test::closedSurfaceProblem(m, page), "");
  EXPECT_NEAR(test::signedVolume(m, page) / (12 * p.leaf_thickness * p.width * p.height), 1.0, 0.1);
  EXPECT_EQ(test::facesNotOutward(m, page, p.leaf_thickness), 0);
  EXPECT_EQ(m.range(Part::PageFront).page, 2 * L);
  EXPECT_EQ(m.range(Part::PageBack).page, 2 * (L + 11) + 1);
  EXPECT_EQ(m.range(Part::RightTop).page, 2 * (L + 12));
  float v_max = 0;
  for (const auto& t : test::trianglesOf(m, {Part::PageRim}))
    for (int c = 0; c < 3; ++c) v_max = std::max(v_max, m.vertices()[t.v[c]].uv[1]);
  EXPECT_EQ(v_max, 12.0f);  // rim stripes: one per held leaf
}

// Delegates to a real simulation; can report non-finite page nodes and block surfaces.
class FaultySim final : public sim::Simulation {
 public:
  explicit FaultySim(sim::Simulation& s) : s_(s) {}
  bool broken = false;
  sim::StepInfo step() override { return s_.step(); }
  const sim::SimParams& params() const override { return s_.params(); }
  int gridX() const override { return s_.gridX(); }
  int gridY() const override { return s_.gridY(); }
  bool hasActivePage() const override { return s_.hasActivePage(); }
  bool beginActivePage(Side side, int leaves) override { return s_.beginActivePage(side, leaves); }
  int activeLeaves() const override { return s_.activeLeaves(); }
  Side activeSource() const override { return s_.activeSource(); }
  bool setActiveLeaves(int n) override { return s_.setActiveLeaves(n); }
  Side mergeActivePage() override { return s_.mergeActivePage(); }
  int leftLeaves() const override { return s_.leftLeaves(); }
  int rightLeaves() const override { return s_.rightLeaves(); }
  void setGrab(int slot, int node, const Eigen::Vector3d& t) override { s_.setGrab(slot, node, t); }
  void setGrabPoint(int slot, int node, double a, double b, const Eigen::Vector3d& t) override {
    s_.setGrabPoint(slot, node, a, b, t);
  }
  void releaseGrab(int slot) override { s_.releaseGrab(slot); }
  void cancelGrab(int slot) override { s_.cancelGrab(slot); }
  bool grabbed() const override { return s_.grabbed(); }
  Eigen::Vector3d pageNode(int i, int j) const override { return broken ? nan() : s_.pageNode(i, j); }
  int coverCount() const override { return s_.coverCount(); }
  Eigen::Vector3d coverNode(int k) const override { return s_.coverNode(k); }
  void blockSurface(Side side, sim::BlockSurface& out) const override {
    s_.blockSurface(side, out);
    if (!broken) return;
    for (int k = 0; k < out.count; ++k) out.midline[k] = out.top[k] = nan().head<2>();
  }
  double blockThickness(Side side) const override { return s_.blockThickness(side); }
  double tableHeight() const override { return s_.tableHeight(); }

 private:
  static Eigen::Vector3d nan() { return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()); }
  sim::Simulation& s_;
};

TEST(MeshEdgeCases, NonFiniteNodesKeepTheLastGoodFrame) {
  const sim::SimParams p = test::sceneFromText("[book]\nleaves = 100\n[cover]\ntype = hard\n[sim]\ngrid = 8x6\n");
  auto real = sim::createSimulation(p);
  FaultySim s(*real);
  ASSERT_TRUE(s.beginActivePage(Side::Right, 1));
  s.step();
  BookMesh m(s);
  const std::vector<mesh::Vertex> good(m.vertices(), m.vertices() + m.vertexCount());
  s.broken = true;
  m.update(s);
  for (int v = 0; v < m.vertexCount(); ++v)
    for (int c = 0; c < 3; ++c) ASSERT_TRUE(std::isfinite(m.vertices()[v].pos[c])) << v;
  EXPECT_EQ(std::memcmp(good.data(), m.vertices(), good.size() * sizeof(mesh::Vertex)), 0);
  EXPECT_GT(m.range(Part::PageFront).index_count, 0);
  EXPECT_TRUE(m.changedBox().isEmpty() || m.changedBox().min().allFinite());
  EXPECT_TRUE(m.bookBox().min().allFinite() && m.bookBox().max().allFinite());
  s.broken = false;
  m.update(s);  // recovers
  EXPECT_EQ(test::closedSurfaceProblem(m, pageSolid(m)), "");
}

}  // namespace
}  // namespace folio
