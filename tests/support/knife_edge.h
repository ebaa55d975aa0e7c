#pragma once
// The knife-edge map's perturbation (scripts/knife-edges.sh): tests that take part apply it to
// their SimParams. FOLIO_KNIFE_EDGE_KKT_TOLERANCE refines every Newton system to another relative
// residual; a non-empty FOLIO_KNIFE_EDGE_PROJECT turns the projected corrections on. The test
// command sets neither.
#include <cstdlib>

#include "sim/params.h"

namespace folio::test {

inline void applyKnifeEdgePerturbation(sim::SimParams& p) {
  if (const char* t = std::getenv("FOLIO_KNIFE_EDGE_KKT_TOLERANCE")) p.kkt_tolerance = std::atof(t);
  if (const char* v = std::getenv("FOLIO_KNIFE_EDGE_PROJECT"); v && *v) p.project_corrections = true;
}

}  // namespace folio::test
