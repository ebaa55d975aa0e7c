#include "render/environment.h"

#include <algorithm>
#include <cmath>

namespace folio::render {
namespace {

constexpr float kPi = 3.14159265358979f;

// Real SH basis, bands 0..2 (same order as Environment::irradiance_sh).
std::array<float, 9> shBasis(const Eigen::Vector3f& d) {
  const float x = d.x(), y = d.y(), z = d.z();
  return {0.282095f,          0.488603f * y,          0.488603f * z,
          0.488603f * x,      1.092548f * x * y,      1.092548f * y * z,
          0.315392f * (3.0f * z * z - 1.0f), 1.092548f * x * z, 0.546274f * (x * x - y * y)};
}

Eigen::Vector3f direction(float u, float v) {  // lat-long cell centre -> unit direction
  const float phi = (u - 0.5f) * 2.0f * kPi, theta = v * kPi;
  return {std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
}

}  // namespace

Eigen::Vector3f environmentRadiance(const Eigen::Vector3f& dir) {
  const float up = dir.y();
  // Ceiling and walls: cool white, brighter towards the zenith; table: warm and dim.
  const Eigen::Vector3f ceiling(0.36f, 0.38f, 0.41f), wall(0.20f, 0.20f, 0.19f),
      table(0.11f, 0.08f, 0.06f);
  Eigen::Vector3f c = up >= 0.0f ? Eigen::Vector3f(wall + (ceiling - wall) * std::sqrt(up))
                                 : Eigen::Vector3f(wall + (table - wall) * std::min(1.0f, -4.0f * up));
  // A window behind the reader's left shoulder, high up: a soft bright lobe.
  const Eigen::Vector3f window = Eigen::Vector3f(-0.35f, 0.75f, 0.55f).normalized();
  c += Eigen::Vector3f(1.0f, 0.97f, 0.9f) * std::exp(6.0f * (dir.dot(window) - 1.0f));
  return c;
}

Environment makeEnvironment(float roughness) {
  Environment env;
  env.roughness = std::clamp(roughness, 0.05f, 1.0f);
  // Radiance sampled on a lat-long grid with solid-angle weights.
  constexpr int kW = 64, kH = 32;
  std::vector<Eigen::Vector3f> dirs(kW * kH), radiance(kW * kH);
  std::vector<float> weight(kW * kH);
  for (int j = 0; j < kH; ++j)
    for (int i = 0; i < kW; ++i) {
      const float v = (float(j) + 0.5f) / kH, u = (float(i) + 0.5f) / kW;
      const int k = j * kW + i;
      dirs[k] = direction(u, v);
      radiance[k] = environmentRadiance(dirs[k]);
      weight[k] = std::sin(v * kPi) * (kPi / kH) * (2.0f * kPi / kW);
    }
  // SH projection, then the cosine-lobe convolution per band: pi, 2pi/3, pi/4.
  std::array<Eigen::Vector3f, 9> l{};
  for (auto& c : l) c.setZero();
  for (int k = 0; k < kW * kH; ++k) {
    const auto y = shBasis(dirs[k]);
    for (int i = 0; i < 9; ++i) l[i] += radiance[k] * (y[i] * weight[k]);
  }
  const float band[9] = {kPi,        2 * kPi / 3, 2 * kPi / 3, 2 * kPi / 3, kPi / 4,
                         kPi / 4,    kPi / 4,     kPi / 4,     kPi / 4};
  for (int i = 0; i < 9; ++i) env.irradiance_sh[i] = l[i] * band[i];

  // Specular prefilter: Phong exponent equivalent to GGX alpha = roughness^2.
  const float a = env.roughness * env.roughness;
  const float exponent = std::max(1.0f, 2.0f / (a * a) - 2.0f);
  constexpr int kF = Environment::kSpecFace;
  std::vector<Eigen::Vector3f> filtered(6 * kF * kF);
  float peak = 1e-6f;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < kF; ++j)
      for (int i = 0; i < kF; ++i) {
        const Eigen::Vector3f r = cubeDirection(f, i, j, kF);
        Eigen::Vector3f sum = Eigen::Vector3f::Zero();
        float wsum = 0.0f;
        for (int k = 0; k < kW * kH; ++k) {
          const float c = r.dot(dirs[k]);
          if (c <= 0.0f) continue;
          const float w = std::pow(c, exponent) * weight[k];
          sum += radiance[k] * w;
          wsum += w;
        }
        const Eigen::Vector3f v = wsum > 0.0f ? Eigen::Vector3f(sum / wsum) : Eigen::Vector3f::Zero();
        filtered[std::size_t((f * kF + j) * kF + i)] = v;
        peak = std::max(peak, v.maxCoeff());
      }
  env.spec_scale = peak;
  env.spec_rgba.resize(filtered.size() * 4);
  for (std::size_t k = 0; k < filtered.size(); ++k) {
    for (int c = 0; c < 3; ++c)
      env.spec_rgba[k * 4 + c] =
          std::uint8_t(std::clamp(filtered[k][c] / peak, 0.0f, 1.0f) * 255.0f + 0.5f);
    env.spec_rgba[k * 4 + 3] = 255;
  }
  return env;
}

Eigen::Vector3f cubeDirection(int face, int i, int j, int size) {
  // Texel centre in [-1, 1]^2 of the face; the GL cube map face table (s, t, major axis).
  const float s = 2.0f * (float(i) + 0.5f) / float(size) - 1.0f;
  const float t = 2.0f * (float(j) + 0.5f) / float(size) - 1.0f;
  Eigen::Vector3f d;
  switch (face) {
    case 0: d = {1.0f, -t, -s}; break;
    case 1: d = {-1.0f, -t, s}; break;
    case 2: d = {s, 1.0f, t}; break;
    case 3: d = {s, -1.0f, -t}; break;
    case 4: d = {s, -t, 1.0f}; break;
    default: d = {-s, -t, -1.0f}; break;
  }
  return d.normalized();
}

Eigen::Vector3f shIrradiance(const Environment& env, const Eigen::Vector3f& n) {
  const auto y = shBasis(n);
  Eigen::Vector3f e = Eigen::Vector3f::Zero();
  for (int i = 0; i < 9; ++i) e += env.irradiance_sh[i] * y[i];
  return e.cwiseMax(0.0f);
}

}  // namespace folio::render
