#pragma once
// The GL's own count of the fragments a mesh's triangles rasterize (tests and folio-frame-bench
// --cost: the check of the renderer's CPU estimate, FrameStats::cost). Draws into the headless
// display's framebuffer, overwriting it.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "mesh/book_mesh.h"
#include "platform/headless/headless_display.h"
#include "render/gl.h"

namespace folio::test {

// Fragments the GL itself rasterizes for the mesh's triangles through vp: each adds 1/255 to the
// red channel (additive blending; the book is far below 255 layers deep), read back and summed.
// With depth_test, only those that pass it in the mesh's order (what early depth testing shades).
inline double glFragments(platform::HeadlessDisplay& d, const mesh::BookMesh& m, const Eigen::Matrix4f& vp,
                   bool depth_test) {
  static const char* const kAttr[] = {"a_pos", nullptr};
  const GLuint prog = render::buildProgram(
      "count", "uniform mat4 u_vp; attribute vec3 a_pos; void main() { gl_Position = u_vp * vec4(a_pos, 1.0); }",
      "precision mediump float; void main() { gl_FragColor = vec4(1.0 / 255.0); }", kAttr);
  d.beginFrame();
  GLuint buf[2];
  glGenBuffers(2, buf);
  glBindBuffer(GL_ARRAY_BUFFER, buf[0]);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(m.vertexCount() * sizeof(mesh::Vertex)), m.vertices(), GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buf[1]);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(m.indexCount() * 2), m.indices(), GL_STATIC_DRAW);
  for (GLuint a = 0; a < 3; ++a) glDisableVertexAttribArray(a);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, GLsizei(sizeof(mesh::Vertex)), nullptr);
  glUseProgram(prog);
  glUniformMatrix4fv(glGetUniformLocation(prog, "u_vp"), 1, GL_FALSE, vp.data());
  glViewport(0, 0, d.width(), d.height());
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_POLYGON_OFFSET_FILL);
  glClearColor(0, 0, 0, 0);
  glDepthMask(GL_TRUE);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (depth_test) glEnable(GL_DEPTH_TEST); else glDisable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glEnable(GL_BLEND);
  glBlendFunc(GL_ONE, GL_ONE);
  for (const mesh::DrawRange& r : m.ranges())
    if (r.index_count > 0)
      glDrawElements(GL_TRIANGLES, r.index_count, GL_UNSIGNED_SHORT,
                     reinterpret_cast<const void*>(std::uintptr_t(r.first_index) * 2));
  std::vector<std::uint8_t> px(std::size_t(d.width()) * d.height() * 4);
  glReadPixels(0, 0, d.width(), d.height(), GL_RGBA, GL_UNSIGNED_BYTE, px.data());
  glDisable(GL_BLEND);
  glDeleteBuffers(2, buf);
  glDeleteProgram(prog);
  double sum = 0.0;
  for (std::size_t i = 0; i < px.size(); i += 4) sum += px[i];
  return sum;
}

}  // namespace folio::test
