#pragma once
// The configurations folio-bench compares: grid, precision, Newton iterations, constraint Hessian,
// time step, solver and cover, each a variation of the default, plus the reference trajectory.
#include <string>
#include <vector>

#include "book/book_file.h"
#include "tools/bench/kkt_solvers.h"

namespace folio::bench {

constexpr double kFrame = 1.0 / 60.0;  // the display frame: inputs and samples are on this clock

// "Converged": up to 30 Newton iterations; the simulation stops earlier once a Newton step moves
// no node by more than 0.1 um (on the benchmark it mostly does not, see the report).
constexpr int kConverged = 30;
// The step-error probe: the same step redone in double with this many iterations.
constexpr int kProbeIterations = 10;
// The reference trajectory and the 22x16 configurations cover the first frames only (a 22x16
// double step costs ~50 x the default's).
constexpr int kReferenceFrames = 300;

struct Config {
  std::string name;
  int qx = 11, qy = 8;
  book::Precision precision = book::Precision::Float;
  int newton = 1;            // kConverged = "converged" (stops when a Newton step moves < 0.1 um)
  bool constraint_hessian = false;
  double dt = kFrame;
  SolverKind solver = SolverKind::Skyline;
  bool hard_cover = false;
  bool is_default = false;
  bool reference = false;    // the reference trajectory; not a point of the plot
  int max_frames = 0;        // > 0: only the first max_frames display frames (costly runs)
};

std::string newtonName(int n);  // "conv" for kConverged
std::string describe(const Config& c);  // "11x8 float N1 1/60", the configuration's name

// The default first, the reference last. tiny: a few small ones (the test suite's run).
std::vector<Config> configurations(bool tiny);

// The scene of `text` (read from `source`) with the configuration's settings.
book::SceneSpec sceneFor(const std::string& text, const std::string& source, const Config& c);

}  // namespace folio::bench
