#pragma once
// The simulation as reports and tests see it: the runtime interface (simulation.h) and what the
// device never needs (quality metrics, solver facts, an outside solver, the state as numbers).
#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <vector>

#include "sim/simulation.h"
#include "solver/kkt_pattern.h"

namespace folio::sim {

// Geometric quality of the current frame (active page only).
struct FrameMetrics {
  bool has_page = false;
  double stretch_max = 0.0;    // max |l/l0 - 1| over page edges
  double stretch_rms = 0.0;    // RMS of l/l0 - 1 over page edges
  double dog_residual = 0.0;   // max angle difference at a vertex (rad)
  double penetration = 0.0;    // deepest page node inside a block or the table (m)
};

// An outside linear solver, for reports that compare solvers on the simulation's own systems
// (it may allocate: never the device path). Each Newton iteration hands it the assembled KKT
// matrix A (lower triangle, original indices, explicit zeros of the pattern included) and the rhs.
class KktSolver {
 public:
  virtual ~KktSolver() = default;
  // system: 0 = the blocks alone, 1 = with the active page (each keeps its pattern for the life
  // of the simulation, so a solver may analyze it once). Solves A x = b in place in `rhs`; returns
  // false when it could not. t_factor / t_solve: its own wall times (s); residual: relative.
  virtual bool solve(int system, int n, int num_primal, const std::vector<solver::KktEntry>& lower,
                     std::vector<double>& rhs, double& t_factor, double& t_solve,
                     double& residual) = 0;
};

class SimulationProbe : public Simulation {
 public:
  // The midline polyline (the blocks' bottoms), binding nodes at midlineCount() / 2 - 1 and / 2.
  virtual int midlineCount() const = 0;
  virtual Eigen::Vector3d midlineNode(int k) const = 0;

  virtual FrameMetrics metrics() const = 0;

  // Solver facts (for reports): size of the KKT system with the active page, its bandwidth.
  virtual int kktSize() const = 0;
  virtual int kktBandwidth() const = 0;
  virtual double factorFlops() const = 0;
  // Bytes of simulation state held by this object (nodes, systems, factor storage).
  virtual std::size_t stateBytes() const = 0;
  // Runs the step with more Newton iterations and a tolerance (for references and reports).
  virtual void setNewtonIterations(int iterations) = 0;
  // nullptr (the default): the built-in skyline LDL^T. Otherwise every Newton system goes to
  // `solver` (not owned; must outlive its use).
  virtual void setKktSolver(KktSolver* solver) = 0;

  // The dynamic state (nodes, velocities, multipliers, block sizes, grabs, rest and merge
  // counters) as numbers, so a step can be restarted from it on another simulation of the same
  // scene and grid, of any precision or Newton setting. Reports use it to compare one step with a
  // converged one. loadState throws std::invalid_argument on a state of another layout.
  virtual void saveState(std::vector<double>& out) const = 0;
  virtual void loadState(const std::vector<double>& in) = 0;
};

// As createSimulation (simulation.h), with the probes.
std::unique_ptr<SimulationProbe> createSimulationProbe(const book::SceneSpec& spec);
std::unique_ptr<SimulationProbe> createSimulationProbe(const SimParams& params);

}  // namespace folio::sim
