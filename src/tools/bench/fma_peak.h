#pragma once
// The machine's single-core float multiply-add peak, measured by a small kernel in the same run as
// the solver timings (so the achieved-rate ratio holds on a loaded machine): independent chains of
// vector FMAs, enough of them to hide the FMA latency on two pipes.
#include <string>

namespace folio::bench {

struct FmaPeak {
  double gflops = 0.0;  // multiply-add = 2 flops
  std::string unit;     // which instructions ("AVX2 FMA, 8 floats", "NEON fmla, 4 floats", ...)
};

// Runs the kernel for about `seconds` (best of several repeats).
FmaPeak measureFmaPeak(double seconds);

}  // namespace folio::bench
