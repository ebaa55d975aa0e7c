// Screenshot tests of the book on the headless display. They check geometry and content, not
// exact pixels: the silhouette against a CPU rasterisation of the mesh through the same camera,
// which page image shows where (each image one flat colour) before, during and after a turn,
// translucency only where light passes, and the e-ink last pass against the CPU dither reference.
#include <gtest/gtest.h>

#include "eink/eink.h"
#include "support/gl_fragment_count.h"
#include "unit/headless/book_scene.h"

namespace folio {
namespace {

using mesh::Part;
using test::BookOnScreen;

constexpr int kLeaves = 8, kOpen = 4, kImages = 2 * kLeaves;

struct Size {
  int w, h;
};
class BookSizes : public ::testing::TestWithParam<Size> {};

// Intersection over union of the rendered silhouette (non-background pixels) and the mesh mask.
double silhouetteIoU(const BookOnScreen& b) {
  const int w = b.display->width(), h = b.display->height();
  const auto mask = test::meshMask(*b.mesh, b.camera, w, h);
  long inter = 0, uni = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool drawn = !test::isBackground(b.pixel(x, y), b.renderer->options());
      const bool meshed = mask[std::size_t(y) * w + x] != 0;
      inter += drawn && meshed;
      uni += drawn || meshed;
    }
  return uni ? double(inter) / double(uni) : 0.0;
}

// Centre of a part's vertices (a flat block top: a point on it).
Eigen::Vector3f centroid(const mesh::BookMesh& m, Part part) {
  const mesh::DrawRange& r = m.range(part);
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  for (int i = r.first_index; i < r.first_index + r.index_count; ++i) {
    const mesh::Vertex& v = m.vertices()[m.indices()[i]];
    sum += Eigen::Vector3f(v.pos[0], v.pos[1], v.pos[2]);
  }
  return sum / float(std::max(1, r.index_count));
}

// Which image shows at a world point: the closest page colour of the 3x3 pixels around it.
int pageAt(const BookOnScreen& b, const Eigen::Vector3f& p) {
  const Eigen::Vector2i s = b.screenOf(p);
  if (s.x() < 1 || s.y() < 1) return -1;
  Eigen::Vector3f c = Eigen::Vector3f::Zero();
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) c += b.pixel(s.x() + dx, s.y() + dy);
  return test::closestPage(c / 9.0f, kImages);
}

TEST_P(BookSizes, AtRestOpenInTheMiddle) {
  const Size sz = GetParam();
  FOLIO_OPEN_DISPLAY_OR_SKIP(d, sz.w, sz.h);
  BookOnScreen b(*d, test::bookScene(kLeaves, kOpen), test::makePages("rest", kImages));
  const render::FrameStats st = b.draw();
  EXPECT_GT(st.draw_calls, 4);
  EXPECT_GT(st.texture_bytes, 0);
  EXPECT_GT(silhouetteIoU(b), 0.97);
  // Left top = verso of leaf L-1 (image 2L-1), right top = recto of leaf L (image 2L).
  EXPECT_EQ(pageAt(b, centroid(*b.mesh, Part::LeftTop)), 2 * kOpen - 1);
  EXPECT_EQ(pageAt(b, centroid(*b.mesh, Part::RightTop)), 2 * kOpen);
  // The book is drawn, centred: background at the corners, book at the centre.
  EXPECT_TRUE(test::isBackground(b.pixel(0, 0), b.renderer->options()));
  EXPECT_FALSE(test::isBackground(b.pixel(sz.w / 2 + 5, sz.h / 2), b.renderer->options()));
}

TEST_P(BookSizes, MidTurnShowsTheSideFacingTheCamera) {
  const Size sz = GetParam();
  FOLIO_OPEN_DISPLAY_OR_SKIP(d, sz.w, sz.h);
  BookOnScreen b(*d, test::bookScene(kLeaves, kOpen), test::makePages("mid", kImages));
  const sim::SimParams& p = b.sim->params();
  const int ci = p.grid_x / 2, cj = p.grid_y / 2;
  auto sideNormal = [&]() {  // grid normal at the centre node, sign: +Y while the page is flat
    const Eigen::Vector3d du = b.sim->pageNode(ci + 1, cj) - b.sim->pageNode(ci - 1, cj);
    const Eigen::Vector3d dv = b.sim->pageNode(ci, cj + 1) - b.sim->pageNode(ci, cj - 1);
    return du.cross(dv).normalized().cast<float>().eval();
  };
  ASSERT_TRUE(b.sim->beginActivePage(sim::Side::Right));
  b.step();
  const float front_sign = sideNormal().y() > 0.0f ? 1.0f : -1.0f;
  int checked = 0, fronts = 0;
  // s = 0.85, not 0.75: at 0.75 the page is within ~6 degrees of edge-on to the camera and its
  // centre pixel may be the block behind it (it was with the free-edge bending term, branch physics).
  for (double s : {0.25, 0.85}) {
    b.turn(s, 40);
    b.draw();
    EXPECT_GT(silhouetteIoU(b), 0.96) << "s = " << s;
    const Eigen::Vector3f c = b.sim->pageNode(ci, cj).cast<float>();
    const bool front = (front_sign * sideNormal()).dot(b.camera.eye() - c) > 0.0f;
    const int expect = front ? 2 * kOpen : 2 * kOpen + 1;
    fronts += front;
    EXPECT_EQ(pageAt(b, c), expect) << "s = " << s << (front ? " (front)" : " (back)");
    // The right block's new top (recto of leaf L+1) shows beside the lifted page.
    ++checked;
  }
  EXPECT_EQ(checked, 2);
  EXPECT_EQ(fronts, 1) << "one turn position shows the front, the other the back";
}

// Just after the page is taken in hand it lies on the block: all of it shows its own image, none
// of the block's next page pokes through (the two meshes may cross by a fraction of a mm).
TEST_P(BookSizes, PageJustLiftedCoversTheBlock) {
  const Size sz = GetParam();
  FOLIO_OPEN_DISPLAY_OR_SKIP(d, sz.w, sz.h);
  BookOnScreen b(*d, test::bookScene(kLeaves, kOpen), test::makePages("lifted", kImages));
  ASSERT_TRUE(b.sim->beginActivePage(sim::Side::Right));
  b.hold(0.0);
  for (int f = 0; f < 3; ++f) b.step();
  b.draw();
  const auto cls = test::classifyPixels(*b.mesh, b.camera, sz.w, sz.h, b.renderer->lightPosition());
  long n = 0, own = 0;
  for (int y = 2; y < sz.h - 2; ++y)
    for (int x = 2; x < sz.w - 2; ++x) {
      bool inside = true;  // interior of the page in hand (front or back, whichever is nearer)
      for (int dy = -2; dy <= 2 && inside; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          const int part = cls[std::size_t(y + dy) * sz.w + x + dx].part;
          inside = inside && (part == int(Part::PageFront) || part == int(Part::PageBack));
        }
      if (!inside) continue;
      ++n;
      own += test::closestPage(b.pixel(x, y), kImages) == 2 * kOpen;
    }
  ASSERT_GT(n, 1000);
  EXPECT_GT(double(own) / double(n), 0.995) << own << " of " << n;
}

TEST_P(BookSizes, AfterATurnThePagesAdvance) {
  const Size sz = GetParam();
  FOLIO_OPEN_DISPLAY_OR_SKIP(d, sz.w, sz.h);
  BookOnScreen b(*d, test::bookScene(kLeaves, kOpen), test::makePages("after", kImages));
  b.draw();
  ASSERT_EQ(pageAt(b, centroid(*b.mesh, Part::RightTop)), 2 * kOpen);
  b.turn(1.0, 45);
  b.release();
  b.settle();
  ASSERT_FALSE(b.sim->hasActivePage());
  ASSERT_EQ(b.sim->leftLeaves(), kOpen + 1);
  b.draw();
  EXPECT_GT(silhouetteIoU(b), 0.97);
  EXPECT_EQ(pageAt(b, centroid(*b.mesh, Part::LeftTop)), 2 * kOpen + 1);   // the turned leaf's verso
  EXPECT_EQ(pageAt(b, centroid(*b.mesh, Part::RightTop)), 2 * kOpen + 2);  // the next recto
  // At rest, idle frames get the pages of the next turn either way ready.
  const int l = kOpen + 1;
  d->beginFrame();
  for (int k = 0; k < 4; ++k) b.renderer->prefetch(*b.mesh, 1);
  for (int page : {2 * l + 1, 2 * l + 2, 2 * l - 2, 2 * l - 3})
    EXPECT_TRUE(b.renderer->cache().resident(page)) << "page " << page;
  EXPECT_TRUE(b.renderer->cache().resident(2 * l - 1));
  EXPECT_TRUE(b.renderer->cache().resident(2 * l));
  EXPECT_LE(b.renderer->cache().slots(), 10);
}

// The reading camera (straight from above) through the same checks at rest and mid-turn.
TEST(ReadingCamera, SilhouetteAndPages) {
  FOLIO_OPEN_DISPLAY_OR_SKIP(d, 600, 450);
  BookOnScreen b(*d, test::bookScene(kLeaves, kOpen), test::makePages("reading", kImages), true);
  b.draw();
  EXPECT_GT(silhouetteIoU(b), 0.97);
  EXPECT_EQ(pageAt(b, centroid(*b.mesh, Part::LeftTop)), 2 * kOpen - 1);
  EXPECT_EQ(pageAt(b, centroid(*b.mesh, Part::RightTop)), 2 * kOpen);
  b.turn(0.3, 30);
  b.draw();
  EXPECT_GT(silhouetteIoU(b), 0.96);
}

INSTANTIATE_TEST_SUITE_P(Sizes, BookSizes,
                         ::testing::Values(Size{640, 480}, Size{420, 560}, Size{800, 450}));

class Covers : public ::testing::TestWithParam<const char*> {};

TEST_P(Covers, SilhouetteAndPages) {
  FOLIO_OPEN_DISPLAY_OR_SKIP(d, 640, 480);
  BookOnScreen b(*d, test::bookScene(kLeaves, kOpen, GetParam()), test::makePages("cover", kImages));
  b.draw();
  EXPECT_GT(silhouetteIoU(b), 0.97);
  EXPECT_EQ(pageAt(b, centroid(*b.mesh, Part::LeftTop)), 2 * kOpen - 1);
  EXPECT_EQ(pageAt(b, centroid(*b.mesh, Part::RightTop)), 2 * kOpen);
  const bool hard = std::string(GetParam()) == "hard";
  // Boards: the hard cover's boards, or a soft cover's card under each block; none without cover.
  EXPECT_EQ(b.mesh->range(Part::Boards).index_count > 0, std::string(GetParam()) != "none");
  if (hard) {
    // Board pixels (boards only, not covered by the block): the board's dark red cloth.
    const auto boards = test::meshMask(*b.mesh, b.camera, 640, 480, {Part::Boards});
    const auto blocks = test::meshMask(*b.mesh, b.camera, 640, 480,
                                       {Part::LeftTop, Part::RightTop, Part::LeftEdges, Part::RightEdges,
                                        Part::LeftBottom, Part::RightBottom});
    long n = 0, reddish = 0;
    for (int y = 0; y < 480; ++y)
      for (int x = 0; x < 640; ++x) {
        const std::size_t i = std::size_t(y) * 640 + x;
        if (!boards[i] || blocks[i]) continue;
        const Eigen::Vector3f c = b.pixel(x, y);
        ++n;
        reddish += c.x() > c.y() + 0.05f && c.x() > c.z() + 0.05f;
      }
    ASSERT_GT(n, 50);
    EXPECT_GT(double(reddish) / double(n), 0.8);
  }
}

INSTANTIATE_TEST_SUITE_P(Kinds, Covers, ::testing::Values("soft", "hard", "none"));

// The e-ink last pass: pixels are the panel's grays, and they are exactly what the CPU reference
// (eink::ditherPixel on the colour frame's luma) gives, up to a few threshold ties.
class EinkLevels : public ::testing::TestWithParam<render::Output> {};

TEST_P(EinkLevels, MatchesTheCpuDitherOfTheColourFrame) {
  FOLIO_OPEN_DISPLAY_OR_SKIP(d, 480, 360);
  render::RendererOptions o;
  o.eink = true;
  BookOnScreen b(*d, test::bookScene(kLeaves, kOpen), test::makePages("eink", kImages), false, o);
  b.turn(0.3, 20);
  b.draw(render::Output::Color);
  const std::vector<std::uint8_t> color = d->frame();
  b.draw(GetParam());
  const auto levels = GetParam() == render::Output::Mono ? eink::Levels::kMono : eink::Levels::kGray16;
  const int step = levels == eink::Levels::kMono ? 255 : 17;
  long same = 0, total = 0, quantized = 0, gray = 0;
  for (int y = 0; y < 360; ++y)
    for (int x = 0; x < 480; ++x) {
      const std::size_t i = (std::size_t(y) * 480 + x) * 4;
      const auto& f = d->frame();
      gray += f[i] == f[i + 1] && f[i] == f[i + 2];
      quantized += f[i] % step == 0;
      const float luma = (0.2126f * color[i] + 0.7152f * color[i + 1] + 0.0722f * color[i + 2]) / 255.0f;
      same += eink::ditherPixel(luma, x, y, levels) == f[i];
      ++total;
    }
  EXPECT_EQ(gray, total);
  EXPECT_EQ(quantized, total);
  EXPECT_GT(double(same) / double(total), 0.99);
}

// Without the e-ink pass set up, asking for gray gives the colour frame (never another target).
TEST(EinkOff, GrayRequestDrawsColour) {
  FOLIO_OPEN_DISPLAY_OR_SKIP(d, 320, 240);
  BookOnScreen b(*d, test::bookScene(kLeaves, kOpen), test::makePages("einkoff", kImages));
  b.draw(render::Output::Color);
  const std::vector<std::uint8_t> color = d->frame();
  b.draw(render::Output::Gray16);
  EXPECT_TRUE(color == d->frame());
  EXPECT_FALSE(test::isBackground(b.pixel(160, 120), b.renderer->options()));
}

INSTANTIATE_TEST_SUITE_P(Levels, EinkLevels,
                         ::testing::Values(render::Output::Gray16, render::Output::Mono));

// Translucency: the active page's back image (dark bands across u) shows through its plain
// front only where the side the camera sees faces away from the light (the light passes the leaf
// from behind); where the light falls on the seen side it shows much less; with translucency off
// the back image does not matter at all; and the blocks do not change. Each pixel of a banded
// back is compared with the same pixel of a plain white back (same pose: the simulation is
// deterministic), so shape and lighting cancel. Pixels are classified, and the back's band at
// each found, by a CPU rasterisation of the mesh with its normals and uvs, independent of the
// shader. The back's u runs opposite to the front's (mesh/book_mesh.h): a renderer that forgot
// to mirror would find the bands in the wrong places (negative contrast).
TEST(Translucency, OnlyWhereLightPasses) {
  FOLIO_OPEN_DISPLAY_OR_SKIP(d, 640, 480);
  constexpr int kBands = 6;
  auto dark_band = [](float u_back) { return int(std::floor(u_back * kBands)) % 2 == 0; };
  const int front_image = 2 * kOpen, back_image = 2 * kOpen + 1;
  auto book = [&](bool bands) {
    return test::makePages(bands ? "translucent_bands" : "translucent_plain", kImages, nullptr,
                           [&, bands](int i, float u, float) {
                             if (i == front_image) return Eigen::Vector3f(1.0f, 0.9f, 0.8f);
                             if (i == back_image)
                               return bands && dark_band(u) ? Eigen::Vector3f(0.1f, 0.1f, 0.1f)
                                                            : Eigen::Vector3f(1, 1, 1);
                             return test::pageColor(i, kImages);
                           });
  };
  const auto banded = book(true), plain = book(false);
  const Eigen::Vector3f light(0.30f, 0.10f, 0.105f);  // low on the right: behind the lifted wall
  std::vector<test::PixelClass> cls;
  auto frame = [&](bool translucency, const std::vector<render::PageSource>& pages) {
    render::RendererOptions o;
    o.translucency = translucency;
    o.light_position = light;
    BookOnScreen b(*d, test::bookScene(kLeaves, kOpen), pages, false, o);
    b.turn(0.4, 40);
    b.draw();
    b.dump(std::string("translucency_") + (translucency ? "on_" : "off_") + (&pages == &banded ? "bands" : "plain"));
    if (cls.empty()) cls = test::classifyPixels(*b.mesh, b.camera, 640, 480, light);
    return d->frame();
  };
  const auto on_bands = frame(true, banded), on_plain = frame(true, plain);
  const auto off_bands = frame(false, banded), off_plain = frame(false, plain);
  auto lum = [](const std::vector<std::uint8_t>& f, std::size_t p) {
    return std::pow((0.2126 * f[p * 4] + 0.7152 * f[p * 4 + 1] + 0.0722 * f[p * 4 + 2]) / 255.0, 2.2);
  };
  double ratio[2][2] = {{0, 0}, {0, 0}};  // [behind / lit][light band / dark band]
  long n[2][2] = {{0, 0}, {0, 0}}, off_differs = 0, block_differs = 0, blocks = 0;
  for (int y = 2; y < 478; ++y)
    for (int x = 2; x < 638; ++x) {
      const std::size_t p = std::size_t(y) * 640 + x;
      const test::PixelClass& c = cls[p];
      bool interior = true;  // away from part borders: the 5x5 block shares the part
      for (int dy = -2; dy <= 2 && interior; ++dy)
        for (int dx = -2; dx <= 2; ++dx) interior = interior && cls[p + dy * 640 + dx].part == c.part;
      if (!interior) continue;
      if (c.part == int(Part::PageFront))
        for (int k = 0; k < 3; ++k) off_differs += off_bands[p * 4 + k] != off_plain[p * 4 + k];
      if (c.part == int(Part::LeftTop) || c.part == int(Part::RightTop)) {
        ++blocks;
        for (int k = 0; k < 3; ++k) block_differs += std::abs(int(on_plain[p * 4 + k]) - int(off_plain[p * 4 + k])) > 1;
        continue;
      }
      if (c.part != int(Part::PageFront) || std::abs(c.light_cos) < 0.2f) continue;
      const float u_back = 1.0f - c.uv.x();
      const float f = u_back * kBands - std::floor(u_back * kBands);
      if (f < 0.2f || f > 0.8f) continue;  // clear of band edges
      const int k = c.light_cos < 0.0f ? 0 : 1, band = dark_band(u_back) ? 1 : 0;
      ratio[k][band] += lum(on_bands, p) / std::max(1e-6, lum(on_plain, p));
      ++n[k][band];
    }
  for (int k = 0; k < 2; ++k)
    for (int band = 0; band < 2; ++band) ASSERT_GT(n[k][band], 50) << "pose: class " << k << " band " << band;
  const double behind = (ratio[0][0] / n[0][0]) / (ratio[0][1] / n[0][1]) - 1.0;
  const double lit = (ratio[1][0] / n[1][0]) / (ratio[1][1] / n[1][1]) - 1.0;
  std::printf("translucency: band contrast %.3f where light passes, %.3f where it falls on the seen side\n",
              behind, lit);
  EXPECT_GT(behind, 0.10) << "the back's bands should show through where light passes";
  EXPECT_LT(std::abs(lit), 0.5 * behind) << "lit from the front: the bands show much less";
  EXPECT_EQ(off_differs, 0) << "translucency off: the back image does not show";
  EXPECT_GT(blocks, 1000);
  EXPECT_EQ(block_differs, 0) << "no light passes a block";
}

// The damage rectangle holds every pixel that changed between two frames of a turn (frames
// spread over the whole turn, and the landing), and redrawing only it gives the same frame as
// redrawing everything.
TEST(Damage, CoversWhatChangedAndPartialEqualsFull) {
  FOLIO_OPEN_DISPLAY_OR_SKIP(d, 640, 480);
  BookOnScreen b(*d, test::bookScene(kLeaves, kOpen), test::makePages("damage", kImages));
  b.turn(0.2, 15);
  int checked = 0;
  long long area = 0;
  for (int f = 0; f < 80; ++f) {
    b.draw();
    const std::vector<std::uint8_t> before = d->frame();
    if (f < 40) {
      b.hold(0.2 + 0.8 * (f + 1) / 40.0);
    } else if (f == 40) {
      b.release();
    }
    b.step();
    if (f % 8 != 0 && f != 41 && f != 79) continue;  // every 8th frame, just after release, late
    const Rect damage = b.renderer->damage(*b.mesh, b.camera);
    d->beginFrame();
    b.renderer->draw(*b.mesh, b.camera, &damage);
    d->present(&damage);
    const std::vector<std::uint8_t> partial = d->frame();
    b.draw();
    const std::vector<std::uint8_t>& full = d->frame();
    long changed = 0, outside = 0, mismatch = 0;
    for (int y = 0; y < 480; ++y)
      for (int x = 0; x < 640; ++x) {
        const std::size_t i = (std::size_t(y) * 640 + x) * 4;
        bool differs = false;
        // Moves below the mesh's sub-pixel tolerance may flip a last bit outside the damage.
        for (int c = 0; c < 3; ++c) {
          differs |= std::abs(int(full[i + c]) - int(before[i + c])) > 2;
          mismatch += std::abs(int(partial[i + c]) - int(full[i + c])) > 2;
        }
        changed += differs;
        outside += differs && !(x >= damage.x && x < damage.right() && y >= damage.y && y < damage.bottom());
      }
    EXPECT_EQ(outside, 0) << "frame " << f << ": " << changed << " changed; damage " << damage.x << ","
                          << damage.y << " " << damage.w << "x" << damage.h;
    EXPECT_EQ(mismatch, 0) << "frame " << f;
    if (f < 40) {
      EXPECT_GT(changed, 100) << "frame " << f;
    }
    area += damage.area();
    ++checked;
  }
  EXPECT_EQ(checked, 12);
  EXPECT_LT(area / checked, 640LL * 480) << "damage is not the whole display";
}

// The packed-RGBA shadow map (GPUs without OES_depth_texture) gives the same picture.
TEST(Shadows, PackedDepthMatchesDepthTexture) {
  FOLIO_OPEN_DISPLAY_OR_SKIP(d, 480, 360);
  const auto pages = test::makePages("shadow", kImages);
  auto frame = [&](bool packed, bool shadows) {
    render::RendererOptions o;
    o.force_packed_depth = packed;
    o.shadows = shadows;
    BookOnScreen b(*d, test::bookScene(kLeaves, kOpen), pages, false, o);
    b.turn(0.45, 40);
    b.draw();
    b.dump(std::string("shadow_") + (packed ? "packed" : shadows ? "depth" : "none"));
    return d->frame();
  };
  const auto depth = frame(false, true), packed = frame(true, true), none = frame(false, false);
  long differ_packed = 0, differ_none = 0;
  for (std::size_t i = 0; i < depth.size(); i += 4) {
    differ_packed += std::abs(int(depth[i]) - int(packed[i])) > 8;
    differ_none += std::abs(int(depth[i]) - int(none[i])) > 8;
  }
  EXPECT_GT(differ_none, 500) << "the lifted page casts a visible shadow";
  EXPECT_LT(differ_packed, differ_none / 10);
}

// The counting pass (FrameStats::cost) against what the mesh hands the renderer, and its
// fragment estimate against an independent count of pixel centres per triangle.
TEST(RenderCost, TrianglePixelsOfAFullScreenQuadAndClipping) {
  const int w = 640, h = 480;
  const Rect screen{0, 0, w, h};
  const Eigen::Vector4f a{-1, -1, 0, 1}, b{1, -1, 0, 1}, c{1, 1, 0, 1}, e{-1, 1, 0, 1};
  const Eigen::Vector4f t0[3] = {a, b, c}, t1[3] = {a, c, e};
  EXPECT_NEAR(render::trianglePixels(t0, w, h, screen) + render::trianglePixels(t1, w, h, screen),
              double(w) * h, 0.01 * w * h);
  // Clipped to a scissor: the left half's share only.
  const Rect left{0, 0, w / 2, h};
  EXPECT_NEAR(render::trianglePixels(t0, w, h, left) + render::trianglePixels(t1, w, h, left),
              0.5 * w * h, 0.005 * w * h);
  // The same quad at w = 2 (the perspective divide), and wholly behind the near plane.
  const Eigen::Vector4f t2[3] = {2 * a, 2 * b, 2 * c};
  EXPECT_NEAR(render::trianglePixels(t2, w, h, screen), 0.5 * w * h, 0.005 * w * h);
  const Eigen::Vector4f behind[3] = {{0, 0, -2, 1}, {1, 0, -2, 1}, {0, 1, -2, 1}};
  EXPECT_EQ(render::trianglePixels(behind, w, h, screen), 0.0);
}

TEST(RenderCost, CountsWhatTheMeshHandsTheRenderer) {
  const int w = 480, h = 360;
  FOLIO_OPEN_DISPLAY_OR_SKIP(d, w, h);
  render::RendererOptions o;
  o.count_fragments = true;
  o.eink = true;  // the last full-screen pass too
  BookOnScreen b(*d, test::bookScene(kLeaves, kOpen), test::makePages("cost", kImages), false, o);
  b.turn(0.4, 30);  // a page in the hand: every part present
  const render::FrameStats st = b.draw(render::Output::Gray16);
  const render::FrameCost& c = st.cost;

  int ranges = 0, runs = 0, next = -1;
  long long indices = 0;
  for (const mesh::DrawRange& r : b.mesh->ranges()) {
    if (r.index_count <= 0) continue;
    ++ranges;
    runs += r.first_index != next;  // the shadow pass joins adjacent index runs
    next = r.first_index + r.index_count;
    indices += r.index_count;
  }
  EXPECT_EQ(c.scene.draw_calls, ranges);
  EXPECT_EQ(c.scene.vertices, indices);
  EXPECT_EQ(c.scene.triangles, indices / 3);
  ASSERT_TRUE(st.shadow_pass);
  EXPECT_EQ(c.shadow.draw_calls, runs);
  EXPECT_EQ(c.shadow.vertices, indices);
  EXPECT_EQ(c.post.draw_calls, 1);
  EXPECT_EQ(st.draw_calls, ranges + runs + 1);
  EXPECT_EQ(c.screen_pixels, (long long)w * h);
  // The full-screen pass shades every pixel once.
  EXPECT_NEAR(c.post.fragments, double(w) * h, 0.01 * w * h);

  // Pixel centres inside each triangle, summed (overdraw counted), through the camera's own
  // projection: the estimate is the covered area, so within ~1 % on triangles this size.
  double centres = 0.0, page_centres = 0.0;  // page_centres: of the parts showing a page image
  const std::uint16_t* idx = b.mesh->indices();
  for (const mesh::DrawRange& r : b.mesh->ranges()) {
    const double before = centres;
    for (int t = r.first_index; t + 2 < r.first_index + r.index_count; t += 3) {
      Eigen::Vector2f s[3];
      for (int k = 0; k < 3; ++k) {
        const mesh::Vertex& v = b.mesh->vertices()[idx[t + k]];
        const Eigen::Vector2f p = b.camera.project({v.pos[0], v.pos[1], v.pos[2]});
        s[k] = {p.x() * w, p.y() * h};
      }
      auto edge = [](const Eigen::Vector2f& p, const Eigen::Vector2f& q, const Eigen::Vector2f& x) {
        return (q - p).x() * (x - p).y() - (q - p).y() * (x - p).x();
      };
      const int x0 = std::max(0, int(std::floor(std::min({s[0].x(), s[1].x(), s[2].x()}))));
      const int x1 = std::min(w - 1, int(std::ceil(std::max({s[0].x(), s[1].x(), s[2].x()}))));
      const int y0 = std::max(0, int(std::floor(std::min({s[0].y(), s[1].y(), s[2].y()}))));
      const int y1 = std::min(h - 1, int(std::ceil(std::max({s[0].y(), s[1].y(), s[2].y()}))));
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const Eigen::Vector2f p(x + 0.5f, y + 0.5f);
          const float e0 = edge(s[0], s[1], p), e1 = edge(s[1], s[2], p), e2 = edge(s[2], s[0], p);
          centres += (e0 >= 0 && e1 >= 0 && e2 >= 0) || (e0 <= 0 && e1 <= 0 && e2 <= 0);
        }
    }
    if (r.page >= 0) page_centres += centres - before;
  }
  ASSERT_GT(centres, 0.05 * w * h);
  // Texture bytes sampled: each page fragment reads this side's image and the other side's,
  // trilinear (8 texels each), 3 bytes a texel; no other part reads a page image.
  ASSERT_GT(page_centres, 0.02 * w * h);
  ASSERT_LT(page_centres, 0.9 * centres);
  EXPECT_NEAR(c.scene.texture_bytes_sampled, page_centres * 2 * 8 * 3, 0.02 * page_centres * 2 * 8 * 3);
  EXPECT_EQ(c.shadow.texture_bytes_sampled, 0.0);
  EXPECT_EQ(c.textureBytesSampled(), c.scene.texture_bytes_sampled);
  EXPECT_NEAR(c.scene.fragments, centres, 0.02 * centres);
  // And against the GL's own rasterization of the same triangles (read back, test build only).
  const double rasterized = test::glFragments(*d, *b.mesh, b.camera.viewProjection(), false);
  EXPECT_NEAR(c.scene.fragments, rasterized, 0.02 * rasterized);
  const double passed = test::glFragments(*d, *b.mesh, b.camera.viewProjection(), true);
  EXPECT_LT(passed, rasterized);
  std::printf("book pass at %dx%d: estimate %.0f, GL rasterized %.0f, passing the depth test in draw order %.0f\n",
              w, h, c.scene.fragments, rasterized, passed);
  EXPECT_NEAR(c.overdraw(), (c.scene.fragments + c.post.fragments) / (double(w) * h), 1e-9);
  EXPECT_GT(c.shadow.fragments, 0.0);
  EXPECT_LE(c.shadow.fragments, 4.0 * double(c.shadow.pixels));

  // Nothing changed since: no shadow pass, nothing uploaded.
  const render::FrameStats again = b.draw(render::Output::Gray16);
  EXPECT_FALSE(again.shadow_pass);
  EXPECT_EQ(again.cost.shadow.draw_calls, 0);
  EXPECT_EQ(again.cost.vertex_bytes_uploaded, 0);
  EXPECT_EQ(again.cost.texture_bytes_uploaded, 0);
  EXPECT_NEAR(again.cost.scene.fragments, c.scene.fragments, 1e-6 * c.scene.fragments);
  // A step that moves the page uploads its vertices.
  b.hold(0.5);
  b.step();
  EXPECT_GT(b.draw(render::Output::Gray16).cost.vertex_bytes_uploaded, 0);

  // After a turn, the pages of the next one are uploaded (in draws and in idle prefetches
  // between them): each counted in the next draw at a page texture's size.
  BookOnScreen turned(*d, test::bookScene(kLeaves, kOpen), test::makePages("cost", kImages));
  turned.draw();
  turned.turn(1.0, 45);
  turned.release();
  turned.settle();
  ASSERT_EQ(turned.sim->leftLeaves(), kOpen + 1);
  const long long before = turned.renderer->cache().uploads();
  d->beginFrame();
  for (int k = 0; k < 4; ++k) turned.renderer->prefetch(*turned.mesh, 1);
  const render::FrameStats up = turned.draw();
  const long long uploaded = turned.renderer->cache().uploads() - before;
  ASSERT_GT(uploaded, 0);
  const long long side = render::pageTextureSize(w, h, 0.148, 0.210);
  EXPECT_EQ(up.cost.texture_bytes_uploaded % uploaded, 0);
  EXPECT_GE(up.cost.texture_bytes_uploaded, uploaded * (side / 2) * side * 3);  // at least half as wide
  EXPECT_LE(up.cost.texture_bytes_uploaded, uploaded * side * side * 3);
  EXPECT_EQ(turned.draw().cost.texture_bytes_uploaded, 0);

  // Off by default: the same counts but no fragment estimate.
  BookOnScreen plain(*d, test::bookScene(kLeaves, kOpen), test::makePages("cost", kImages));
  const render::FrameStats p = plain.draw();
  EXPECT_GT(p.cost.scene.vertices, 0);
  EXPECT_EQ(p.cost.scene.fragments, 0.0);
  EXPECT_EQ(p.cost.scene.texture_bytes_sampled, 0.0);
}

}  // namespace
}  // namespace folio
