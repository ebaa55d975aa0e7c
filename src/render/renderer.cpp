#include "render/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>

#include "eink/eink.h"
#include "render/shaders.h"

namespace folio::render {
namespace {

using mesh::Part;

// Linear albedo of each part's material (page images multiply the paper's).
const Eigen::Vector3f kPaper(0.88f, 0.87f, 0.83f);
const Eigen::Vector3f kEdges(0.80f, 0.78f, 0.72f);
const Eigen::Vector3f kBoard(0.22f, 0.06f, 0.05f);  // hard cover: dark red book cloth
const Eigen::Vector3f kCard(0.42f, 0.50f, 0.60f);   // soft cover: blue-gray card

int materialOf(Part p) {
  switch (p) {
    case Part::PageFront: case Part::PageBack: case Part::TransitFront: case Part::TransitBack:
      return shaders::kMaterialTranslucentPage;
    case Part::LeftTop: case Part::RightTop: return shaders::kMaterialPage;
    case Part::PageRim: case Part::LeftEdges: case Part::RightEdges: case Part::TransitRim:
      return shaders::kMaterialStripes;
    case Part::Boards: case Part::LeftBottom: case Part::RightBottom: return shaders::kMaterialPlain;
  }
  return shaders::kMaterialPlain;
}

// Parts that are in the hand or on the way to it: drawn over a block top they touch.
bool inHand(Part p) {
  return p == Part::PageFront || p == Part::PageBack || p == Part::PageRim || p == Part::TransitFront ||
         p == Part::TransitBack || p == Part::TransitRim;
}

GLuint texture2d(GLint filter, GLint wrap) {
  GLuint t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap);
  return t;
}

void bindMeshAttributes(bool position_only) {
  const auto stride = GLsizei(sizeof(mesh::Vertex));
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(0));
  if (position_only) {
    glDisableVertexAttribArray(1);
    glDisableVertexAttribArray(2);
    return;
  }
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(12));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(24));
}

const void* indexOffset(int first) {
  return reinterpret_cast<const void*>(std::uintptr_t(first) * sizeof(std::uint16_t));
}

}  // namespace

Renderer::Renderer(const RendererOptions& options, const mesh::BookMesh& mesh) : options_(options) {
  if (options_.width < 1 || options_.height < 1)
    throw RenderError("renderer: framebuffer size must be positive");
  if (options_.shadow_size <= 0) options_.shadow_size = shadowMapSize(options_.width, options_.height);
  if (!options_.warn)
    options_.warn = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  GLint target_fbo = 0, depth_bits = 0, max_tex = 0;
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &target_fbo);
  glGetIntegerv(GL_DEPTH_BITS, &depth_bits);
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_tex);

  // Page textures (pageTextureExtent): with OES_texture_npot, mipmaps of any size, at least the
  // page on screen; else powers of two (ES 2.0 mipmaps). Gray when every page image is, then
  // within the memory budget.
  const bool npot = !options_.force_pot_textures && hasGlExtension("GL_OES_texture_npot");
  page_texel_bytes_ = options_.page_channels == 1 || options_.page_channels == 3 ? options_.page_channels
                                                                                 : pageImageTexelBytes(options_.pages);
  const int slots = std::max(4, options_.cache_slots);
  TextureExtent ext = pageTextureExtent(options_.width, options_.height, options_.page_width,
                                        options_.page_height, npot, options_.page_texture_size,
                                        std::max(64, max_tex), options_.camera_view);
  if (options_.page_texture_size <= 0)
    ext = fitTextureBudget(ext, slots, page_texel_bytes_, options_.texture_budget, npot);
  page_tex_w_ = ext.width;
  page_tex_h_ = ext.height;
  TextureCacheOptions co;
  co.slots = slots;
  co.width = page_tex_w_;
  co.height = page_tex_h_;
  co.channels = page_texel_bytes_;
  co.decode_thread = options_.decode_thread;
  co.decode_buffers = options_.decode_buffers;
  co.decode = options_.decode;
  // Anisotropic filtering, for the page in hand only (draw()). Automatic: 4 samples on a GPU,
  // none on llvmpipe, where it cost 1.3-2.2x the CPU of a turn's frame (bench_render, README).
  const char* gl_renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const bool software = gl_renderer && (std::string_view(gl_renderer).starts_with("llvmpipe") ||
                                        std::string_view(gl_renderer).starts_with("softpipe"));
  const float want = options_.anisotropy > 0.0f ? options_.anisotropy : software ? 1.0f : 4.0f;
  if (want > 1.0f && hasGlExtension("GL_EXT_texture_filter_anisotropic")) {
    GLfloat most = 1.0f;
    glGetFloatv(GL_MAX_TEXTURE_MAX_ANISOTROPY_EXT, &most);
    anisotropy_ = std::max(1.0f, std::min(want, most));
  }
  cache_ = std::make_unique<TextureCache>(options_.pages, co, options_.warn);

  // Programs: the scene shader once per material (shaders.h), the shadow and the last passes.
  for (int m = 0; m < shaders::kSceneMaterials; ++m) {
    const std::string fs = "#version 100\n#define MATERIAL " + std::to_string(m) + "\n" + shaders::kSceneFragment;
    const std::string name = "scene, material " + std::to_string(m);
    const GLuint p = buildProgram(name.c_str(), shaders::kSceneVertex, fs.c_str(), shaders::kMeshAttributes);
    scene_prog_[m] = p;
    auto u = [p](const char* n) { return glGetUniformLocation(p, n); };
    su_[m] = {u("u_view_proj"),     u("u_light_view_proj"), u("u_albedo"),      u("u_other"),
              u("u_shadow"),        u("u_env_spec"),        u("u_tint"),        u("u_transmit"),
              u("u_diffuse"),       u("u_eye"),             u("u_light_pos"),   u("u_light_intensity"),
              u("u_sh"),            u("u_env_scale"),       u("u_roughness"),   u("u_f0"),
              u("u_shadow_on"),     u("u_shadow_packed"),   u("u_shadow_texel"), u("u_shadow_bias"),
              u("u_exposure"),      u("u_block_top"),     u("u_flip_u")};
  }
  shadow_prog_ = buildProgram("shadow", shaders::kShadowVertex, shaders::kShadowFragment,
                              shaders::kMeshAttributes);
  copy_prog_ = buildProgram("copy", shaders::kPostVertex, shaders::kCopyFragment,
                            shaders::kPostAttributes);
  shadow_vp_ = glGetUniformLocation(shadow_prog_, "u_light_view_proj");
  shadow_packed_u_ = glGetUniformLocation(shadow_prog_, "u_packed");
  copy_scene_ = glGetUniformLocation(copy_prog_, "u_scene");
  copy_size_ = glGetUniformLocation(copy_prog_, "u_size");
  if (options_.eink) {
    const std::string src = std::string(shaders::kEinkFragmentHead) + eink::ditherGlsl() +
                            shaders::kEinkFragmentMain;
    eink_prog_ = buildProgram("eink", shaders::kPostVertex, src.c_str(), shaders::kPostAttributes);
    eink_scene_ = glGetUniformLocation(eink_prog_, "u_scene");
    eink_size_ = glGetUniformLocation(eink_prog_, "u_size");
    eink_dither_ = glGetUniformLocation(eink_prog_, "u_folio_dither");
    eink_levels_ = glGetUniformLocation(eink_prog_, "u_folio_levels");
    dither_tex_ = texture2d(GL_NEAREST, GL_REPEAT);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_LUMINANCE, 8, 8, 0, GL_LUMINANCE, GL_UNSIGNED_BYTE,
                 eink::ditherThresholdTexture().data());
  }

  // Environment light (start-up, CPU) and its prefiltered map.
  env_ = makeEnvironment(options_.roughness);
  glGenTextures(1, &env_tex_);
  glBindTexture(GL_TEXTURE_CUBE_MAP, env_tex_);
  glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  constexpr int kFace = Environment::kSpecFace;
  for (int f = 0; f < 6; ++f)
    glTexImage2D(GLenum(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f), 0, GL_RGBA, kFace, kFace, 0, GL_RGBA,
                 GL_UNSIGNED_BYTE, env_.spec_rgba.data() + std::size_t(f) * kFace * kFace * 4);

  // Geometry: the index buffer never changes; the vertex buffer is sized once and refilled
  // where the mesh changed.
  glGenBuffers(1, &ibo_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh.indexCount() * sizeof(std::uint16_t)),
               mesh.indices(), GL_STATIC_DRAW);
  glGenBuffers(1, &vbo_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(mesh.vertexCount() * sizeof(mesh::Vertex)),
               mesh.vertices(), GL_DYNAMIC_DRAW);
  shown_.assign(mesh.vertices(), mesh.vertices() + mesh.vertexCount());  // what the GPU holds
  touched_.assign(std::size_t(mesh.vertexCount()), 0);
  const float tri[] = {-1.0f, -1.0f, 3.0f, -1.0f, -1.0f, 3.0f};
  glGenBuffers(1, &post_vbo_);
  glBindBuffer(GL_ARRAY_BUFFER, post_vbo_);
  glBufferData(GL_ARRAY_BUFFER, sizeof(tri), tri, GL_STATIC_DRAW);

  // The book's reach (a turning page rises up to a page width above the table).
  const float w = float(options_.page_width), h = float(options_.page_height);
  book_box_ = Eigen::AlignedBox3f(Eigen::Vector3f(-1.05f * w, -0.01f, -0.01f),
                                  Eigen::Vector3f(1.05f * w, 1.05f * w, h + 0.01f));
  buildShadowMap();

  // An offscreen target when the last pass is needed (e-ink) or the display has no depth buffer.
  offscreen_ = options_.eink || depth_bits <= 0;
  if (offscreen_) {
    off_color_ = texture2d(GL_NEAREST, GL_CLAMP_TO_EDGE);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, options_.width, options_.height, 0, GL_RGBA,
                 GL_UNSIGNED_BYTE, nullptr);
    glGenRenderbuffers(1, &off_depth_);
    glBindRenderbuffer(GL_RENDERBUFFER, off_depth_);
    // 24-bit depth where the GPU has it (llvmpipe renders into 16-bit depth markedly slower).
    const bool depth24 = hasGlExtension("GL_OES_depth24");
    off_depth_bytes_ = depth24 ? 4 : 2;
    glRenderbufferStorage(GL_RENDERBUFFER, depth24 ? GL_DEPTH_COMPONENT24_OES : GL_DEPTH_COMPONENT16,
                          options_.width, options_.height);
    glGenFramebuffers(1, &off_fbo_);
    glBindFramebuffer(GL_FRAMEBUFFER, off_fbo_);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, off_color_, 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, off_depth_);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw RenderError("renderer: the offscreen framebuffer is incomplete");
  }
  glBindFramebuffer(GL_FRAMEBUFFER, GLuint(target_fbo));

  block_top_ = blockTops(mesh);
  // Pages for the opening, and the ones a turn either way shows next.
  int visible[kVisiblePages], ahead[4];
  pagesInView(mesh, visible, ahead);
  cache_->prepare(visible, ahead, 4);
  // Start-up, not a frame: the opening shows its pages (a few rounds: the pool is small).
  for (int round = 0; options_.wait_for_opening && round < 8; ++round)
    if (cache_->finishDecodes(visible, ahead) + cache_->prepare(visible, ahead, 4) == 0 &&
        !cache_->decoding())
      break;
  uploads_seen_ = cache_->uploads();  // start-up's, not a frame's
  if (glGetError() != GL_NO_ERROR) throw RenderError("renderer: GL error during set-up");
}

float Renderer::pageOffset(const view::Camera& camera) const {
  const float dist = std::max(camera.zNear() * 1.01f, camera.depth({0.0f, 0.0f, 0.5f * float(options_.page_height)}));
  const float n = camera.zNear(), f = camera.zFar();
  const float depth_per_m = n * f / ((f - n) * dist * dist);
  // 20 um (the page lies on the block to within the collisions' micrometres), at least one
  // depth unit (a 16-bit buffer resolves ~0.4 mm here: there the page wins ties by one unit).
  return std::max(1.0f, 0.02e-3f * depth_per_m * float(1 << std::clamp(depth_bits_, 8, 24)));
}

// llvmpipe builds a shader variant (LLVM: seconds on a slow ARM core) at the first draw that uses
// it, keyed by the program and the rasterizer state, the polygon offset's value included. So the
// first lift of a page would pay for the page in hand's. Before the first frame's scene (and
// again if the camera changes the offset): one triangle with each scene program, with and without
// that offset, scissored to one pixel the frame's clear then paints over. (Measured on llvmpipe
// 15 at 320x240: the first lift's first frame 254-285 ms -> 63-75 ms; its second frame still
// builds something shadow-related, 235 ms, not covered here.)
void Renderer::warmUpShaders(const view::Camera& camera, float page_offset, const Rect& region) {
  glScissor(region.x, options_.height - region.bottom(), 1, 1);
  glActiveTexture(GL_TEXTURE2);
  glBindTexture(GL_TEXTURE_2D, shadow_tex_);
  glActiveTexture(GL_TEXTURE3);
  glBindTexture(GL_TEXTURE_CUBE_MAP, env_tex_);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, cache_->texture(-1));
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, cache_->texture(-1));
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_);
  bindMeshAttributes(false);
  for (int m = 0; m < shaders::kSceneMaterials; ++m) {
    glUseProgram(scene_prog_[m]);
    setFrameUniforms(m, camera);
    glDrawElements(GL_TRIANGLES, 3, GL_UNSIGNED_SHORT, indexOffset(0));
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(0.0f, -page_offset);
    glDrawElements(GL_TRIANGLES, 3, GL_UNSIGNED_SHORT, indexOffset(0));
    glDisable(GL_POLYGON_OFFSET_FILL);
  }
  glScissor(region.x, options_.height - region.bottom(), region.w, region.h);
  warmed_offset_ = page_offset;
}

Renderer::~Renderer() {
  const GLuint buffers[] = {vbo_, ibo_, post_vbo_};
  glDeleteBuffers(3, buffers);
  for (GLuint prog : scene_prog_)
    if (prog) glDeleteProgram(prog);
  for (GLuint prog : {shadow_prog_, copy_prog_, eink_prog_})
    if (prog) glDeleteProgram(prog);
  const GLuint textures[] = {env_tex_, dither_tex_, shadow_tex_, off_color_};
  glDeleteTextures(4, textures);
  const GLuint rbs[] = {shadow_depth_rb_, off_depth_};
  glDeleteRenderbuffers(2, rbs);
  const GLuint fbos[] = {shadow_fbo_, off_fbo_};
  glDeleteFramebuffers(2, fbos);
}

void Renderer::buildShadowMap() {
  const float w = float(options_.page_width), h = float(options_.page_height);
  const Eigen::Vector3f centre(0.0f, 0.0f, 0.5f * h);
  light_pos_ = options_.light_position.value_or(
      centre + Eigen::Vector3f(-0.35f, 0.75f, 0.55f).normalized() * (2.5f * std::max(w, h)));
  const float dist = (light_pos_ - centre).norm();
  const float radius = 0.5f * book_box_.sizes().norm();
  const float fov = 2.0f * std::asin(std::min(0.95f, radius / std::max(dist, 1e-3f)));
  const float z_near = std::max(0.01f * dist, dist - radius), z_far = dist + radius;
  const Eigen::Vector3f up = std::abs((centre - light_pos_).normalized().y()) > 0.99f
                                 ? Eigen::Vector3f(0.0f, 0.0f, -1.0f)
                                 : Eigen::Vector3f(0.0f, 1.0f, 0.0f);
  const view::Camera light(light_pos_, centre, up, fov, 1.0f, z_near, z_far);
  light_view_proj_ = light.viewProjection();
  // Window depth changes by f n / ((f - n) z^2) per metre at distance z: the bias is ~2 mm there,
  // more than a page's thickness (both sides of a lit page count as lit), less than any gap
  // that should cast a visible shadow.
  shadow_bias_ = 0.002f * z_far * z_near / ((z_far - z_near) * dist * dist);

  const int s = std::max(64, options_.shadow_size);
  packed_ = options_.force_packed_depth || !hasGlExtension("GL_OES_depth_texture");
  glGenFramebuffers(1, &shadow_fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo_);
  if (!packed_) {
    shadow_tex_ = texture2d(GL_NEAREST, GL_CLAMP_TO_EDGE);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT, s, s, 0, GL_DEPTH_COMPONENT, GL_UNSIGNED_INT,
                 nullptr);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, shadow_tex_, 0);
    if (glGetError() != GL_NO_ERROR ||
        glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      glDeleteTextures(1, &shadow_tex_);
      shadow_tex_ = 0;
      packed_ = true;  // a driver that lists the extension but cannot render to it
    }
  }
  if (packed_) {
    shadow_tex_ = texture2d(GL_NEAREST, GL_CLAMP_TO_EDGE);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, s, s, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, shadow_tex_, 0);
    glGenRenderbuffers(1, &shadow_depth_rb_);
    glBindRenderbuffer(GL_RENDERBUFFER, shadow_depth_rb_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT16, s, s);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, shadow_depth_rb_);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw RenderError("renderer: the shadow-map framebuffer is incomplete");
  }
  shadow_stale_ = true;
}

long long Renderer::textureBytes() const {
  const long long s = std::max(64, options_.shadow_size);
  long long bytes = cache_->bytes() + 6LL * Environment::kSpecFace * Environment::kSpecFace * 4;
  bytes += packed_ ? s * s * (4 + 2) : s * s * 4;
  if (dither_tex_) bytes += 64;
  if (offscreen_) bytes += (long long)options_.width * options_.height * (4 + off_depth_bytes_);
  return bytes;
}

void Renderer::upload(const mesh::BookMesh& mesh) {
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  for (const mesh::VertexSpan& s : mesh.changedSpans())
    if (s.count > 0) {
      glBufferSubData(GL_ARRAY_BUFFER, GLintptr(s.first * sizeof(mesh::Vertex)),
                      GLsizeiptr(s.count * sizeof(mesh::Vertex)), mesh.vertices() + s.first);
      vertex_bytes_pending_ += (long long)s.count * (long long)sizeof(mesh::Vertex);
    }
  // A part that only vanished (a travelling leaf that arrived) changes no vertex but its shadow.
  if (!mesh.changedSpans().empty() || !mesh.changedBox().isEmpty()) shadow_stale_ = true;
  // The mesh's changed box holds the triangles that moved; a triangle whose normals turned
  // without moving changes its shading too. Every triangle with a vertex whose position or
  // normal differs from what was shown adds where it was and where it is now.
  const mesh::Vertex* v = mesh.vertices();
  for (const mesh::VertexSpan& s : mesh.changedSpans())
    for (int i = s.first; i < s.first + s.count; ++i) {
      const mesh::Vertex& a = v[i];
      const mesh::Vertex& b = shown_[std::size_t(i)];
      float d = 0.0f;
      for (int k = 0; k < 3; ++k)
        d = std::max({d, std::abs(a.pos[k] - b.pos[k]) * 1e3f, std::abs(a.normal[k] - b.normal[k])});
      touched_[std::size_t(i)] = d > 2e-3f;  // 2 um of travel or ~0.1 degree of turn
    }
  changed_reach_ = mesh.changedBox();
  const std::uint16_t* idx = mesh.indices();
  for (const mesh::DrawRange& r : mesh.ranges())
    for (int t = r.first_index; t + 2 < r.first_index + r.index_count; t += 3) {
      if (!touched_[idx[t]] && !touched_[idx[t + 1]] && !touched_[idx[t + 2]]) continue;
      for (int k = 0; k < 3; ++k) {
        changed_reach_.extend(Eigen::Vector3f(v[idx[t + k]].pos));
        changed_reach_.extend(Eigen::Vector3f(shown_[idx[t + k]].pos));
      }
    }
  for (const mesh::VertexSpan& s : mesh.changedSpans())
    for (int i = s.first; i < s.first + s.count; ++i) {
      shown_[std::size_t(i)] = v[i];
      touched_[std::size_t(i)] = 0;
    }
  block_top_ = blockTops(mesh);
}

Eigen::Vector2f Renderer::blockTops(const mesh::BookMesh& mesh) {
  Eigen::Vector2f top(0.0f, 0.0f);
  for (int side = 0; side < 2; ++side) {
    const mesh::DrawRange& r = mesh.range(side == 0 ? Part::LeftTop : Part::RightTop);
    float y = 0.0f;
    for (int i = r.first_index; i < r.first_index + r.index_count; ++i)
      y = std::max(y, mesh.vertices()[mesh.indices()[i]].pos[1]);
    top[side] = y;
  }
  return top;
}

Rect Renderer::damage(const mesh::BookMesh& mesh, const view::Camera& camera) const {
  // Nothing changed in the last update (then upload() was not called either), or nothing on
  // screen. A part that vanished changes no vertex, only the box.
  if ((mesh.changedSpans().empty() && mesh.changedBox().isEmpty()) || changed_reach_.isEmpty()) return {};
  const Eigen::AlignedBox3f& box = changed_reach_;
  // The changed box's shadow on the table plane (y = 0) from the point light.
  Eigen::AlignedBox3f reach = box;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3f p = box.corner(Eigen::AlignedBox3f::CornerType(c));
    const float drop = light_pos_.y() - p.y();
    if (drop > 1e-4f) reach.extend(light_pos_ + (p - light_pos_) * (light_pos_.y() / drop));
  }
  reach = reach.intersection(book_box_.merged(box));
  return eink::damageRect(reach.min(), reach.max(), camera.viewProjection(), options_.width,
                          options_.height, eink::DamageOptions{2, 8});
}

void Renderer::pagesInView(const mesh::BookMesh& mesh, int visible[kVisiblePages], int ahead[4]) const {
  const mesh::DrawRange& front = mesh.range(Part::PageFront);
  const mesh::DrawRange& back = mesh.range(Part::PageBack);
  const mesh::DrawRange& left = mesh.range(Part::LeftTop);
  const mesh::DrawRange& right = mesh.range(Part::RightTop);
  auto shown = [](const mesh::DrawRange& r) { return r.index_count > 0 ? r.page : -1; };
  visible[0] = shown(front);
  visible[1] = shown(back);
  visible[2] = shown(left);
  visible[3] = shown(right);
  visible[4] = shown(mesh.range(Part::TransitFront));  // a leaf between a block and the hand
  visible[5] = shown(mesh.range(Part::TransitBack));
  visible[6] = book::otherSideImage(visible[2]);      // seen through the blocks' top leaves
  visible[7] = book::otherSideImage(visible[3]);
  // What a turn shows next (book/leaf_images.h, through the mesh).
  for (int k = 0; k < 4; ++k) ahead[k] = mesh.images().ahead[std::size_t(k)];
}

void Renderer::drawShadowPass(const mesh::BookMesh& mesh, PassCost& cost) {
  const int s = std::max(64, options_.shadow_size);
  const Rect target{0, 0, s, s};
  cost.pixels = target.area();
  glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo_);
  glViewport(0, 0, s, s);
  glDisable(GL_SCISSOR_TEST);
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  glColorMask(packed_, packed_, packed_, packed_);
  glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
  glClear(GL_DEPTH_BUFFER_BIT | (packed_ ? GL_COLOR_BUFFER_BIT : 0));
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.5f, 2.0f);
  glUseProgram(shadow_prog_);
  glUniformMatrix4fv(shadow_vp_, 1, GL_FALSE, light_view_proj_.data());
  glUniform1f(shadow_packed_u_, packed_ ? 1.0f : 0.0f);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_);
  bindMeshAttributes(true);
  // Consecutive present parts share one call (their index runs are adjacent).
  int first = -1, count = 0;
  for (const mesh::DrawRange& r : mesh.ranges()) {
    if (r.index_count <= 0) continue;
    if (first >= 0 && first + count == r.first_index) {
      count += r.index_count;
      continue;
    }
    if (first >= 0) {
      glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_SHORT, indexOffset(first));
      this->count(mesh, first, count, light_view_proj_, s, s, target, cost);
    }
    first = r.first_index;
    count = r.index_count;
  }
  if (first >= 0) {
    glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_SHORT, indexOffset(first));
    this->count(mesh, first, count, light_view_proj_, s, s, target, cost);
  }
  glDisable(GL_POLYGON_OFFSET_FILL);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  shadow_stale_ = false;
}

void Renderer::setFrameUniforms(int m, const view::Camera& camera) {
  const SceneUniforms& u = su_[m];
  glUniformMatrix4fv(u.view_proj, 1, GL_FALSE, camera.viewProjection().data());
  glUniformMatrix4fv(u.light_view_proj, 1, GL_FALSE, light_view_proj_.data());
  glUniform1i(u.albedo, 0);
  glUniform1i(u.other, 1);
  glUniform1i(u.shadow, 2);
  glUniform1i(u.env_spec, 3);
  glUniform3fv(u.eye, 1, camera.eye().data());
  glUniform3fv(u.light_pos, 1, light_pos_.data());
  const float d2 = (light_pos_ - Eigen::Vector3f(0.0f, 0.0f, 0.5f * float(options_.page_height)))
                       .squaredNorm();
  const Eigen::Vector3f intensity = Eigen::Vector3f(1.0f, 0.97f, 0.92f) * options_.light_irradiance * d2;
  glUniform3fv(u.light_intensity, 1, intensity.data());
  glUniform3fv(u.sh, 9, env_.irradiance_sh[0].data());
  glUniform1f(u.env_scale, env_.spec_scale);
  glUniform1f(u.roughness, env_.roughness);
  glUniform1f(u.f0, 0.04f);
  glUniform1f(u.shadow_on, options_.shadows ? 1.0f : 0.0f);
  glUniform1f(u.shadow_packed, packed_ ? 1.0f : 0.0f);
  glUniform1f(u.shadow_texel, 1.0f / float(std::max(64, options_.shadow_size)));
  glUniform1f(u.shadow_bias, shadow_bias_);
  glUniform1f(u.exposure, options_.exposure);
  glUniform2f(u.block_top, block_top_.x(), block_top_.y());
  glUniform1f(u.flip_u, camera.mirrored() ? 1.0f : 0.0f);
}

void Renderer::drawScene(const mesh::BookMesh& mesh, const view::Camera& camera, const Rect& region,
                         PassCost& cost) {
  cost.pixels = region.area();
  glActiveTexture(GL_TEXTURE2);
  glBindTexture(GL_TEXTURE_2D, shadow_tex_);
  glActiveTexture(GL_TEXTURE3);
  glBindTexture(GL_TEXTURE_CUBE_MAP, env_tex_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_);
  bindMeshAttributes(false);

  // The page in the hand wins depth ties with the block top it lies on (its underside is that
  // surface: the collisions and the mesh use the same one, BlockSurface). The offset is 20 um in
  // window-depth units at the book's distance (pageOffset); it once was 0.4 mm, which hid a
  // block top that rose above the page near the binding (tests/unit/headless/test_page_on_block.cpp,
  // PageInHand.LyingOnItsBlockShowsOnlyItself, checks nothing of the block shows through).
  const float page_offset = pageOffset(camera);
  bool set[shaders::kSceneMaterials] = {};
  int current = -1;
  const int front_page = mesh.range(Part::PageFront).page, back_page = mesh.range(Part::PageBack).page;
  const int transit_front = mesh.range(Part::TransitFront).page, transit_back = mesh.range(Part::TransitBack).page;
  for (const mesh::DrawRange& r : mesh.ranges()) {
    if (r.index_count <= 0) continue;
    const int m = materialOf(r.part);
    if (m != current) {
      glUseProgram(scene_prog_[m]);
      if (!set[m]) setFrameUniforms(m, camera);
      set[m] = true;
      current = m;
    }
    const SceneUniforms& u = su_[m];
    const Eigen::Vector3f& tint = m == shaders::kMaterialStripes ? kEdges
                                  : r.part == Part::Boards       ? (options_.soft_cover ? kCard : kBoard)
                                                                 : kPaper;
    glUniform3fv(u.tint, 1, tint.data());
    // The travelling leaf is one leaf thick, the grip as many as it holds; a block's top leaf
    // lies on the others. Parts without an image reflect everything on their side.
    const bool transit = r.part == Part::TransitFront || r.part == Part::TransitBack;
    const ShowThrough st = m == shaders::kMaterialTranslucentPage ? (transit ? leaf_ : grip_)
                           : m == shaders::kMaterialPage          ? block_
                                                                  : ShowThrough{};
    glUniform1f(u.transmit, st.transmit);
    glUniform1f(u.diffuse, st.diffuse);
    if (m <= shaders::kMaterialPage) {
      // Seen through it: the other side of the same leaf (a grip: its other outer side).
      const int other = r.part == Part::PageFront      ? back_page
                        : r.part == Part::PageBack     ? front_page
                        : r.part == Part::TransitFront ? transit_back
                        : r.part == Part::TransitBack  ? transit_front
                                                       : book::otherSideImage(r.page);
      // The page in hand tilts: anisotropic filtering keeps it sharp along the tilt. Pages at
      // rest face the camera (a round footprint), and there llvmpipe's anisotropic path samples
      // coarser than trilinear filtering (test_sharp_text.cpp: 13.8 against 36.8 dB), so they
      // get none. Set at every bind: a texture's setting must not depend on its history.
      const bool tilted = r.part == Part::PageFront || r.part == Part::PageBack || transit;
      const GLfloat aniso = tilted ? anisotropy_ : 1.0f;
      glActiveTexture(GL_TEXTURE0);
      glBindTexture(GL_TEXTURE_2D, cache_->texture(r.page));
      if (anisotropy_ > 1.0f) glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MAX_ANISOTROPY_EXT, aniso);
      glActiveTexture(GL_TEXTURE1);
      glBindTexture(GL_TEXTURE_2D, cache_->texture(other));
      if (anisotropy_ > 1.0f) glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MAX_ANISOTROPY_EXT, aniso);
    }
    const bool in_hand = inHand(r.part);
    if (in_hand) {
      glEnable(GL_POLYGON_OFFSET_FILL);
      glPolygonOffset(0.0f, -page_offset);
    }
    glDrawElements(GL_TRIANGLES, r.index_count, GL_UNSIGNED_SHORT, indexOffset(r.first_index));
    if (in_hand) glDisable(GL_POLYGON_OFFSET_FILL);
    count(mesh, r.first_index, r.index_count, camera.viewProjection(), options_.width,
          options_.height, region, cost, shaders::kPageImageFetches[m] * shaders::kTrilinearTexels);
  }
}

int Renderer::prefetch(const mesh::BookMesh& mesh, int budget) {
  int visible[kVisiblePages], ahead[4];
  pagesInView(mesh, visible, ahead);
  return cache_->prepare(visible, ahead, budget);
}

bool Renderer::pagesArrived(const mesh::BookMesh& mesh) {
  if (missing_count_ == 0) return false;
  prefetch(mesh, 0);
  for (int k = 0; k < missing_count_; ++k)
    if (cache_->resident(missing_[k]) || cache_->failed(missing_[k])) return true;
  return false;
}

int Renderer::finishDecodes(const mesh::BookMesh& mesh) {
  int visible[kVisiblePages], ahead[4];
  pagesInView(mesh, visible, ahead);
  return cache_->finishDecodes(visible, ahead);
}

FrameStats Renderer::draw(const mesh::BookMesh& mesh, const view::Camera& camera, const Rect* region,
                          Output output) {
  FrameStats stats;
  GLint target = 0;
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &target);
  const Rect screen{0, 0, options_.width, options_.height};
  stats.region = region ? region->intersected(screen) : screen;
  FrameCost& cost = stats.cost;
  cost.screen_pixels = screen.area();
  // Uploads between draws (prefetch at rest, upload()) count in the next drawn frame.
  const long long page_bytes = (long long)page_tex_w_ * page_tex_h_ * page_texel_bytes_;
  cost.texture_bytes_uploaded = (cache_->uploads() - uploads_seen_) * page_bytes;
  cost.vertex_bytes_uploaded = vertex_bytes_pending_;
  if (stats.region.empty()) {
    stats.texture_bytes = textureBytes();
    return stats;
  }

  int visible[kVisiblePages], ahead[4];
  pagesInView(mesh, visible, ahead);
  stats.uploads = cache_->prepare(visible, ahead, 1);
  missing_count_ = 0;
  // (With fewer slots than pages in view some never arrive: then it is never incomplete.)
  if (options_.decode_thread && cache_->slots() >= kVisiblePages)
    for (int page : visible)
      if (cache_->awaited(page)) missing_[missing_count_++] = page;
  // Show-through from the paper's opacity (show_through.h): the grip as thick as it holds.
  const int held = std::max(1, mesh.images().held);
  const ShowThrough opaque{1.0f, 0.0f};
  block_ = showThrough(options_.opacity, 1);  // the switch below is the page in hand's only
  grip_ = options_.translucency ? showThrough(options_.opacity, held) : opaque;
  leaf_ = options_.translucency ? block_ : opaque;

  if (options_.shadows && shadow_stale_) {
    drawShadowPass(mesh, cost.shadow);
    cost.cleared_pixels += cost.shadow.pixels;
    stats.shadow_pass = true;
  }

  // Gray output needs the e-ink pass (RendererOptions::eink); without it the frame is colour.
  if (!eink_prog_) output = Output::Color;
  const bool post = offscreen_ || output != Output::Color;
  glBindFramebuffer(GL_FRAMEBUFFER, post ? off_fbo_ : GLuint(target));
  glGetIntegerv(GL_DEPTH_BITS, &depth_bits_);
  glViewport(0, 0, options_.width, options_.height);
  glEnable(GL_SCISSOR_TEST);
  const Rect& r = stats.region;
  glScissor(r.x, options_.height - r.bottom(), r.w, r.h);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);  // thin parts are seen from both sides; the shader flips the normal
  if (const float offset = pageOffset(camera); offset != warmed_offset_) warmUpShaders(camera, offset, r);
  const Eigen::Vector3f& bg = options_.clear_color;
  glClearColor(bg.x(), bg.y(), bg.z(), 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  cost.cleared_pixels += r.area();
  drawScene(mesh, camera, r, cost.scene);

  if (post) {
    glBindFramebuffer(GL_FRAMEBUFFER, GLuint(target));
    glDisable(GL_DEPTH_TEST);
    const bool dither = output != Output::Color;
    glUseProgram(dither ? eink_prog_ : copy_prog_);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, off_color_);
    if (dither) {
      glUniform1i(eink_scene_, 0);
      glUniform2f(eink_size_, float(options_.width), float(options_.height));
      glActiveTexture(GL_TEXTURE1);
      glBindTexture(GL_TEXTURE_2D, dither_tex_);
      glUniform1i(eink_dither_, 1);
      glUniform1f(eink_levels_, output == Output::Mono ? 2.0f : 16.0f);
    } else {
      glUniform1i(copy_scene_, 0);
      glUniform2f(copy_size_, float(options_.width), float(options_.height));
    }
    glBindBuffer(GL_ARRAY_BUFFER, post_vbo_);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
    glDisableVertexAttribArray(1);
    glDisableVertexAttribArray(2);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    // The full-screen triangle of post_vbo_ (z = 0, w = 1), under the scene's scissor.
    cost.post = {1, 3, 1, 0.0, r.area()};
    if (options_.count_fragments) {
      const Eigen::Vector4f tri[3] = {{-1.0f, -1.0f, 0.0f, 1.0f}, {3.0f, -1.0f, 0.0f, 1.0f},
                                      {-1.0f, 3.0f, 0.0f, 1.0f}};
      cost.post.fragments = trianglePixels(tri, options_.width, options_.height, r);
    }
  }
  glDisable(GL_SCISSOR_TEST);
  uploads_seen_ = cache_->uploads();
  vertex_bytes_pending_ = 0;
  stats.draw_calls = cost.shadow.draw_calls + cost.scene.draw_calls + cost.post.draw_calls;
  stats.texture_bytes = textureBytes();
  return stats;
}

}  // namespace folio::render
