#include "tools/bench/fma_peak.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#if defined(__x86_64__)
#include <immintrin.h>
#elif defined(__aarch64__)
#include <arm_neon.h>
#endif

namespace folio::bench {

namespace {

constexpr int kChains = 12;  // > latency (4-5 cycles) x pipes (2): keeps both FMA pipes busy
volatile float g_sink = 0.0f;

#if defined(__x86_64__)
// x86-only on purpose: it measures the host's peak for the report; the device build takes the
// NEON or scalar branch below.
__attribute__((target("avx2,fma"))) double kernelAvx2(long iterations) {
  __m256 acc[kChains];
  for (int c = 0; c < kChains; ++c) acc[c] = _mm256_set1_ps(1.0f + 1e-3f * float(c));
  const __m256 a = _mm256_set1_ps(0.999999f), b = _mm256_set1_ps(1e-7f);
  for (long i = 0; i < iterations; ++i)
    for (int c = 0; c < kChains; ++c) acc[c] = _mm256_fmadd_ps(acc[c], a, b);
  __m256 s = acc[0];
  for (int c = 1; c < kChains; ++c) s = _mm256_add_ps(s, acc[c]);
  float out[8];
  _mm256_storeu_ps(out, s);
  g_sink = out[0];
  return double(iterations) * kChains * 8 * 2;
}
#endif

#if defined(__aarch64__)
double kernelNeon(long iterations) {
  float32x4_t acc[kChains];
  for (int c = 0; c < kChains; ++c) acc[c] = vdupq_n_f32(1.0f + 1e-3f * float(c));
  const float32x4_t a = vdupq_n_f32(0.999999f), b = vdupq_n_f32(1e-7f);
  for (long i = 0; i < iterations; ++i)
    for (int c = 0; c < kChains; ++c) acc[c] = vfmaq_f32(b, acc[c], a);
  float32x4_t s = acc[0];
  for (int c = 1; c < kChains; ++c) s = vaddq_f32(s, acc[c]);
  g_sink = vgetq_lane_f32(s, 0);
  return double(iterations) * kChains * 4 * 2;
}
#endif

double kernelScalar(long iterations) {
  float acc[kChains];
  for (int c = 0; c < kChains; ++c) acc[c] = 1.0f + 1e-3f * float(c);
  for (long i = 0; i < iterations; ++i)
    for (int c = 0; c < kChains; ++c) acc[c] = std::fma(acc[c], 0.999999f, 1e-7f);
  float s = 0;
  for (float v : acc) s += v;
  g_sink = s;
  return double(iterations) * kChains * 2;
}

}  // namespace

FmaPeak measureFmaPeak(double seconds) {
  FmaPeak peak;
  double (*kernel)(long) = kernelScalar;
  peak.unit = "scalar fmaf";
#if defined(__x86_64__)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
    kernel = kernelAvx2;
    peak.unit = "AVX2 FMA (vfmadd, 8 floats)";
  }
#elif defined(__aarch64__)
  kernel = kernelNeon;
  peak.unit = "NEON fmla (4 floats)";
#endif
  using Clock = std::chrono::steady_clock;
  long iterations = 1 << 16;
  const auto start = Clock::now();
  while (std::chrono::duration<double>(Clock::now() - start).count() < seconds) {
    const auto t0 = Clock::now();
    const double flops = kernel(iterations);
    const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
    if (dt < 2e-3) {
      iterations *= 2;
      continue;
    }
    peak.gflops = std::max(peak.gflops, flops / dt * 1e-9);
  }
  return peak;
}

}  // namespace folio::bench
