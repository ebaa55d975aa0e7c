#pragma once
// The book simulation of Wolf et al. 2021 (Sec. 3.1-3.4) for one page grid size and scalar type:
// an active page (a DOG, QX x QY quads), the two page blocks' midline polyline, and a hard cover's
// two boards, advanced by implicit Euler with Newton steps on the symmetric KKT system
//   [M/h^2 + c M/h + Hess V (+ sum lambda Hess C), J^T; J, -eps I] [dx; lambda] = -[grad E; C]
// solved by the project's skyline LDL^T, followed by a merit line search and 2D collisions.
//
// Sizes are fixed at compile time where they depend on the grid; everything else (the midline,
// the KKT pattern, the factor storage) is sized once in the constructor. step() allocates nothing.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <vector>

#include "sim/simulation_probe.h"
#include "sim/terms.h"
#include "solver/skyline_ldlt.h"

namespace folio::sim {

template <class S, int QX, int QY>
class BookSim final : public SimulationProbe {
 public:
  using V3 = Vec<S, 3>;
  using V2 = Vec<S, 2>;
  using M3 = Mat<S, 3>;
  static constexpr int kNx = QX + 1, kNy = QY + 1, kPage = kNx * kNy;
  static constexpr int kMaxMidline = 63, kMaxCover = 2;
  static constexpr int kMaxNodes = kPage + kMaxMidline + kMaxCover;
  static constexpr int pageIndex(int i, int j) { return i * kNy + j; }
  static_assert(kMaxMidline - kMaxMidline / 2 <= BlockSurface::kMaxPoints, "a chain fits a BlockSurface");

  explicit BookSim(const SimParams& params);

  // Simulation (the runtime interface).
  StepInfo step() override;
  const SimParams& params() const override { return p_; }
  int gridX() const override { return QX; }
  int gridY() const override { return QY; }
  bool hasActivePage() const override { return page_active_; }
  bool beginActivePage(Side side, int leaves = 1) override;
  int activeLeaves() const override { return page_active_ ? held_ : 0; }
  Side activeSource() const override { return source_; }
  bool setActiveLeaves(int leaves) override;
  Side mergeActivePage() override;
  int leftLeaves() const override { return left_; }
  int rightLeaves() const override { return right_; }
  void setGrab(int slot, int node, const Eigen::Vector3d& target) override;
  void setGrabPoint(int slot, int node, double a, double b, const Eigen::Vector3d& target) override;
  void releaseGrab(int slot) override;
  void cancelGrab(int slot) override;
  bool grabbed() const override;
  Eigen::Vector3d pageNode(int i, int j) const override { return x_[pageIndex(i, j)].template cast<double>(); }
  int coverCount() const override { return nc_; }
  Eigen::Vector3d coverNode(int k) const override { return x_[cov(k)].template cast<double>(); }
  void blockSurface(Side side, BlockSurface& out) const override;
  double blockThickness(Side side) const override { return double(blockT(side)); }
  double tableHeight() const override { return double(base_); }

  // SimulationProbe (reports and tests).
  int midlineCount() const override { return nm_; }
  Eigen::Vector3d midlineNode(int k) const override { return x_[mid(k)].template cast<double>(); }
  FrameMetrics metrics() const override;
  int kktSize() const override { return sys_[kWithPage].ldlt.size(); }
  int kktBandwidth() const override { return sys_[kWithPage].ldlt.bandwidth(); }
  double factorFlops() const override { return sys_[kWithPage].ldlt.factorFlops(); }
  std::size_t stateBytes() const override;
  void setNewtonIterations(int iterations) override { p_.newton_iterations = iterations; }
  void setKktSolver(KktSolver* solver) override { ext_ = solver; }
  void saveState(std::vector<double>& out) const override;
  void loadState(const std::vector<double>& in) override;

  // ---- Probes for tests and reports (double precision views of the current system) ----
  // The system in use: with the active page (or the sheet), or the blocks alone.
  int numPrimal() const { return cur().nprimal; }
  int numRows() const { return int(cur().rows.size()); }
  void freeCoords(double* q) const;
  void setFreeCoords(const double* q);
  // Incremental potential E(x) = |x - x_pred|^2_M / 2h^2 + damping + V(x) at the current nodes.
  double incrementalEnergy() const { return double(energy(x_.data())); }
  void energyGradient(double* g);
  void constraintValues(double* c) const;
  // Dense KKT blocks at the current nodes: H (with sum lambda_r Hess C_r when lambda != nullptr)
  // and J. Sized numPrimal() and numRows() x numPrimal().
  void denseBlocks(Eigen::MatrixXd& h, Eigen::MatrixXd& j, const double* lambda);
  // The last KKT matrix as assembled into the solver (dense double), with its rhs.
  solver::SkylineLdlt<S>& solverInUse() { return cur().ldlt; }
  // Makes the current nodes the start of a step (x_prev = x, v = 0, the contacts found there) for
  // probing.
  void freezeVelocities();
  // The multipliers of the last Newton iteration (numRows() of them): the step solves
  // [H J^T; J 0] [dx; lambda] = [-g; -c], so g + J^T lambda = 0 at a solution (E + lambda^T C).
  void multipliers(double* lambda) const;
  // How the KKT values reach the solver: through the slot lists recorded at start-up (the step),
  // or through SkylineLdlt::add's lookups (the reference the tests compare the lists with).
  enum class Assembly { Slots, Lookups };
  // Assembles the KKT system of the next step's first Newton iteration into solverInUse()
  // (unfactored) and returns its right-hand side; the state is left as it was.
  void assembleStepSystem(std::vector<double>& rhs, Assembly how = Assembly::Slots);

 private:
  enum class RowKind : std::uint8_t { Dog, Iso2D, BindX, BindY, FixX };
  struct Row {
    RowKind kind;
    std::int8_t a = 0, b = 0, c = 0, d = 0;  // DOG: angle pair (a, b) minus (c, d), star indices
    std::int16_t node[5] = {-1, -1, -1, -1, -1};
    S l0 = 0;
  };
  // A linear stencil r = sum coef_k x_k; its energy is weight * |r|^2 (bending terms).
  struct Stencil {
    std::int16_t node[5];
    S coef[5];
    std::int8_t count = 0;
    S weight = 0;   // per unit of the owner's stiffness (see stencil_scale)
    std::int8_t owner = 0;  // 0 page, 1 left block, 2 right block
  };
  struct Edge {
    std::int16_t i, j;
    S l0, w;  // w per held leaf
  };
  struct System {
    bool with_page = false;
    std::array<std::array<int, 3>, kMaxNodes> dof;
    int nprimal = 0;
    std::vector<Row> rows;
    solver::SkylineLdlt<S> ldlt;
    std::vector<S> rhs, grad, cval, mu;
    std::vector<std::int16_t> free_nodes;  // nodes with at least one free coordinate
    // Where each add of the potentials pass / the constraints pass (Jacobian, constraint
    // Hessian) / the contacts pass writes in ldlt, in the order of the pass: recorded once by
    // recordSlots.
    std::vector<std::int32_t> hessian_slots, constraint_slots, contact_slots;
    std::vector<S> slot_values;  // a pass's values before they go in (as long as its list)
  };
  static constexpr int kBlocksOnly = 0, kWithPage = 1;

  // Node indices.
  int mid(int k) const { return kPage + k; }
  int cov(int k) const { return kPage + nm_ + k; }
  bool isPage(int n) const { return n < kPage; }

  System& cur() { return sys_[page_active_ ? kWithPage : kBlocksOnly]; }
  const System& cur() const { return sys_[page_active_ ? kWithPage : kBlocksOnly]; }

  // Set-up.
  void setupBook();
  void setupSheet();
  void buildSystem(System& sys, bool with_page);
  void addPageRows(System& sys);
  void addBlockRows(System& sys);
  void buildStencils();
  void updateMassesAndWeights();
  void placePageOnBlock(Side side);
  void presettle();
  S glueTarget(int side) const;
  bool rampGlue();

  void recordSlots(System& sys);  // after sys.ldlt.analyze

  // Per-step pieces.
  // The Newton system at x_ into sys (solver values, grad, cval); returns the energy at x_.
  // with_multipliers: the constraint Hessian (p_.constraint_hessian) weighted by lambda_; false
  // adds its entries as zeros (the slot lists stay in step).
  S assembleNewtonSystem(System& sys, Assembly how, bool with_multipliers = true);
  // Factors sys.ldlt; with the constraint Hessian, drops it rather than shift (book_sim_assembly.h).
  bool factorNewtonSystem(System& sys, StepInfo& info, bool with_multipliers);
  template <class Sink>
  S evalPotentials(const V3* x, System* sys, S* grad, Sink* hess) const;
  // The contacts inside the step (findContacts); 0 and no adds without a page.
  template <class Sink>
  S evalContacts(const V3* x, const System& sys, S* grad, Sink* hess) const;
  S energy(const V3* x) const;
  template <class Sink>
  void evalConstraints(const V3* x, const System& sys, S* cval, Sink* jac, bool with_hessian,
                       const S* lambda, Sink* hess) const;
  // Row values alone (evalConstraints without derivatives) into cval.
  void constraintValuesAt(const V3* x, const System& sys, S* cval) const;
  // The largest |C| over all rows, over the DOG rows (cosines) and over the metric rows (m).
  struct RowResiduals {
    S all = 0, dog = 0, metric = 0;
  };
  RowResiduals rowResiduals(const System& sys, const S* cval) const;
  S meritPenalty(const V3* x, const System& sys);  // uses scratch_
  // The collisions (book_sim_contact.h); true when their last pass moved nothing, so that
  // running them again would not move anything either.
  bool collide();
  void findContacts();  // contact_ from the nodes at the start of a step
  bool contactsInStep() const {  // SimParams::contact, resolved for the iterations in use
    return p_.contact == book::Contact::Step || settle_contacts_ ||
           (p_.contact == book::Contact::Auto && p_.newton_iterations > 1);
  }
  // Factors and solves sys in place (the built-in solver, or the outside one if set); timers from
  // t1, the end of the assembly. False when the factorization failed.
  bool solveNewtonSystem(System& sys, StepInfo& info, bool with_multipliers,
                         std::chrono::steady_clock::time_point t1);
  bool solveOutside(System& sys, StepInfo& info);
  // xtrial_ = x_ + alpha times the solved step (sys.rhs) on the free coordinates.
  void setTrial(const System& sys, S alpha);
  // x_ = xtrial_ on the free nodes; returns the largest coordinate move.
  S acceptTrial(const System& sys);
  // A settling step's test for more corrections (book_sim_step.h); keeps x_ in xcollided_.
  S settlingMove(const System& sys, bool first);
  // A correction that restores the rows alone (book_sim_step.h); false if it found no move that
  // brings them closer.
  bool projectOntoRows(System& sys, StepInfo& info, S& moved);
  void keepGrabTargetsOutOfBlocks();
  S blockT(Side side) const { return S(side == Side::Left ? left_ : right_) * thick_; }
  S bindingQ() const;
  V2 chainNormal(Side side, int k) const;  // normal of the chain segment k (from the binding)
  // A block's direction d (walked from the binding outwards) turned 90 degrees to the side its
  // leaves stack on: towards the middle of the book, right of the left chain, left of the right.
  static V2 sideNormal(Side side, const V2& d) {
    return side == Side::Left ? V2(d[1], -d[0]) : V2(-d[1], d[0]);
  }
  int chainNode(Side side, int k) const { return side == Side::Left ? mid(b1_ - k) : mid(b2_ + k); }
  int chainLength(Side side) const { return side == Side::Left ? b1_ + 1 : nm_ - b2_; }
  void wake() { resting_ = false; rest_frames_ = 0; }
  bool allFinite() const;
  using Surface = std::array<V2, kMaxMidline>;
  static bool pushOut(V2& p, const V2& a, const V2& b, const V2& n, S need, S depth);
  // The reverse test's geometry (collide, findContacts): the normal at a top surface's corner k,
  // and where the line from a corner along it crosses a page edge (false: parallel).
  static bool cornerNormal(Side side, const Surface& top, int k, V2& n);
  static bool edgeOverCorner(const V2& q, const V2& n, const V2& a, const V2& e, S& lambda, S& mu);
  // Both blocks' top segments as the push-out tests them, worked out once a collision pass
  // (the page's ~100 nodes each test every segment of both blocks, up to three passes a step).
  struct TopSegments {
    struct Segment {
      V2 a, ab, normal;  // start, b - a, sideNormal of (b - a) normalized
      S len2;            // |b - a|^2
    };
    std::array<Segment, 2 * kMaxMidline> seg;
    int count[2] = {0, 0};  // side s holds seg[s * kMaxMidline .. + count[s])
    S depth[2] = {0, 0};    // how far below each block's top a node is still pushed out
  };
  void topSegments(const Surface* tops, const int* counts, TopSegments& out) const;
  static bool pushOutOfBlocks(V2& p, const TopSegments& segs, S need);
  int topSurface(Side side, Surface& pts) const;
  S surfaceGap(const V2& p, const Surface* tops, const int* counts) const;
  bool foreEdgeLying() const;

  SimParams p_;
  S h_, hx_, hy_, thick_, base_;
  int nm_ = 0, nc_ = 0, b1_ = 0, b2_ = 0;
  int left_ = 0, right_ = 0, held_ = 1;
  bool page_active_ = false, resting_ = false;
  int rest_frames_ = 0;
  Side source_ = Side::Right;
  V2 fix_point_ = V2::Zero();

  std::array<V3, kMaxNodes> x_, xprev_, vel_, xpred_, xtrial_, xstart_;
  // A settling step's nodes after the collisions before its last correction (book_sim_step.h).
  std::array<V3, kMaxNodes> xcollided_;
  std::array<S, kMaxNodes> mass_{};
  std::array<std::array<bool, 3>, kMaxNodes> fixed_{};  // coordinate never solved for
  std::vector<Stencil> stencils_;
  std::array<S, 3> stencil_scale_{};  // stiffness of page, left block, right block
  std::vector<Edge> edges_;
  std::array<S, 2> glue_w_{};         // left, right; ramped up to glueTarget (rampGlue)
  // This step settles a released page lying on a block (book_sim_step.h): its contacts are in
  // the step whatever SimParams::contact says.
  bool settle_contacts_ = false;
  bool glue_ramp_ = true;             // off while presettle ramps the glue itself
  std::vector<S> seg_l0_;             // midline and cover segment rest lengths
  std::array<Grab, kMaxGrabs> grabs_{};
  std::array<V3, kMaxGrabs> grab_target_{};
  S pos_w_ = 0;
  S grab_reach_ = 0;  // beyond it the grab pulls with SimParams::grab_weights (0: no bound)
  // A page node's contact with the surface under it (the table or a block's top), found at the
  // start of each step and frozen for it: the plane through `point` with unit normal `normal`
  // (X-Y). The step's energy pushes the node back above it (evalContacts).
  struct Contact {
    V2 point = V2::Zero();
    V2 normal = V2(0, 1);
    bool active = false;
  };
  std::array<Contact, kPage> contact_{};
  // A convex corner of a block's top under a page edge across the page (nodes (i, j) and
  // (i + 1, j), i in [1, QX - 1]), frozen for the step as for the nodes: the edge's point at
  // `lambda` is kept above the plane through `point` with normal `normal` (seed Sec. 3.4's
  // reverse test, inside the step).
  struct EdgeContact {
    V2 point = V2::Zero();
    V2 normal = V2(0, 1);
    S lambda = 0;
    bool active = false;
  };
  std::array<std::array<EdgeContact, kNy>, QX> edge_contact_{};
  System sys_[2];
  std::vector<S> scratch_;            // row values of a trial point (sized once)
  std::vector<S> lambda_;             // multipliers of the last solve (warm start)
  KktSolver* ext_ = nullptr;          // an outside solver (reports), see setKktSolver
  std::vector<solver::KktEntry> ext_entries_;
  std::vector<double> ext_rhs_;
};

}  // namespace folio::sim

// The definitions, one concern a file (the contact's constants first: the assembly uses them).
#include "sim/book_sim_contact.h"
#include "sim/book_sim_assembly.h"
#include "sim/book_sim_setup.h"
#include "sim/book_sim_step.h"
#include "sim/book_sim_page.h"
#include "sim/book_sim_state.h"
#include "sim/book_sim_probes.h"

namespace folio::sim {
// Instantiated once in book_sim_<grid>.cpp; users link them instead of compiling them again.
#define FOLIO_EXTERN_GRID(QX, QY)                 \
  extern template class BookSim<float, QX, QY>; \
  extern template class BookSim<double, QX, QY>;
FOLIO_EXTERN_GRID(5, 4)
FOLIO_EXTERN_GRID(8, 6)
FOLIO_EXTERN_GRID(11, 8)
FOLIO_EXTERN_GRID(16, 12)
FOLIO_EXTERN_GRID(22, 16)
#undef FOLIO_EXTERN_GRID
}  // namespace folio::sim
