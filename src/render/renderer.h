#pragma once
// The book on screen: draws a mesh::BookMesh through a view::Camera into the framebuffer bound
// when draw() is called (the display's), GLES2 only.
//
// The parts in the hand (the active page, and a leaf travelling between a block and the grip)
// share the page's shading: translucent sides (the travelling leaf one leaf thick), striped rim,
// shadows cast, depth ties with a block top they lie on won. Every leaf shows its own other side
// through it, mirrored, by the paper's opacity, and nothing of the leaf below (show_through.h).
//
// Per frame: a shadow pass from the point light (only when the mesh changed), the scene pass
// (seed Eq. 15-17 with the environment light and the shadow map; shaders.cpp), and — for e-ink
// output or a target without a depth buffer — a last full-screen pass from an offscreen buffer
// that dithers to 16 or 2 grays (the display branch's snippet, eink::ditherGlsl()) or copies.
// Everything GL is allocated in the constructor; the first frame first draws every scene shader
// variant once (llvmpipe compiles a variant on its first draw: seconds on a slow ARM core, which
// would otherwise be the first page lift's). draw() allocates nothing on the heap; page images
// are decoded into buffers made at start-up, on a worker thread with decode_thread
// (texture_cache.h, page_decoder.h).
//
// A mirrored camera (view/camera.h: right-to-left books) gives the mirror image of the same book
// state, page images excepted: their u is flipped so print reads normally (the recto's right
// edge at the binding). Nothing else changes: culling is off and the shaders light in the world.
//
// The GL context must be current (display.beginFrame() called) for construction, every call
// and destruction.
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/rect.h"
#include "mesh/book_mesh.h"
#include "render/environment.h"
#include "render/gl.h"
#include "render/show_through.h"
#include "render/texture_cache.h"
#include "view/camera.h"

namespace folio::render {

// Colour (sRGB), or the e-ink last pass: gray dithered to 16 levels or to 2.
enum class Output { Color, Gray16, Mono };

struct RendererOptions {
  int width = 0, height = 0;            // pixels of the framebuffer draw() renders into
  double page_width = 0.148;            // m, binding to fore-edge
  double page_height = 0.210;           // m, along the binding
  double opacity = 0.93;                // the paper's ISO 2471 opacity: show-through (show_through.h)
  std::vector<PageSource> pages;        // by image number (2k recto, 2k+1 verso of leaf k)
  int cache_slots = 10;                 // page textures resident at once (>= 4)
  bool decode_thread = false;           // decode page images off the frame path (a live device)
  int decode_buffers = 3;               // decodes in flight at once with decode_thread
  PageDecodeFn decode;                  // empty: the image decoder (tests slow it down)
  bool wait_for_opening = true;         // the constructor waits for the opening's pages
  int page_texture_size = 0;            // page textures' height; 0: from the display (pageTextureExtent)
  std::optional<view::CameraView> camera_view;  // the camera the book is shown through: page
                                        // textures are sized for it too, so it does not magnify
                                        // a page at rest (pageTextureExtent)
  long long texture_budget = 48ll << 20;  // bytes, most the page slots may take (mip levels
                                        // included): larger textures are scaled down to fit
  int page_channels = 0;                // page textures: 1 gray (GL_LUMINANCE: a third of the
                                        // memory and uploads; colour pages by luma), 3 RGB, 0 gray
                                        // when every page image is one-channel (pageImageTexelBytes)
  bool force_pot_textures = false;      // powers of two even where the driver has OES_texture_npot
  float anisotropy = 0.0f;              // the page in hand's most samples along its tilt, where the
                                        // driver has EXT_texture_filter_anisotropic; 1: none; 0:
                                        // 4 on a GPU, none on llvmpipe (its cost, renderer.cpp)
  int shadow_size = 1024;               // shadow map, square; 0: from the display (shadowMapSize)
  bool shadows = true;
  bool translucency = true;             // off: the page in hand opaque, k_t = 0, k_d = 1 - F
  bool eink = false;                    // draw() will be asked for Gray16 / Mono
  bool soft_cover = false;              // the Boards part is a soft cover's card, not cloth boards
  bool force_packed_depth = false;      // use the RGBA-packed shadow map even with depth textures
  bool count_fragments = false;         // FrameStats::cost's fragment estimate (CPU: costs ~a
                                        // vertex transform per triangle corner per pass)
  std::optional<Eigen::Vector3f> light_position;  // world m; default above the left shoulder
  float light_irradiance = 2.0f;        // of the point light at the book's centre
  float exposure = 0.75f;               // white paper at rest reflects all its albedo
                                        // (show_through.h): kept short of clipping
  float roughness = 0.6f;               // paper's GGX roughness
  Eigen::Vector3f clear_color{0.13f, 0.14f, 0.16f};  // sRGB background
  WarningSink warn;                     // one line per broken page image; default: stderr
};

// What one pass of a frame asks of the GPU. Draw calls, vertices and triangles are always
// counted (a few integer adds per draw call); fragments only with
// RendererOptions::count_fragments.
struct PassCost {
  int draw_calls = 0;
  long long vertices = 0;    // indices submitted: vertex shader runs without a post-transform cache
  long long triangles = 0;
  double fragments = 0.0;    // pixels the pass's triangles cover (trianglePixels), depth-test
                             // rejects included: an upper bound on fragments shaded
  long long pixels = 0;      // of the pass's target inside its viewport and scissor
  // Page-image bytes the fragments read (count_fragments only): fragments of the page
  // materials x their texel fetches (shaders.h: kPageImageFetches, trilinear) x bytes per page
  // texel. Like fragments, an upper bound (depth rejects included); anisotropic filtering (a
  // GPU's page in hand) reads more, the shadow map, environment and e-ink copy are not counted.
  double texture_bytes_sampled = 0.0;
};

struct FrameCost {
  PassCost shadow, scene, post;         // shadow map, the book, the e-ink / copy pass
  long long cleared_pixels = 0;         // glClear (shadow map + the scene's region)
  long long texture_bytes_uploaded = 0; // page images sent since the last draw (level 0; the
                                        // mip levels are made on the GPU: +1/3 of that written)
  long long vertex_bytes_uploaded = 0;  // glBufferSubData since the last draw
  long long screen_pixels = 0;
  double fragments() const { return shadow.fragments + scene.fragments + post.fragments; }
  double textureBytesSampled() const {
    return shadow.texture_bytes_sampled + scene.texture_bytes_sampled + post.texture_bytes_sampled;
  }
  // Fragments in screen-sized passes per screen pixel (the shadow pass has its own target).
  double overdraw() const {
    return screen_pixels > 0 ? (scene.fragments + post.fragments) / double(screen_pixels) : 0.0;
  }
};

// Pixels a triangle covers, from its clip-space corners (after the view-projection): clipped to
// the near plane (z >= -w), projected into a vw x vh viewport and clipped to `clip` (pixels,
// top-left origin). The area, not a count of pixel centres: within a pixel per edge of the
// rasterised count, so exact enough for large triangles and unbiased for small ones.
double trianglePixels(const Eigen::Vector4f corners[3], int vw, int vh, const Rect& clip);

struct FrameStats {
  FrameCost cost;
  int draw_calls = 0;            // glDrawElements/glDrawArrays this frame (all passes)
  int uploads = 0;               // page textures uploaded this frame
  bool shadow_pass = false;      // the shadow map was redrawn
  long long texture_bytes = 0;   // GPU texture + renderbuffer memory held by the renderer
  Rect region;                   // what was redrawn (top-left origin)
};

// Side of the page textures for a display: the page's height on screen through the default
// camera, rounded to the nearer power of two, clamped to [256, 2048].
int pageTextureSize(int width, int height, double page_width, double page_height);
// The shadow map a display needs: the power of two at or above its longest side, 256..1024. A
// finer map than the screen buys nothing, and on a small or slow display (llvmpipe on an ARM
// core) the shadow pass would cost more than the picture.
int shadowMapSize(int width, int height);

// The page textures' size (texels). npot (the driver has OES_texture_npot: mipmaps of any size):
// the page's largest size on screen at rest through the spread and the reading camera and
// on_screen (view::texturePageOnScreen), rounded up, so none magnifies it; side > 0 sets the
// height instead.
// Else powers of two: the height pageTextureSize (or the nearest power of two to side), the
// width the nearest power of two to the page's aspect (ES 2.0 has mipmaps only for those).
// Both at most max_side.
struct TextureExtent {
  int width = 0, height = 0;
};
TextureExtent pageTextureExtent(int width, int height, double page_width, double page_height, bool npot,
                                int side, int max_side,
                                std::optional<view::CameraView> on_screen = std::nullopt);
// Bytes a page texel takes: 1 (GL_LUMINANCE) when every page with an image file is one-channel
// (PageSource::channels; unknown counts as colour) and there is one, else 3 (GL_RGB).
int pageImageTexelBytes(const std::vector<PageSource>& pages);
// The extent scaled down (keeping its aspect; powers of two halved when !npot) until `slots`
// textures of it, texel_bytes a texel with their mip levels, take at most budget bytes.
TextureExtent fitTextureBudget(TextureExtent e, int slots, int texel_bytes, long long budget, bool npot);

class Renderer {
 public:
  // Uploads the whole mesh (static index buffer, vertex buffer sized once), builds the
  // environment, the shadow map and the programs, and prefetches the pages around the opening.
  // Throws RenderError (with the shader log) when GL set-up fails.
  Renderer(const RendererOptions& options, const mesh::BookMesh& mesh);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // After mesh.update() returned true: copies the changed vertex spans (glBufferSubData) and
  // marks the shadow map stale.
  void upload(const mesh::BookMesh& mesh);

  // Pixels the last mesh change touches on screen: the changed box united with every triangle
  // that moved or turned (old and new place), and its shadow on the book (cast from the light
  // onto the table plane), through the camera. Empty when nothing changed. Call after upload().
  Rect damage(const mesh::BookMesh& mesh, const view::Camera& camera) const;

  // Draws the book into the framebuffer bound now. region: only this rectangle is redrawn
  // (scissor; the rest keeps the last frame); nullptr = everything. Gray16/Mono need
  // RendererOptions::eink (otherwise the frame is drawn in colour).
  FrameStats draw(const mesh::BookMesh& mesh, const view::Camera& camera, const Rect* region,
                  Output output = Output::Color);

  // Uploads up to `budget` of the pages a turn either way would show next (for idle frames: a
  // book at rest draws nothing but can get ready). Returns the uploads made. With decode_thread
  // it queues their decodes and uploads finished ones; it never waits (waitForDecode does).
  int prefetch(const mesh::BookMesh& mesh, int budget);
  // The last draw() showed blank paper for a page in view whose decode had not finished
  // (decode_thread only): the view is incomplete until pagesArrived() says so.
  bool viewIncomplete() const { return missing_count_ > 0; }
  // Collects finished decodes (never waits) and says whether a page the last draw() lacked is
  // resident now: the caller should redraw the whole view.
  bool pagesArrived(const mesh::BookMesh& mesh);
  // A page decode is queued or under way (decode_thread only).
  bool decoding() const { return cache_->decoding(); }
  // For a loop at rest: waits up to timeout_ms for a decode to finish (false: none in flight).
  bool waitForDecode(double timeout_ms) { return cache_->waitForDecode(timeout_ms); }
  // Waits for the decodes under way and uploads those in view or ahead (tests: a frame whose
  // textures are all resident, whatever the worker's timing).
  int finishDecodes(const mesh::BookMesh& mesh);

  const TextureCache& cache() const { return *cache_; }
  bool depthTextureShadows() const { return !packed_; }
  const Eigen::Vector3f& lightPosition() const { return light_pos_; }
  long long textureBytes() const;
  int pageTextureWidth() const { return page_tex_w_; }   // every page texture's size (texels)
  int pageTextureHeight() const { return page_tex_h_; }
  int pageTexelBytes() const { return page_texel_bytes_; }  // 1: gray (GL_LUMINANCE), 3: RGB
  float anisotropy() const { return anisotropy_; }      // 1: none (no extension or option)
  const RendererOptions& options() const { return options_; }

 private:
  struct SceneUniforms {
    GLint view_proj, light_view_proj, albedo, other, shadow, env_spec, tint, transmit,
        diffuse, eye, light_pos, light_intensity, sh, env_scale, roughness, f0, shadow_on, shadow_packed,
        shadow_texel, shadow_bias, exposure, block_top, flip_u;
  };
  void buildShadowMap();
  float pageOffset(const view::Camera& camera) const;  // the page in hand's depth offset
  void warmUpShaders(const view::Camera& camera, float page_offset, const Rect& region);
  void warmUpShaders(const mesh::BookMesh& mesh);
  void drawShadowPass(const mesh::BookMesh& mesh, PassCost& cost);
  void drawScene(const mesh::BookMesh& mesh, const view::Camera& camera, const Rect& region,
                 PassCost& cost);
  // One glDrawElements' share of the pass's cost (fragments through vp into the pass's target;
  // page_texels: page-image texels each fragment reads).
  void count(const mesh::BookMesh& mesh, int first, int count, const Eigen::Matrix4f& vp, int vw,
             int vh, const Rect& clip, PassCost& cost, int page_texels = 0) const;
  void setFrameUniforms(int material, const view::Camera& camera);
  // Images shown this frame: the page's two sides, the blocks' tops, the travelling leaf's two,
  // then the blocks' top leaves' other sides (seen through them, show_through.h).
  static constexpr int kVisiblePages = 8;
  void pagesInView(const mesh::BookMesh& mesh, int visible[kVisiblePages], int ahead[4]) const;

  RendererOptions options_;
  std::unique_ptr<TextureCache> cache_;
  Environment env_;
  GLuint vbo_ = 0, ibo_ = 0, post_vbo_ = 0;
  GLuint scene_prog_[4] = {}, shadow_prog_ = 0, copy_prog_ = 0, eink_prog_ = 0;
  SceneUniforms su_[4]{};
  GLint shadow_vp_ = -1, shadow_packed_u_ = -1;
  GLint copy_scene_ = -1, copy_size_ = -1, eink_scene_ = -1, eink_size_ = -1, eink_dither_ = -1,
        eink_levels_ = -1;
  GLuint env_tex_ = 0, dither_tex_ = 0;
  GLuint shadow_fbo_ = 0, shadow_tex_ = 0, shadow_depth_rb_ = 0;
  GLuint off_fbo_ = 0, off_color_ = 0, off_depth_ = 0;
  bool packed_ = false, offscreen_ = false, shadow_stale_ = true;
  Eigen::Vector3f light_pos_ = Eigen::Vector3f::Zero();
  Eigen::Matrix4f light_view_proj_ = Eigen::Matrix4f::Identity();
  float shadow_bias_ = 0.002f;
  ShowThrough grip_{}, leaf_{}, block_{};  // the page in hand, the travelling leaf, a block's top
  int page_tex_w_ = 0, page_tex_h_ = 0;
  int page_texel_bytes_ = 3;  // 3: GL_RGB page textures; 1: GL_LUMINANCE (a gray book)
  float anisotropy_ = 1.0f;
  int missing_[kVisiblePages] = {};  // pages in view the last draw lacked (decode_thread)
  int missing_count_ = 0;
  float warmed_offset_ = -1.0f;
  int warm_count_ = 3;  // the page offset the shader variants were built for
  GLint depth_bits_ = 24;
  int off_depth_bytes_ = 2;
  long long uploads_seen_ = 0;          // cache uploads counted by the last draw
  long long vertex_bytes_pending_ = 0;  // uploaded since the last draw
  Eigen::AlignedBox3f book_box_, changed_reach_;
  std::vector<mesh::Vertex> shown_;   // the vertex buffer as on the GPU (damage of re-shading)
  std::vector<char> touched_;
  Eigen::Vector2f block_top_ = Eigen::Vector2f::Zero();
  static Eigen::Vector2f blockTops(const mesh::BookMesh& mesh);
};

}  // namespace folio::render
