// The renderer's shaders. Lighting is linear; page images are sRGB (decoded with pow 2.2 after
// filtering) and the output is sRGB-encoded in the fragment shader (GLES2 has no sRGB
// framebuffers). The BTDF is the seed's Eq. 15-17:
//   f   = k_d f_Lambert + k_s f_CookTorrance + k_t f_Lambert,back
//   k_t = (1 - F_Schlick,back) e^{-alpha t}       (light from the other side that gets through)
//   k_d = (1 - F_Schlick) (1 - e^{-alpha t})       (what is not transmitted is diffusely reflected)
//   k_s = F_Schlick
// with e^{-alpha t} from the paper's opacity (render/show_through.h: 1 - O a leaf, to the power
// of the leaves held): u_transmit = e^{-alpha t}, u_diffuse = 1 - e^{-alpha t}.
// A block's top leaf has the leaves below behind it, the pad of the opacity measurement: what it
// lets through crosses its verso's print (a_v, the other image, mirrored) and comes back, so its
// diffuse weight is u_diffuse + u_transmit a_v (1 on white, the opacity under black print). The
// page in the hand blends into that weight over the 2 cm above a block, so a page put down
// looks as it did in the hand. Nothing of the leaf below is sampled. Other parts: u_diffuse = 1.
#include "render/shaders.h"

namespace folio::render::shaders {

const char* const kMeshAttributes[] = {"a_pos", "a_normal", "a_uv", nullptr};
const char* const kPostAttributes[] = {"a_corner", nullptr};

const char* const kSceneVertex = R"(#version 100
attribute vec3 a_pos;
attribute vec3 a_normal;
attribute vec2 a_uv;
uniform mat4 u_view_proj;
uniform mat4 u_light_view_proj;
uniform vec3 u_sh[9];           // environment irradiance E(n), cosine-convolved SH
uniform float u_flip_u;         // 1 through a mirrored camera (right-to-left books): the picture
                                // is mirrored, so the images' u is too, and print reads normally
varying vec3 v_world;
varying vec3 v_normal;
varying highp vec2 v_uv;
varying vec4 v_light_clip;
varying vec3 v_irr_pos;         // E(+normal) and E(-normal): the SH irradiance is smooth, so
varying vec3 v_irr_neg;         // per vertex is enough (and saves 2 x 9 terms per fragment)
void main() {
  vec3 n = normalize(a_normal);
  // Even and odd SH bands: E(+n) = even + odd, E(-n) = even - odd.
  vec3 even = u_sh[0] * 0.282095
            + u_sh[4] * (1.092548 * n.x * n.y) + u_sh[5] * (1.092548 * n.y * n.z)
            + u_sh[6] * (0.315392 * (3.0 * n.z * n.z - 1.0)) + u_sh[7] * (1.092548 * n.x * n.z)
            + u_sh[8] * (0.546274 * (n.x * n.x - n.y * n.y));
  vec3 odd = u_sh[1] * (0.488603 * n.y) + u_sh[2] * (0.488603 * n.z) + u_sh[3] * (0.488603 * n.x);
  v_irr_pos = max(even + odd, vec3(0.0));
  v_irr_neg = max(even - odd, vec3(0.0));
  v_world = a_pos;
  v_normal = a_normal;
  v_uv = vec2(a_uv.x + u_flip_u * (1.0 - 2.0 * a_uv.x), a_uv.y);
  v_light_clip = u_light_view_proj * vec4(a_pos, 1.0);
  gl_Position = u_view_proj * vec4(a_pos, 1.0);
}
)";

// Compiled four times with MATERIAL defined (shaders.h: kMaterial*), so no program branches on
// the material per fragment (llvmpipe runs both sides of a branch) and only pages (the page in
// hand, a block's top leaf) sample two images.
const char* const kSceneFragment = R"(
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
#else
precision mediump float;
#endif
varying vec3 v_world;
varying vec3 v_normal;
varying highp vec2 v_uv;
varying vec4 v_light_clip;
varying vec3 v_irr_pos;
varying vec3 v_irr_neg;

uniform sampler2D u_albedo;     // this side's page image (sRGB)
uniform sampler2D u_other;      // the other side of the same leaf (seen through it, mirrored)
uniform sampler2D u_shadow;     // depth texture, or RGBA-packed depth
uniform samplerCube u_env_spec; // prefiltered environment, radiance / u_env_scale
uniform vec3 u_tint;            // linear albedo of the paper or board
uniform float u_transmit;       // e^{-alpha t} on pages, 0 on opaque parts (show_through.h)
uniform float u_diffuse;        // 1 - e^{-alpha t} on pages: the diffuse reflection after (1 - F)
uniform vec3 u_eye;
uniform vec3 u_light_pos;
uniform vec3 u_light_intensity; // radiant intensity: irradiance at distance d is I / d^2
uniform float u_env_scale;
uniform float u_roughness;
uniform float u_f0;
uniform float u_shadow_on;
uniform float u_shadow_packed;
uniform float u_shadow_texel;
uniform float u_shadow_bias;
uniform float u_exposure;
uniform vec2 u_block_top;       // height of the left (x < 0) and right block's top leaf

const float PI = 3.14159265;

// sRGB <-> linear without pow (llvmpipe evaluates pow as exp2(log2), per channel): a cubic
// fit of the decoding curve and a three-square-root fit of the encoding (with the linear toe),
// both within 0.5/255 of the exact sRGB transfer functions over [0, 1].
vec3 toLinear(vec3 c) { return c * (c * (c * 0.305306011 + 0.682171111) + 0.012522878); }
vec3 toSrgb(vec3 c) {
  vec3 s1 = sqrt(c), s2 = sqrt(s1), s3 = sqrt(s2);
  vec3 fit = max(0.585122381 * s1 + 0.783140355 * s2 - 0.368262736 * s3, 0.0);
  return max(fit, c * 12.92 * step(c, vec3(0.0031308)));  // the linear toe near black
}

vec3 envSpecular(vec3 r) { return textureCube(u_env_spec, r).rgb * u_env_scale; }

float pow5(float x) { float x2 = x * x; return x2 * x2 * x; }
float fresnel(float c) { return u_f0 + (1.0 - u_f0) * pow5(1.0 - clamp(c, 0.0, 1.0)); }

float ggx(float nh, float a) {
  float a2 = a * a;
  float d = nh * nh * (a2 - 1.0) + 1.0;
  return a2 / (PI * d * d);
}

float smith(float nl, float nv, float r) {
  float k = (r + 1.0) * (r + 1.0) / 8.0;
  return (nl / (nl * (1.0 - k) + k)) * (nv / (nv * (1.0 - k) + k));
}

float unpackDepth(vec4 e) { return dot(e, vec4(1.0, 1.0 / 255.0, 1.0 / 65025.0, 1.0 / 16581375.0)); }

float shadowDepth(vec2 uv) {
  vec4 s = texture2D(u_shadow, uv);
  return u_shadow_packed > 0.5 ? unpackDepth(s) : s.r;
}

// Fraction of the point light reaching this point (2x2 taps); both sides of a thin page count
// as lit when the page itself is the first thing the light meets (bias > page thickness).
float lightVisible() {
  if (u_shadow_on < 0.5) return 1.0;
  vec3 p = v_light_clip.xyz / v_light_clip.w * 0.5 + 0.5;
  if (v_light_clip.w <= 0.0 || p.x < 0.0 || p.x > 1.0 || p.y < 0.0 || p.y > 1.0) return 1.0;
  float z = p.z - u_shadow_bias;
  float h = 0.5 * u_shadow_texel;
  float lit = step(z, shadowDepth(p.xy + vec2(-h, -h))) + step(z, shadowDepth(p.xy + vec2(h, -h)))
            + step(z, shadowDepth(p.xy + vec2(-h, h))) + step(z, shadowDepth(p.xy + vec2(h, h)));
  return lit * 0.25;
}

void main() {
  vec3 v = normalize(u_eye - v_world);
  vec3 n = normalize(v_normal);
  vec3 irr_n = v_irr_pos, irr_back = v_irr_neg;
  if (dot(n, v) < 0.0) {         // a side seen from behind (thin rims, grazing views)
    n = -n;
    irr_n = v_irr_neg;
    irr_back = v_irr_pos;
  }
  vec3 albedo = u_tint;
#if MATERIAL <= 1
  albedo *= toLinear(texture2D(u_albedo, v_uv).rgb);
  // The other side's print at the same point of the leaf: mirrored across the page (see the
  // mesh's uv convention: u runs binding -> fore-edge on one side, the reverse on the other).
  vec3 other = toLinear(texture2D(u_other, vec2(1.0 - v_uv.x, v_uv.y)).rgb);
#endif
#if MATERIAL == 0
  // Close to a block the other side faces the block's top leaf, not the room: then the page is
  // a block's top leaf (weight u_diffuse + u_transmit a_v), blended over the first 2 cm above it.
  float top = v_world.x < 0.0 ? u_block_top.x : u_block_top.y;
  float open_back = smoothstep(0.002, 0.02, v_world.y - top);
  vec3 weight = vec3(u_diffuse) + u_transmit * (1.0 - open_back) * other;
#elif MATERIAL == 1
  vec3 weight = vec3(u_diffuse) + u_transmit * other;
#else
  vec3 weight = vec3(u_diffuse);
#endif
#if MATERIAL == 2
  float f = fract(v_uv.y);
  albedo *= 0.93 + 0.07 * smoothstep(0.0, 0.35, f) * smoothstep(1.0, 0.65, f);
#endif

  vec3 lvec = u_light_pos - v_world;
  float dist2 = dot(lvec, lvec);
  vec3 l = lvec * inversesqrt(dist2);
  vec3 e_light = u_light_intensity / dist2 * lightVisible();
  vec3 h = normalize(l + v);
  float nl = dot(n, l);
  float nv = max(dot(n, v), 1e-3);
  float a = u_roughness * u_roughness;

  // Front: Lambert + Cook-Torrance (Eq. 15), k_d as Eq. 17, k_s = F.
  float f_front = fresnel(dot(h, v));
  vec3 color = vec3(0.0);
  if (nl > 0.0) {
    float spec = ggx(max(dot(n, h), 0.0), a) * smith(nl, nv, u_roughness) / (4.0 * nl * nv);
    color += ((1.0 - f_front) * weight * albedo / PI + vec3(f_front * spec)) * e_light * nl;
  }
#if MATERIAL == 0
  // Back (Eq. 16): light on the other side, through its print and this side's, where the room
  // is behind the page.
  {
    float nl_back = max(-nl, 0.0);
    float kt = (1.0 - fresnel(nl_back)) * u_transmit * open_back;
    color += kt * albedo * other / PI * e_light * nl_back;
    color += u_transmit * open_back * (1.0 - u_f0) * albedo * other / PI * irr_back;
  }
#endif
  // Environment: diffuse from the SH irradiance, specular from the prefiltered map.
  float f_env = u_f0 + (max(1.0 - u_roughness, u_f0) - u_f0) * pow5(1.0 - nv);
  color += (1.0 - f_env) * weight * albedo / PI * irr_n;
  color += f_env * envSpecular(reflect(-v, n));

  gl_FragColor = vec4(toSrgb(clamp(color * u_exposure, 0.0, 1.0)), 1.0);
}
)";

const char* const kShadowVertex = R"(#version 100
attribute vec3 a_pos;
uniform mat4 u_light_view_proj;
void main() { gl_Position = u_light_view_proj * vec4(a_pos, 1.0); }
)";

const char* const kShadowFragment = R"(#version 100
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
#else
precision mediump float;
#endif
uniform float u_packed;
vec4 packDepth(float d) {
  vec4 e = fract(d * vec4(1.0, 255.0, 65025.0, 16581375.0));
  return e - e.yzww * vec4(1.0 / 255.0, 1.0 / 255.0, 1.0 / 255.0, 0.0);
}
void main() { gl_FragColor = u_packed > 0.5 ? packDepth(gl_FragCoord.z) : vec4(1.0); }
)";

const char* const kPostVertex = R"(#version 100
attribute vec2 a_corner;
void main() { gl_Position = vec4(a_corner, 0.0, 1.0); }
)";

const char* const kCopyFragment = R"(#version 100
precision mediump float;
uniform sampler2D u_scene;
uniform vec2 u_size;
void main() { gl_FragColor = vec4(texture2D(u_scene, gl_FragCoord.xy / u_size).rgb, 1.0); }
)";

const char* const kEinkFragmentHead = R"(#version 100
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
#else
precision mediump float;
#endif
uniform sampler2D u_scene;
uniform vec2 u_size;
)";

const char* const kEinkFragmentMain = R"(
void main() {
  vec3 srgb = texture2D(u_scene, gl_FragCoord.xy / u_size).rgb;
  float g = folio_dither(folio_luma(srgb), vec2(gl_FragCoord.x, u_size.y - gl_FragCoord.y));
  gl_FragColor = vec4(g, g, g, 1.0);
}
)";

}  // namespace folio::render::shaders
