#pragma once
// One configuration's replay of the benchmark sequence, advanced display frame by display frame so
// that all configurations run interleaved in one process (ratios hold on a noisy machine), with
// what the report needs of it: step timings, allocations, errors against the converged step and the
// reference trajectory, physical residuals.
#include <Eigen/Core>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "input/gesture_driver.h"
#include "input/touch_event.h"
#include "reader/turn_lifecycle.h"
#include "sim/simulation_probe.h"
#include "tools/bench/configurations.h"

namespace folio::bench {

// The inputs every run shares.
struct Bench {
  std::string scene_text, scene_source;
  std::vector<input::TouchEvent> events;
  int frames = 750;
  int step_error_every = 10;
  float aspect = 1872.0f / 1404.0f;
};

constexpr int kSampleU = 6, kSampleV = 5;  // fixed (u, v) points of the page surface
constexpr int kSamples = kSampleU * kSampleV;

struct FrameSample {
  bool valid = false;        // the configuration has a state at this display frame
  bool page = false;
  int left = 0;
  std::array<Eigen::Vector3d, kSamples> p{};
};

struct Run {
  Config c;
  std::unique_ptr<sim::SimulationProbe> sim, probe;
  std::unique_ptr<input::GestureDriver> driver;
  reader::TurnLifecycle turns;
  std::unique_ptr<sim::KktSolver> outside;
  std::size_t next_event = 0;
  long steps = 0;
  // Per solved step (ms).
  std::vector<double> step_ms, assembly, factor, solve, line_search, collisions;
  std::vector<double> rest_ms;          // step() calls at rest
  std::vector<double> nopage_ms;        // solved steps without an active page
  std::vector<double> kkt_res;
  std::vector<double> step_err_mm;      // RMS over page nodes vs the converged step
  std::vector<FrameSample> samples;
  double stretch_max_sum = 0, stretch_rms_sum = 0, dog_max = 0, pen_max = 0, cres_max = 0;
  long page_frames = 0, nonfinite = 0, corrections = 0;
  long alloc_steps = 0, allocations = 0;  // allocations inside driver.apply + step, solved steps
  double traj_rms_mm = std::nan(""), traj_max_mm = std::nan("");
  long traj_frames = 0, traj_mismatch = 0;
  std::vector<double> state;
  int left_before = 0;
};

// Builds r's simulation (and its double-precision step-error probe) for r.c.
void setUp(Run& r, const Bench& b);
// Advances r to the end of display frame f; samples there when a step ends on it.
void advance(Run& r, const Bench& b, int f);
// Every run to the end of the sequence, one display frame of each in turn (who goes first
// rotates), with a progress line on stderr every 75 frames (seconds since `start`).
void runInterleaved(std::vector<Run>& runs, const Bench& b, std::chrono::steady_clock::time_point start);
// r's trajectory error against the reference run (traj_* of r).
void compareWithReference(Run& r, const Run& ref);

}  // namespace folio::bench
