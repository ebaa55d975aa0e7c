// The preintegrated environment: SH irradiance against a brute-force integral of the room's
// radiance, and the prefiltered cube map against the radiance it blurs.
#include <gtest/gtest.h>

#include <cmath>

#include "render/environment.h"

namespace folio::render {
namespace {

// E(n) = integral of L(w) max(0, n.w) dw, by a fine (theta, phi) midpoint rule.
Eigen::Vector3f bruteIrradiance(const Eigen::Vector3f& n) {
  constexpr int kT = 256, kP = 512;
  constexpr float kPi = 3.14159265358979f;
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  for (int i = 0; i < kT; ++i) {
    const float th = (i + 0.5f) * kPi / kT;
    for (int j = 0; j < kP; ++j) {
      const float ph = (j + 0.5f) * 2.0f * kPi / kP;
      const Eigen::Vector3f w(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
      const float c = n.dot(w);
      if (c <= 0.0f) continue;
      e += (environmentRadiance(w) * (c * std::sin(th) * (kPi / kT) * (2.0f * kPi / kP))).cast<double>();
    }
  }
  return e.cast<float>();
}

TEST(Environment, ShIrradianceMatchesTheIntegral) {
  const Environment env = makeEnvironment(0.6f);
  for (const Eigen::Vector3f& n :
       {Eigen::Vector3f(0, 1, 0), Eigen::Vector3f(0, -1, 0), Eigen::Vector3f(1, 0, 0),
        Eigen::Vector3f(-0.35f, 0.75f, 0.55f).normalized(), Eigen::Vector3f(0.3f, 0.2f, -0.9f).normalized()}) {
    const Eigen::Vector3f ref = bruteIrradiance(n), sh = shIrradiance(env, n);
    // Order-2 SH keeps ~95% of a cosine-convolved signal; the room's window lobe is smooth.
    EXPECT_LT((sh - ref).norm(), 0.08f * ref.norm()) << n.transpose() << ": sh " << sh.transpose()
                                                     << " vs " << ref.transpose();
  }
  // The room is brighter above than below (the table is dark).
  EXPECT_GT(shIrradiance(env, {0, 1, 0}).sum(), 2.0f * shIrradiance(env, {0, -1, 0}).sum());
}

TEST(Environment, PrefilteredMapBlursTheRadiance) {
  const Environment env = makeEnvironment(0.6f);
  constexpr int kF = Environment::kSpecFace;
  ASSERT_EQ(env.spec_rgba.size(), std::size_t(6 * kF * kF * 4));
  float lo = 1e9f, hi = 0.0f, raw_hi = 0.0f;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < kF; ++j)
      for (int i = 0; i < kF; ++i) {
        const Eigen::Vector3f d = cubeDirection(f, i, j, kF);
        EXPECT_NEAR(d.norm(), 1.0f, 1e-5f);
        const float v = env.spec_rgba[std::size_t(((f * kF + j) * kF + i) * 4 + 1)] / 255.0f * env.spec_scale;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
        raw_hi = std::max(raw_hi, environmentRadiance(d).y());
      }
  EXPECT_GT(hi, lo);        // not flat
  EXPECT_LT(hi, raw_hi);    // the window's peak is spread out
  // Face +Y (index 2) looks up: brighter than face -Y.
  auto face_mean = [&](int f) {
    double s = 0;
    for (int k = 0; k < kF * kF; ++k) s += env.spec_rgba[std::size_t((f * kF * kF + k) * 4 + 1)];
    return s;
  };
  EXPECT_GT(face_mean(2), face_mean(3));
}

}  // namespace
}  // namespace folio::render
