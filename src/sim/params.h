#pragma once
// Physical parameters of a scene, derived once from its SceneSpec: SI units (m, kg, s, N), double.
// The simulation converts them to its scalar type at start-up.
#include "book/book_spec.h"

namespace folio::sim {

struct SimParams {
  bool sheet = false;          // a validation sheet instead of a book
  bool seed_model = false;     // the seed's dimensionless model (preset "seed")
  bool uniform_mass = false;   // the seed spreads mass uniformly; physical presets lump by area

  double width = 0.148;        // page width along X (m)
  double height = 0.210;       // page height along Z (m)
  int grid_x = 11, grid_y = 8;

  // Paper, per leaf.
  double leaf_thickness = 1e-4;      // m
  double areal_density = 0.08;       // kg/m^2
  double bending_stiffness = 3.3e-4; // N*m (per unit width)
  double leaf_mass() const { return areal_density * width * height; }

  // Book.
  int leaves = 0;
  int left_leaves = 0;
  int midline_nodes = 15;
  book::CoverType cover = book::CoverType::None;
  double cover_thickness = 0.0;      // m
  double cover_areal_density = 0.0;  // kg/m^2
  double cover_bending_stiffness = 0.0;  // N*m
  double cover_overhang = 0.003;     // a hard board reaches this far past the leaves (m)

  // Sheet.
  book::Clamp clamp = book::Clamp::X0;
  double clamp_angle = 0.0;          // rad, positive up

  // Weights in SI, per single leaf where a term scales with the leaves it stands for.
  double bend3d = 0.0;   // page: multiplies the stencil energy (see bending stencils)
  double bend2d = 0.0;   // block: per leaf, multiplies the midline stencil energy
  double glue = 0.0;     // J, per leaf of the block
  double iso3d = 0.0;    // membrane stiffness k_m (N/m) per leaf; seed: J/m^4 per edge
  double pos = 0.0;      // J/m^2 per held leaf
  // The most the hand pulls, in weights of the leaves it holds (0: a spring at any stretch). A
  // finger drags paper by friction: pulled harder than that it slides, so a stiff hand cannot
  // tear its node out of the page.
  double grab_weights = 0.0;
  double gravity = 9.81; // m/s^2
  double air_damping = 3.0;  // 1/s, linear drag on every node (paper in air)

  // Integrator.
  double dt = 1.0 / 60.0;
  int newton_iterations = 1;
  // Newton iterations a step may add when the collisions leave the DOG rows far off, or while a
  // released page settles on a block (book_sim_step.h). The seed has none: 0 is its scheme.
  int max_corrections = 3;
  // A correction for rows far off restores them by a projection (the smallest mass-weighted move
  // onto them, book_sim_step.h) instead of a Newton iteration that the hand pulls on. Off by
  // default: it is robust where the Newton corrections are not (the stability suite's crushed-page
  // cases under a perturbed solve), but with it and solves refined to 1e-5 or less the benchmark's
  // dropped page does not come to rest (0.1-0.2 mm a frame until it merges; test_frame_alloc.cpp).
  bool project_corrections = false;
  // Relative residual each Newton system is refined to (iterative refinement in double).
  double kkt_tolerance = 1e-6;
  bool constraint_hessian = false;
  book::Contact contact = book::Contact::Auto;
  // Newton matrix with the indefinite parts of the isometry and glue Hessians dropped (positive
  // semi-definite Hessian block, so the inertia correction is rarely needed). Off: exact Hessian.
  bool project_hessian = true;
  book::Precision precision = book::Precision::Float;
};

// Derives the physical parameters. The spec is assumed validated by the book-file reader.
SimParams deriveParams(const book::SceneSpec& spec);

}  // namespace folio::sim
