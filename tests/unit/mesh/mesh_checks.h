#pragma once
// Independent checks of a BookMesh's triangles: closedness by welded positions, orientation,
// volume, normals. They read only vertices(), indices() and ranges().
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <initializer_list>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "mesh/book_mesh.h"

namespace folio::test {

struct Tri {
  std::array<int, 3> v;  // vertex indices into BookMesh::vertices()
};

inline Eigen::Vector3d posOf(const mesh::BookMesh& m, int v) {
  const float* p = m.vertices()[v].pos;
  return {p[0], p[1], p[2]};
}
inline Eigen::Vector3d normalOf(const mesh::BookMesh& m, int v) {
  const float* n = m.vertices()[v].normal;
  return {n[0], n[1], n[2]};
}

inline std::vector<Tri> trianglesOf(const mesh::BookMesh& m, std::initializer_list<mesh::Part> parts) {
  std::vector<Tri> out;
  for (mesh::Part p : parts) {
    const mesh::DrawRange& r = m.range(p);
    for (int k = 0; k < r.index_count; k += 3) {
      const std::uint16_t* ix = m.indices() + r.first_index + k;
      out.push_back({{ix[0], ix[1], ix[2]}});
    }
  }
  return out;
}

// Vertices of a set of triangles welded by exact position (the mesh copies positions bit for
// bit between the faces that share them).
struct Welded {
  std::vector<std::array<int, 3>> tris;
  int points = 0;
};
inline Welded weld(const mesh::BookMesh& m, const std::vector<Tri>& tris) {
  std::map<std::array<float, 3>, int> id;
  Welded w;
  for (const Tri& t : tris) {
    std::array<int, 3> out{};
    for (int c = 0; c < 3; ++c) {
      const float* p = m.vertices()[t.v[c]].pos;
      const std::array<float, 3> key{p[0], p[1], p[2]};
      auto it = id.emplace(key, int(id.size())).first;
      out[c] = it->second;
    }
    w.tris.push_back(out);
  }
  w.points = int(id.size());
  return w;
}

// Empty when the welded surface is closed and consistently oriented: every directed edge once
// and its reverse once (so every undirected edge borders exactly two triangles), no degenerate
// triangle by index. Otherwise a description of the first problem.
inline std::string closedSurfaceProblem(const mesh::BookMesh& m, const std::vector<Tri>& tris) {
  const Welded w = weld(m, tris);
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : w.tris) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return "triangle with a repeated corner";
    for (int c = 0; c < 3; ++c) ++directed[{t[c], t[(c + 1) % 3]}];
  }
  for (const auto& [e, n] : directed) {
    if (n != 1) return "directed edge used " + std::to_string(n) + " times";
    auto rev = directed.find({e.second, e.first});
    if (rev == directed.end() || rev->second != 1) return "open edge (no opposite half-edge)";
  }
  if (tris.empty()) return "no triangles";
  return {};
}

// Signed volume (divergence theorem): positive when the triangles wind outward.
inline double signedVolume(const mesh::BookMesh& m, const std::vector<Tri>& tris) {
  double v = 0;
  for (const Tri& t : tris) v += posOf(m, t.v[0]).dot(posOf(m, t.v[1]).cross(posOf(m, t.v[2]))) / 6.0;
  return v;
}

inline Eigen::Vector3d faceNormal(const mesh::BookMesh& m, const Tri& t) {
  return (posOf(m, t.v[1]) - posOf(m, t.v[0])).cross(posOf(m, t.v[2]) - posOf(m, t.v[0]));
}

// Winding number of a closed triangle surface about point q (sum of signed solid angles / 4 pi,
// Van Oosterom and Strackee): 1 inside an outward-wound solid, 0 outside.
inline double windingNumber(const mesh::BookMesh& m, const std::vector<Tri>& tris, const Eigen::Vector3d& q) {
  double sum = 0;
  for (const Tri& t : tris) {
    const Eigen::Vector3d a = posOf(m, t.v[0]) - q, b = posOf(m, t.v[1]) - q, c = posOf(m, t.v[2]) - q;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    sum += 2.0 * std::atan2(num, den);
  }
  return sum / (4.0 * 3.14159265358979323846);
}

// Triangles whose face normal does not point out of the solid: a point `eps` in front of the
// face's centroid must be outside (winding number ~0) and one `eps` behind it inside (~1).
// Independent of the solid's shape (thin, bent slabs included); eps well below its thickness.
inline int facesNotOutward(const mesh::BookMesh& m, const std::vector<Tri>& tris, double eps) {
  int bad = 0;
  for (const Tri& t : tris) {
    Eigen::Vector3d n = faceNormal(m, t);
    if (n.norm() < 1e-14) continue;
    n.normalize();
    const Eigen::Vector3d mid = (posOf(m, t.v[0]) + posOf(m, t.v[1]) + posOf(m, t.v[2])) / 3.0;
    const double out = windingNumber(m, tris, mid + eps * n), in = windingNumber(m, tris, mid - eps * n);
    bad += !(std::abs(out) < 0.1 && std::abs(in - 1.0) < 0.1);
  }
  return bad;
}

// Triangle corners whose shading normal points against the face (by more than 90 degrees), and
// shading normals that are not unit length.
inline int normalsAgainstFaces(const mesh::BookMesh& m, const std::vector<Tri>& tris) {
  int bad = 0;
  for (const Tri& t : tris) {
    const Eigen::Vector3d n = faceNormal(m, t);
    if (n.norm() < 1e-14) continue;
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d s = normalOf(m, t.v[c]);
      bad += s.dot(n) <= 0 || std::abs(s.norm() - 1.0) > 1e-4;
    }
  }
  return bad;
}

inline Eigen::AlignedBox3d boxOf(const mesh::BookMesh& m, const std::vector<Tri>& tris) {
  Eigen::AlignedBox3d b;
  b.setEmpty();
  for (const Tri& t : tris)
    for (int c = 0; c < 3; ++c) b.extend(posOf(m, t.v[c]));
  return b;
}

}  // namespace folio::test
