// The frame path allocates nothing on the heap while page images decode on the worker thread:
// counted by operator new and by malloc/calloc/realloc wrapped at link time (as folio-bench
// counts), on every thread, so the worker's decodes (file read, PNG decode into the pool,
// resampling, RGB) count too. A leaf travels between block and page with a different image every
// other frame, more pages than the cache holds, so decodes and uploads go on throughout.
#include <gtest/gtest.h>

#include <GLES2/gl2.h>

#include <filesystem>

#include "book/book_file.h"
#include "image/image.h"
#include "mesh/book_mesh.h"
#include "platform/headless/headless_display.h"
#include "render/renderer.h"
#include "sim/simulation.h"
#include "support/alloc_counter.h"
#include "support/scenes.h"
#include "view/camera.h"

namespace folio::render {
namespace {

TEST(RenderFrame, AllocatesNothingWhileDecoding) {
  std::unique_ptr<platform::HeadlessDisplay> d;
  try {
    d = platform::HeadlessDisplay::open(320, 240);
  } catch (const platform::NoDisplayError& e) {
    GTEST_SKIP() << "EGL surfaceless is unavailable: " << e.what();
  }
  const auto scene = book::parseSceneText(
      "[book]\nleaves = 8\nopen_at_leaf = 4\npaper = book\n[cover]\ntype = hard\n", "alloc-book.ini");
  const auto dir = std::filesystem::temp_directory_path() / "folio_decode_alloc";
  std::filesystem::create_directories(dir);
  RendererOptions o;
  o.width = 320;
  o.height = 240;
  o.decode_thread = true;
  constexpr int kW = 74, kH = 105;  // the page's aspect, larger than the texture: shrinks
  for (int i = 0; i < 16; ++i) {
    const std::string path = (dir / ("p" + std::to_string(i) + ".png")).string();
    Image img{kW, kH, 3, std::vector<std::uint8_t>(kW * kH * 3)};
    for (std::size_t k = 0; k < img.pixels.size(); ++k) img.pixels[k] = std::uint8_t(k * 7 + 15 * i);
    writePng(path, img);
    o.pages.push_back({path, false, kW, kH, 3});  // the sizes the decoder's scratch is made for
  }
  auto sim = sim::createSimulation(scene);
  mesh::BookMesh mesh(*sim);
  const auto camera = view::Camera::fitBook(0.148f, 0.210f, 320.0f / 240.0f, view::Camera::kDefaultElevationDeg);
  d->beginFrame();
  Renderer renderer(o, mesh);
  ASSERT_TRUE(sim->beginActivePage(sim::Side::Right));
  const sim::SimParams& p = sim->params();
  const int node = p.grid_x * (p.grid_y + 1) + p.grid_y / 2;
  mesh::TransitLeaf leaf;
  const int ny = p.grid_y + 1;
  for (int i = 0; i <= p.grid_x; ++i)
    for (int j = 0; j < ny; ++j) leaf.nodes[std::size_t(i * ny + j)] = sim->pageNode(i, j).cast<float>();
  const int travelling[] = {0, 1, 6, 7};  // leaves whose images are not otherwise in view
  auto frame = [&](int f) {
    sim->setGrab(0, node, test::turnArc(p, 0.01 * f, 0.5 * p.height));
    sim->step();
    const int l = travelling[(f / 2) % 4];  // a new leaf every other frame
    leaf.active = true;
    leaf.recto_image = 2 * l;
    leaf.verso_image = 2 * l + 1;
    leaf.offset = -1e-6f * float(f);
    mesh.setTransit(leaf);
    if (mesh.update(*sim)) renderer.upload(mesh);
    const Rect damage = renderer.damage(mesh, camera);
    d->beginFrame();
    renderer.draw(mesh, camera, &damage);
    glFinish();
    // The frame that asked for the new leaf's images is drawn while the worker decodes them;
    // then the worker is let finish (as a loop at rest would), and the next frame uploads them.
    if (f % 2 == 0) renderer.waitForDecode(200.0);
  };
  for (int f = 0; f < 24; ++f) frame(f);  // warm-up: GL state for every pass, the first uploads
  const long uploads0 = renderer.cache().uploads();
  const long a = folio::test::allocationCount();
  for (int f = 24; f < 64; ++f) frame(f);
  const long allocations = folio::test::allocationCount() - a;
  const long uploads = renderer.cache().uploads() - uploads0;
  std::printf("40 frames: %ld page uploads from the worker, %ld allocations\n", uploads, allocations);
  EXPECT_GT(uploads, 10) << "decodes did not run during the frames";
  EXPECT_EQ(allocations, 0) << "frames + decodes (operator new and wrapped malloc, all threads)";
}

}  // namespace
}  // namespace folio::render
