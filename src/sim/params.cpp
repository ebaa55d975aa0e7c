#include "sim/params.h"

#include <cmath>

namespace folio::sim {

namespace {
constexpr double kPi = 3.14159265358979323846;
// Membrane stiffness of the soft isometry term (N/m per leaf). Real paper is ~4e5 N/m; this value
// keeps stretch far below the seed's while the one-Newton step stays well conditioned in float
// (see the stability suite and the stretch figures of the page-turn test).
constexpr double kMembraneStiffness = 2.0e3;
// Glue: a binding that holds the leaves about as firmly as the block's own bending resists, per
// leaf (J). Calibrated so a 100-leaf block of book paper rises from the gutter like a real book.
constexpr double kGluePerLeafStiffness = 0.2;
// The most the hand pulls, in weights of the leaves it holds (a finger's friction on paper). The
// default hand never pulls that hard (1.7 N/m, up to 13 cm behind: 11 weights of book paper), so
// it binds only a hand stiffer than the page is heavy: a 100x lighter page pulled by the same
// spring left the developability rows 0.23 off (stability suite, MassX0_01), 4e-4 with the bound.
constexpr double kGrabWeights = 25.0;
}  // namespace

SimParams deriveParams(const book::SceneSpec& spec) {
  SimParams p;
  p.sheet = spec.sheet.has_value();
  p.seed_model = spec.paper.preset == "seed";
  p.uniform_mass = p.seed_model;
  if (p.sheet) {
    p.width = spec.sheet->width_mm * 1e-3;
    p.height = spec.sheet->height_mm * 1e-3;
    p.clamp = spec.sheet->clamp;
    p.clamp_angle = spec.sheet->clamp_angle_deg * kPi / 180.0;
  } else {
    p.width = spec.book->width_mm * 1e-3;
    p.height = spec.book->height_mm * 1e-3;
    p.leaves = spec.book->leaves;
    p.left_leaves = spec.book->open_at_leaf;
  }
  p.grid_x = spec.sim.grid_x;
  p.grid_y = spec.sim.grid_y;
  p.midline_nodes = spec.sim.midline_nodes;
  p.leaf_thickness = spec.paper.thickness_um * 1e-6;
  p.areal_density = spec.paper.grammage_gsm * 1e-3;
  p.bending_stiffness = spec.paper.bending_stiffness_mNm * 1e-3;
  p.cover = spec.cover.type;
  p.cover_thickness = spec.cover.thickness_mm * 1e-3;
  p.cover_areal_density = spec.cover.grammage_gsm * 1e-3;
  p.cover_bending_stiffness = spec.cover.bending_stiffness_mNm * 1e-3;
  p.dt = spec.sim.dt;
  p.newton_iterations = spec.sim.newton_iterations;
  p.constraint_hessian = spec.sim.constraint_hessian;
  p.contact = spec.sim.contact;
  p.precision = spec.sim.precision;

  const double m = p.leaf_mass();
  const book::SeedWeights& w = spec.seed_weights;
  if (p.seed_model) {
    // The seed's model in its own units (leaf width 12, unit leaf mass, seconds), converted to SI:
    // an energy unit is m * u^2 / s^2 with u = width / 12.
    const double u = p.width / 12.0;
    const double e = m * u * u;
    p.bend3d = w.bend3d * e;
    p.bend2d = w.bend2d * e;
    p.glue = w.glue * e * spec.glue;
    p.iso3d = w.iso3d * e / (u * u * u * u);
    p.pos = w.pos * e / (u * u);
    // The seed's thickness 0.0075 units for a 12-unit leaf.
    p.leaf_thickness = 0.0075 * u;
  } else {
    // Physical model. [weights] overrides act as multipliers of the seed default they replace,
    // so "bend3d = 240" doubles the paper's stiffness.
    const book::SeedWeights def;
    auto factor = [](const std::optional<double>& o, double d) { return o ? *o / d : 1.0; };
    p.bend3d = p.bending_stiffness * factor(spec.overrides.bend3d, def.bend3d);
    p.bend2d = p.bending_stiffness * factor(spec.overrides.bend2d, def.bend2d);
    p.glue = kGluePerLeafStiffness * p.bending_stiffness / p.width * spec.glue *
             factor(spec.overrides.glue, def.glue);
    p.iso3d = kMembraneStiffness * factor(spec.overrides.iso3d, def.iso3d);
    p.pos = def.pos * m * factor(spec.overrides.pos, def.pos);  // the seed's w_pos per unit mass
    p.grab_weights = kGrabWeights;
  }
  return p;
}

}  // namespace folio::sim
