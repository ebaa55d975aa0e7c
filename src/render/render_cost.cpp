// The renderer's counting pass (FrameStats::cost, renderer.h): what a draw asks of the GPU,
// and the pixels a triangle covers, computed on the CPU from the vertices the shaders get.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "render/renderer.h"

namespace folio::render {

double trianglePixels(const Eigen::Vector4f corners[3], int vw, int vh, const Rect& clip) {
  // Near plane in clip space (behind the eye the projection folds over), then the clip rectangle
  // in pixels, edge by edge (Sutherland-Hodgman): a triangle becomes at most 3 + 1 + 4 corners.
  constexpr int kMax = 12;
  Eigen::Vector4f poly[kMax];
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector4f& a = corners[i];
    const Eigen::Vector4f& b = corners[(i + 1) % 3];
    const float da = a.z() + a.w(), db = b.z() + b.w();
    if (da >= 0.0f) poly[n++] = a;
    if ((da >= 0.0f) != (db >= 0.0f)) poly[n++] = a + (b - a) * (da / (da - db));
  }
  if (n < 3) return 0.0;
  Eigen::Vector2f p[kMax], q[kMax];
  for (int i = 0; i < n; ++i) {
    const float w = std::max(poly[i].w(), 1e-20f);
    p[i] = {(poly[i].x() / w * 0.5f + 0.5f) * float(vw), (0.5f - poly[i].y() / w * 0.5f) * float(vh)};
  }
  const float lo[2] = {float(clip.x), float(clip.y)}, hi[2] = {float(clip.right()), float(clip.bottom())};
  for (int edge = 0; edge < 4; ++edge) {
    const int axis = edge & 1;
    const bool upper = edge >= 2;
    const float bound = upper ? hi[axis] : lo[axis];
    auto inside = [&](const Eigen::Vector2f& v) { return upper ? v[axis] <= bound : v[axis] >= bound; };
    int m = 0;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2f& a = p[i];
      const Eigen::Vector2f& b = p[(i + 1) % n];
      if (inside(a)) q[m++] = a;
      if (inside(a) != inside(b) && m < kMax) q[m++] = a + (b - a) * ((bound - a[axis]) / (b[axis] - a[axis]));
    }
    n = std::min(m, kMax);
    if (n < 3) return 0.0;
    std::copy(q, q + n, p);
  }
  double area = 0.0;  // shoelace; either winding (culling is off: both sides are drawn)
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2f& a = p[i];
    const Eigen::Vector2f& b = p[(i + 1) % n];
    area += double(a.x()) * b.y() - double(b.x()) * a.y();
  }
  return 0.5 * std::abs(area);
}

void Renderer::count(const mesh::BookMesh& mesh, int first, int n, const Eigen::Matrix4f& vp, int vw,
                     int vh, const Rect& clip, PassCost& cost, int page_texels) const {
  ++cost.draw_calls;
  cost.vertices += n;
  cost.triangles += n / 3;
  if (!options_.count_fragments) return;
  // The same vertices and matrix the vertex shader gets, corner by corner (no buffer to keep).
  const mesh::Vertex* v = mesh.vertices();
  const std::uint16_t* idx = mesh.indices();
  double px = 0.0;
  for (int t = first; t + 2 < first + n; t += 3) {
    Eigen::Vector4f c[3];
    for (int k = 0; k < 3; ++k) {
      const float* p = v[idx[t + k]].pos;
      c[k] = vp * Eigen::Vector4f(p[0], p[1], p[2], 1.0f);
    }
    px += trianglePixels(c, vw, vh, clip);
  }
  cost.fragments += px;
  cost.texture_bytes_sampled += px * page_texels * page_texel_bytes_;
}

}  // namespace folio::render
