#pragma once
// The simulation as the reader and the mesh see it: one interface over every built-in grid size
// and precision (the implementations are compile-time sized templates, see book_sim.h). Reports
// and tests reach further through sim/simulation_probe.h.
#include <Eigen/Core>
#include <array>
#include <memory>

#include "book/book_spec.h"
#include "sim/params.h"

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
  int newton_iterations = 0;  // including the corrections
  int corrections = 0;        // iterations past SimParams::newton_iterations (DOG rows far off)
  int line_search_halvings = 0;
  int inertia_corrections = 0;
  double kkt_residual = 0.0;  // relative residual of the last linear solve
  double constraint_residual = 0.0;  // max |C| after the step (DOG rows in their own units)
  // The same split by units: the DOG rows (cosine differences, dimensionless) and the metric
  // rows (binding, fix and block segment lengths, as a length defect in m).
  double dog_residual = 0.0;
  double metric_residual = 0.0;
  bool finite = true;         // every node coordinate finite after the step
  double max_speed = 0.0;     // fastest node after the step (m/s)
  // Wall time of the parts (seconds), filled by the step itself; t_collisions counts every
  // collision pass of the step, those before the corrections' tests included.
  double t_assembly = 0.0, t_factor = 0.0, t_solve = 0.0, t_line_search = 0.0,
         t_collisions = 0.0;
};

// A page block in the plane of the book's profile (XY; the block spans Z over the page height),
// walked from the binding outwards. The midline is the block's bottom leaf on the table or the
// boards; the top leaf starts at the block's share of the binding edge and then follows the
// midline offset by the thickness along the node normals. The page's contacts use this top.
struct BlockSurface {
  static constexpr int kMaxPoints = 32;
  int count = 0;  // points in each polyline
  std::array<Eigen::Vector2d, kMaxPoints> midline, top;
  double thickness = 0.0;  // m
};

struct Grab {
  int node = -1;               // page node index i * (grid_y + 1) + j; -1 = none
  // The held point inside the cell from node (i, j) to (i + 1, j + 1), bilinear: a across, b
  // along the binding, in [0, 1]; 0, 0 holds the node itself.
  double a = 0.0, b = 0.0;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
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
  // Holds a point of a cell instead of a node (Grab::a, b: the finger's point, on any grid). The
  // cell's four corners must be interior nodes (i, j in [1, grid - 1]: the paper puts no
  // positional objective on the DOG's boundary); otherwise, or for a, b outside [0, 1], no grab.
  virtual void setGrabPoint(int slot, int node, double a, double b,
                            const Eigen::Vector3d& target) = 0;
  virtual void releaseGrab(int slot) = 0;
  // Ends a grab without the hand's velocity (the touch was cancelled: unplug, revoke, resync):
  // the page stops and then falls where gravity takes it, never flicked by accident.
  virtual void cancelGrab(int slot) = 0;
  virtual bool grabbed() const = 0;

  // Node read-out in metres. Page node (i, j): i across from the binding or clamp, j along it.
  virtual Eigen::Vector3d pageNode(int i, int j) const = 0;
  // A hard cover's two boards: the middle of each (on the table); 0 for other covers.
  virtual int coverCount() const = 0;
  virtual Eigen::Vector3d coverNode(int k) const = 0;
  // A block as the collisions see it (count 0 in a validation sheet, which has no blocks).
  virtual void blockSurface(Side side, BlockSurface& out) const = 0;
  virtual double blockThickness(Side side) const = 0;  // m
  virtual double tableHeight() const = 0;  // height of the blocks' bottom (m)
};

// Builds the simulation for a validated scene. Throws folio::InputError naming spec.source when
// the grid is not one of the built-in sizes.
std::unique_ptr<Simulation> createSimulation(const book::SceneSpec& spec);
std::unique_ptr<Simulation> createSimulation(const SimParams& params);

}  // namespace folio::sim
