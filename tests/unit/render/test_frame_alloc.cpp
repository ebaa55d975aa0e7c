// The frame path allocates nothing on the heap (operator new, counted by
// tests/support/alloc_counter): simulation step, mesh update (with a travelling leaf every other
// frame), GPU upload of the changed spans, damage, and a partial draw, once the pages in view are
// resident.
#include <gtest/gtest.h>

#include <GLES2/gl2.h>

#include "book/book_file.h"
#include "image/image.h"
#include "mesh/book_mesh.h"
#include "platform/headless/headless_display.h"
#include "render/renderer.h"
#include "sim/simulation.h"
#include "support/scenes.h"
#include "support/alloc_counter.h"
#include "view/camera.h"

#include <filesystem>

namespace folio::render {
namespace {

TEST(RenderFrame, AllocatesNothing) {
  std::unique_ptr<platform::HeadlessDisplay> d;
  try {
    d = platform::HeadlessDisplay::open(320, 240);
  } catch (const platform::NoDisplayError& e) {
    GTEST_SKIP() << "EGL surfaceless is unavailable: " << e.what();
  }
  const auto scene = book::parseSceneText(
      "[book]\nleaves = 8\nopen_at_leaf = 4\npaper = book\n[cover]\ntype = hard\n", "alloc-book.ini");
  const auto dir = std::filesystem::temp_directory_path() / "folio_frame_alloc";
  std::filesystem::create_directories(dir);
  RendererOptions o;
  o.width = 320;
  o.height = 240;
  o.eink = true;
  for (int i = 0; i < 16; ++i) {
    const std::string path = (dir / ("p" + std::to_string(i) + ".png")).string();
    writePng(path, Image{4, 6, 3, std::vector<std::uint8_t>(4 * 6 * 3, std::uint8_t(15 * i))});
    o.pages.push_back({path, false});
  }
  auto sim = sim::createSimulation(scene);
  mesh::BookMesh mesh(*sim);
  const auto camera = view::Camera::fitBook(0.148f, 0.210f, 320.0f / 240.0f, view::Camera::kDefaultElevationDeg);
  d->beginFrame();
  Renderer renderer(o, mesh);
  ASSERT_TRUE(sim->beginActivePage(sim::Side::Right));
  const sim::SimParams& p = sim->params();
  const int node = p.grid_x * (p.grid_y + 1) + p.grid_y / 2;
  long in_sim = 0, in_render = 0;
  // A leaf travelling between the block and the page every other frame (finger bookmarking's
  // transit): where the page lay, rising.
  mesh::TransitLeaf leaf;
  leaf.recto_image = 10;
  leaf.verso_image = 11;
  const int ny = p.grid_y + 1;
  for (int i = 0; i <= p.grid_x; ++i)
    for (int j = 0; j < ny; ++j) leaf.nodes[std::size_t(i * ny + j)] = sim->pageNode(i, j).cast<float>();
  auto frame = [&](int f, Output out) {
    const long a = folio::test::allocationCount();
    sim->setGrab(0, node, test::turnArc(p, 0.01 * f, 0.5 * p.height));
    sim->step();
    leaf.active = f % 2 == 1;
    leaf.offset = -1e-6f * float(f);
    mesh.setTransit(leaf);
    const bool changed = mesh.update(*sim);
    const long b = folio::test::allocationCount();
    if (changed) renderer.upload(mesh);
    const Rect damage = renderer.damage(mesh, camera);
    d->beginFrame();
    renderer.draw(mesh, camera, &damage, out);
    glFinish();
    in_sim += b - a;
    in_render += folio::test::allocationCount() - b;
  };
  // Warm-up: the pages in view get resident, and the GL driver builds its state for each pass
  // (llvmpipe compiles shader variants with LLVM on first use, which allocates).
  for (int f = 0; f < 12; ++f) frame(f, f % 3 == 0 ? Output::Color : f % 3 == 1 ? Output::Gray16 : Output::Mono);
  in_sim = in_render = 0;
  for (int f = 12; f < 42; ++f) frame(f, f % 3 == 0 ? Output::Color : f % 3 == 1 ? Output::Gray16 : Output::Mono);
  EXPECT_EQ(in_sim, 0) << "simulation step + mesh update";
  EXPECT_EQ(in_render, 0) << "upload + damage + draw (the GL driver's allocations included)";
}

}  // namespace
}  // namespace folio::render
