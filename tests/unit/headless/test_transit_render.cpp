// Screenshots of the leaf travelling between the right block and a grip held above it (finger
// bookmarking): the leaf shows its own recto where it hides the block, exactly where the mesh
// puts it; damage covers it appearing and vanishing, and partial redraws equal full ones.
#include <gtest/gtest.h>

#include "unit/headless/book_scene.h"

namespace folio {
namespace transit_render_test {  // its own: the test binary compiles its files together
namespace {

using mesh::Part;
using test::BookOnScreen;

constexpr int kLeaves = 8, kOpen = 4, kImages = 2 * kLeaves;
constexpr int kW = 320, kH = 240;

// Redraws only the damage and checks it against a full redraw and against the frame before.
// Returns the pixels that changed.
long checkDamage(BookOnScreen& b, const std::vector<std::uint8_t>& before, const char* what) {
  const Rect damage = b.renderer->damage(*b.mesh, b.camera);
  b.display->beginFrame();
  b.renderer->draw(*b.mesh, b.camera, &damage);
  b.display->present(&damage);
  const std::vector<std::uint8_t> partial = b.display->frame();
  b.draw();
  const std::vector<std::uint8_t>& full = b.display->frame();
  long changed = 0, outside = 0, mismatch = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const std::size_t i = (std::size_t(y) * kW + x) * 4;
      bool differs = false;
      for (int c = 0; c < 3; ++c) {
        differs |= std::abs(int(full[i + c]) - int(before[i + c])) > 2;
        mismatch += std::abs(int(partial[i + c]) - int(full[i + c])) > 2;
      }
      changed += differs;
      outside += differs && !(x >= damage.x && x < damage.right() && y >= damage.y && y < damage.bottom());
    }
  EXPECT_EQ(outside, 0) << what;
  EXPECT_EQ(mismatch, 0) << what;
  return changed;
}

// The mesh and the GPU copy after a new transit, the simulation not stepped.
void remesh(BookOnScreen& b) {
  if (b.mesh->update(*b.sim)) {
    b.display->beginFrame();
    b.renderer->upload(*b.mesh);
  }
}

TEST(TransitRender, TheLeafShowsBetweenTheBlockAndTheGrip) {
  FOLIO_OPEN_DISPLAY_OR_SKIP(d, kW, kH);
  BookOnScreen b(*d, test::bookScene(kLeaves, kOpen), test::makePages("transit", kImages));
  // Lift the right page (leaf 4) and save where it lay, as the reader does; raise it part of
  // the way; a swipe adds leaf 5 to the grip.
  ASSERT_TRUE(b.sim->beginActivePage(sim::Side::Right));
  const int nx = b.sim->gridX() + 1, ny = b.sim->gridY() + 1;
  mesh::TransitLeaf lying;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) lying.nodes[std::size_t(i * ny + j)] = b.sim->pageNode(i, j).cast<float>();
  b.turn(0.3, 20);
  ASSERT_TRUE(b.sim->setActiveLeaves(2));
  for (int f = 0; f < 3; ++f) {
    b.hold(0.3);
    b.step();
  }
  b.draw();
  const std::vector<std::uint8_t> without = d->frame();
  b.dump("transit_without");

  // Half way up (the reader's interpolation, node by node; its place below the grip's middle
  // from a leaf below the one-leaf page that lay there to half a leaf below the two-leaf grip's).
  mesh::TransitLeaf leaf = lying;
  leaf.active = true;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const std::size_t k = std::size_t(i * ny + j);
      leaf.nodes[k] = lying.nodes[k] + 0.5f * (b.sim->pageNode(i, j).cast<float>() - lying.nodes[k]);
    }
  const float t = float(b.sim->params().leaf_thickness);
  leaf.offset = -0.75f * t;
  const book::TransitImages images = book::gripChangeLeaf(b.sim->leftLeaves(), 1, 2, false, kLeaves);
  ASSERT_EQ(images.leaf, kOpen + 1);
  leaf.recto_image = images.recto;
  leaf.verso_image = images.verso;
  b.mesh->setTransit(leaf);
  remesh(b);
  ASSERT_GT(b.mesh->range(Part::TransitFront).index_count, 0);
  const long appeared = checkDamage(b, without, "appearing");
  EXPECT_GT(appeared, 300);
  const std::vector<std::uint8_t> with = d->frame();
  b.dump("transit_with");

  // Where the CPU rasterisation says the travelling leaf is nearest, the frame shows its recto,
  // an image shown nowhere else: without it the same pixels showed the right block's new top
  // (leaf 6's recto) below it, or (a fifth of them, along its fore-edge) the curled page, whose
  // curl the half-risen leaf, less curled, sticks out of.
  const auto cls = test::classifyPixels(*b.mesh, b.camera, kW, kH, b.renderer->lightPosition());
  auto colourAt = [&](const std::vector<std::uint8_t>& f, int x, int y) {
    const std::size_t i = (std::size_t(y) * kW + x) * 4;
    return Eigen::Vector3f(f[i] / 255.0f, f[i + 1] / 255.0f, f[i + 2] / 255.0f);
  };
  long n = 0, own = 0, block_before = 0, own_before = 0;
  for (int y = 2; y < kH - 2; ++y)
    for (int x = 2; x < kW - 2; ++x) {
      bool inside = true;
      for (int dy = -2; dy <= 2 && inside; ++dy)
        for (int dx = -2; dx <= 2; ++dx)
          inside = inside && cls[std::size_t(y + dy) * kW + x + dx].part == int(Part::TransitFront);
      if (!inside) continue;
      ++n;
      own += test::closestPage(colourAt(with, x, y), kImages) == images.recto;
      block_before += test::closestPage(colourAt(without, x, y), kImages) == 2 * (kOpen + 2);
      own_before += test::closestPage(colourAt(without, x, y), kImages) == images.recto;
    }
  ASSERT_GT(n, 200);
  EXPECT_GT(double(own) / double(n), 0.95) << own << " of " << n;
  EXPECT_GT(double(block_before) / double(n), 0.7) << block_before << " of " << n;
  EXPECT_EQ(own_before, 0);

  // Along the column through the fore-edge's middle, from the block up to the grip: the frame
  // with the leaf differs from the one without it between the two, and nowhere else.
  const Eigen::Vector3f edge = b.sim->pageNode(nx - 1, ny / 2).cast<float>();
  const Eigen::Vector3f base = lying.nodes[std::size_t((nx - 1) * ny + ny / 2)];
  const Eigen::Vector2i top = b.screenOf(edge), bottom = b.screenOf(base);
  ASSERT_GE(top.x(), 0);
  ASSERT_GE(bottom.x(), 0);
  const Eigen::Vector2i mid_leaf = b.screenOf(leaf.nodes[std::size_t((nx - 1) * ny + ny / 2)]);
  ASSERT_GE(mid_leaf.x(), 0);
  int differ_near_leaf = 0;
  for (int y = std::max(0, mid_leaf.y() - 2); y <= std::min(kH - 1, mid_leaf.y() + 2); ++y)
    differ_near_leaf += (colourAt(with, mid_leaf.x(), y) - colourAt(without, mid_leaf.x(), y)).cwiseAbs().maxCoeff() > 0.05f;
  EXPECT_GT(differ_near_leaf, 0) << "the leaf's fore-edge at " << mid_leaf.x() << "," << mid_leaf.y();
  EXPECT_LT(top.y(), bottom.y()) << "the grip is held above the block";
  EXPECT_GT(mid_leaf.y(), top.y());
  EXPECT_LT(mid_leaf.y(), bottom.y());

  // It arrives: the transit ends, the leaf vanishes without a vertex moving, and the damage
  // still covers where it was.
  b.mesh->setTransit(mesh::TransitLeaf{});
  remesh(b);
  EXPECT_EQ(b.mesh->range(Part::TransitFront).index_count, 0);
  const long vanished = checkDamage(b, with, "vanishing");
  EXPECT_GT(vanished, 300);
  long back_to_without = 0;
  for (std::size_t i = 0; i < without.size(); i += 4)
    back_to_without += std::abs(int(d->frame()[i]) - int(without[i])) > 2;
  EXPECT_LT(back_to_without, 20);
}

}  // namespace
}  // namespace transit_render_test
}  // namespace folio
