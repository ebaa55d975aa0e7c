#pragma once
// GLSL ES 1.00 sources of the renderer (shaders.cpp says what each computes).
namespace folio::render::shaders {

// Attributes of every mesh program, bound to locations 0, 1, 2 (nullptr-terminated).
extern const char* const kMeshAttributes[];

extern const char* const kSceneVertex;    // world -> clip, light clip, normal, uv
// Eq. 15-17 + environment + shadow + sRGB out. Without its #version line: the renderer puts
// "#version 100" and "#define MATERIAL k" in front, k one of:
enum SceneMaterial { kMaterialTranslucentPage = 0, kMaterialPage = 1, kMaterialStripes = 2, kMaterialPlain = 3 };
inline constexpr int kSceneMaterials = 4;
// Page images a fragment of each material reads (kSceneFragment, MATERIAL <= 1: this side's
// albedo and the other side's print for show-through), and the texels one read filters: the page
// textures are trilinear (texture_cache.cpp: GL_LINEAR_MIPMAP_LINEAR, 2x2 on two mip levels).
inline constexpr int kPageImageFetches[kSceneMaterials] = {2, 2, 0, 0};
inline constexpr int kTrilinearTexels = 8;
extern const char* const kSceneFragment;
extern const char* const kShadowVertex;
extern const char* const kShadowFragment;  // FOLIO_PACKED_DEPTH: RGBA-packed depth, else nothing

extern const char* const kPostAttributes[];
extern const char* const kPostVertex;     // one full-screen triangle
extern const char* const kCopyFragment;   // offscreen scene -> display, unchanged
// The e-ink last pass: the display branch's dither snippet is pasted between the two halves.
extern const char* const kEinkFragmentHead;
extern const char* const kEinkFragmentMain;

}  // namespace folio::render::shaders
