#pragma once
// The preintegrated environment light, generated at start-up (a few ms, no files): a procedural
// reading room (bright ceiling with a soft window lobe, darker walls, a warm table below) that is
//  - projected onto 9 spherical harmonics and convolved with the cosine lobe, so the shader gets
//    diffuse irradiance E(n) as a quadratic polynomial in n (Ramamoorthi & Hanrahan 2001), and
//  - prefiltered with a Phong lobe matching the paper's GGX roughness into a small lat-long map
//    cube map (6 x 16x16 RGBA8, linear radiance / scale) for the specular term.
// All values are linear RGB radiance (W/sr/m^2 in arbitrary units, white paper at rest ~0.8).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace folio::render {

struct Environment {
  // E(n) = sum_i sh[i] * Y_i(n), Y_i the real SH basis of bands 0..2 in the order
  // 1, y, z, x, xy, yz, 3z^2-1, xz, x^2-y^2 (with their normalisation constants folded in).
  std::array<Eigen::Vector3f, 9> irradiance_sh{};
  // Prefiltered radiance as a cube map: 6 faces (GL order +X, -X, +Y, -Y, +Z, -Z) of
  // kSpecFace^2 RGBA8 texels each, bytes = radiance / spec_scale.
  static constexpr int kSpecFace = 16;
  std::vector<std::uint8_t> spec_rgba;
  float spec_scale = 1.0f;
  float roughness = 0.6f;
};

// The room's radiance arriving from direction dir (unit, world frame: Y up, reader at +Z).
Eigen::Vector3f environmentRadiance(const Eigen::Vector3f& dir);

// Builds the SH irradiance and the prefiltered map for a GGX roughness in (0, 1].
Environment makeEnvironment(float roughness);

// Direction of texel (i, j) of cube face f (GL conventions, texel centres), unit length.
Eigen::Vector3f cubeDirection(int face, int i, int j, int size);

// CPU evaluation of the SH irradiance (what the shader computes), for tests and the bench.
Eigen::Vector3f shIrradiance(const Environment& env, const Eigen::Vector3f& n);

}  // namespace folio::render
