#pragma once
// The simulation as the rest of folio sees it: one interface over every built-in grid size and
// precision (the implementations are compile-time sized templates, see book_sim.h).
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "book/book_spec.h"
#include "sim/params.h"
#include "solver/kkt_pattern.h"

namespace folio::sim {

enum class Side { Left, Right };

// What one call of step() did.
struct StepInfo {
  bool solved = false;        // false: nothing was moving, the step returned at once
  bool at_rest = false;       // the scene is at rest after this step
  bool merged = false;        // set by the turn lifecycle (src/reader) when it merged the page
  // The active page after this step, for the turn lifecycle (src/reader/turn_lifecycle.h), which
  // decides when a released page has come to rest and merges it (mergeActivePage).
  double dt = 0.0;            // the time step as the simulation's scalar type holds it (s)
  double page_speed = 0.0;    // fastest page node (m/s); 0 without an active page
  bool fore_edge_lying = false;  // every fore-edge node lies on a block or the table
  int newton_iterations = 0;
  int line_search_halvings = 0;
  int inertia_corrections = 0;
  double kkt_residual = 0.0;  // relative residual of the last linear solve
  double constraint_residual = 0.0;  // max |C| after the step (DOG rows in their own units)
  bool finite = true;         // every node coordinate finite after the step
  double max_speed = 0.0;     // fastest node after the step (m/s)
  // Wall time of the parts (seconds), filled by the step itself.
  double t_assembly = 0.0, t_factor = 0.0, t_solve = 0.0, t_line_search = 0.0,
         t_collisions = 0.0;
};

// Geometric quality of the current frame (active page only).
struct FrameMetrics {
  bool has_page = false;
  double stretch_max = 0.0;    // max |l/l0 - 1| over page edges
  double stretch_rms = 0.0;    // RMS of l/l0 - 1 over page edges
  double dog_residual = 0.0;   // max angle difference at a vertex (rad)
  double penetration = 0.0;    // deepest page node inside a block or the table (m)
};

struct Grab {
  int node = -1;               // page node index i * (grid_y + 1) + j; -1 = none
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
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

class Simulation {
 public:
  virtual ~Simulation() = default;

  // Advances one time step dt. Allocates nothing.
  virtual StepInfo step() = 0;

  virtual const SimParams& params() const = 0;
  virtual int gridX() const = 0;
  virtual int gridY() const = 0;

  // Book scenes. beginActivePage makes an active page of the top `leaves` leaves of a block;
  // false when that block is empty or a page is already active.
  virtual bool hasActivePage() const = 0;
  virtual bool beginActivePage(Side side, int leaves = 1) = 0;
  virtual int activeLeaves() const = 0;
  // The block the active page was taken from.
  virtual Side activeSource() const = 0;
  // Changes how many leaves the active page stands for (the grip): leaves move between it and
  // the block it came from. false (nothing changes) without an active page, for n < 1, or when
  // that block has too few leaves.
  virtual bool setActiveLeaves(int leaves) = 0;
  // Merges the active page into the block on whose side its fore-edge lies (the turn is done);
  // returns that side. Grabs end. Without an active page it does nothing and returns Left.
  virtual Side mergeActivePage() = 0;
  virtual int leftLeaves() const = 0;
  virtual int rightLeaves() const = 0;
  static constexpr int kMaxGrabs = 2;
  virtual void setGrab(int slot, int node, const Eigen::Vector3d& target) = 0;
  virtual void releaseGrab(int slot) = 0;
  // Ends a grab without the hand's velocity (the touch was cancelled: unplug, revoke, resync):
  // the page stops and then falls where gravity takes it, never flicked by accident.
  virtual void cancelGrab(int slot) = 0;
  virtual bool grabbed() const = 0;

  // Node read-out in metres. Page node (i, j): i across from the binding or clamp, j along it.
  virtual Eigen::Vector3d pageNode(int i, int j) const = 0;
  virtual int midlineCount() const = 0;
  virtual Eigen::Vector3d midlineNode(int k) const = 0;
  virtual int coverCount() const = 0;
  virtual Eigen::Vector3d coverNode(int k) const = 0;
  virtual double blockThickness(Side side) const = 0;  // m
  virtual double tableHeight() const = 0;  // height of the blocks' bottom (m)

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

// Builds the simulation for a validated scene. Throws folio::InputError naming spec.source when
// the grid is not one of the built-in sizes.
std::unique_ptr<Simulation> createSimulation(const book::SceneSpec& spec);
std::unique_ptr<Simulation> createSimulation(const SimParams& params);

}  // namespace folio::sim
