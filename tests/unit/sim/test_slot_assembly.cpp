// The frame path assembles the KKT system through slot lists recorded at start-up; the same
// system assembled through SkylineLdlt::add's lookups must come out bit for bit the same (same
// adds, same order), on every scene shape and along a turn (the grab moving, weights changing).
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "sim/book_sim.h"
#include "support/scenes.h"

namespace folio::sim {
namespace {

// Exact: the exported values are the solver's values converted to double.
std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// Assembles the current system both ways and compares the matrices (every pattern position) and
// right-hand sides bit for bit. Returns how many matrix entries are nonzero (the comparison is
// not vacuous).
template <class Sim>
int expectSlotsMatchLookups(Sim& sim, const std::string& where) {
  using Assembly = typename Sim::Assembly;
  std::vector<double> rhs_lookups, rhs_slots;
  std::vector<solver::KktEntry> lookups, slots;
  sim.assembleStepSystem(rhs_lookups, Assembly::Lookups);
  sim.solverInUse().exportLower(lookups);
  sim.assembleStepSystem(rhs_slots, Assembly::Slots);
  sim.solverInUse().exportLower(slots);
  EXPECT_EQ(slots.size(), lookups.size()) << where;
  EXPECT_EQ(rhs_slots.size(), rhs_lookups.size()) << where;
  if (slots.size() != lookups.size() || rhs_slots.size() != rhs_lookups.size()) return 0;
  int differing = 0, nonzero = 0;
  for (std::size_t k = 0; k < slots.size(); ++k) {
    const solver::KktEntry &a = slots[k], &b = lookups[k];
    nonzero += b.value != 0.0;
    if (a.row == b.row && a.col == b.col && bits(a.value) == bits(b.value)) continue;
    if (++differing <= 5)
      ADD_FAILURE() << where << ": entry (" << b.row << ", " << b.col << ") is " << b.value
                    << " through lookups, (" << a.row << ", " << a.col << ") " << a.value
                    << " through slots";
  }
  EXPECT_EQ(differing, 0) << where << ": " << differing << " of " << slots.size() << " entries";
  for (std::size_t i = 0; i < rhs_slots.size(); ++i)
    EXPECT_EQ(bits(rhs_slots[i]), bits(rhs_lookups[i])) << where << ": rhs " << i;
  return nonzero;
}

// The scene at rest (blocks only), then a turn held by the grab over the first 45 frames and let
// go, compared every 6th frame.
template <class S, int QX, int QY>
void checkTurn(const SimParams& p, const char* name) {
  BookSim<S, QX, QY> sim(p);
  EXPECT_GT(expectSlotsMatchLookups(sim, std::string(name) + " blocks only"), 0);
  ASSERT_TRUE(sim.beginActivePage(Side::Right));
  const int node = BookSim<S, QX, QY>::pageIndex(QX - 1, QY / 2);
  int compared = 0;
  for (int f = 0; f < 60; ++f) {
    if (f < 45)
      sim.setGrab(0, node, test::turnArc(p, f / 45.0, 0.105));
    else if (f == 45)
      sim.releaseGrab(0);
    if (f == 20) sim.setActiveLeaves(2);  // other weights, same structure
    if (f % 6 == 0 || f == 46) {
      const int nonzero = expectSlotsMatchLookups(sim, std::string(name) + " frame " + std::to_string(f));
      EXPECT_GT(nonzero, sim.solverInUse().size()) << name << " frame " << f;
      ++compared;
    }
    ASSERT_TRUE(sim.step().finite) << name << " frame " << f;
  }
  EXPECT_EQ(compared, 11);
}

SimParams withConstraintHessian() {
  SimParams p = test::sampleBook();
  p.constraint_hessian = true;
  return p;
}

SimParams hardCover() {
  std::string text = test::kReferencePaperback;
  text.replace(text.find("type = soft"), 11, "type = hard");
  return test::sceneFromText(text);
}

TEST(SlotAssembly, FloatTurnMatchesLookups) { checkTurn<float, 11, 8>(test::sampleBook(), "float 11x8"); }
TEST(SlotAssembly, DoubleTurnMatchesLookups) { checkTurn<double, 11, 8>(test::sampleBook(), "double 11x8"); }
TEST(SlotAssembly, ConstraintHessianTurnMatchesLookups) {
  checkTurn<float, 11, 8>(withConstraintHessian(), "float 11x8 CH");
}
TEST(SlotAssembly, HardCoverTurnMatchesLookups) { checkTurn<float, 11, 8>(hardCover(), "hard cover"); }
TEST(SlotAssembly, FineGridTurnMatchesLookups) { checkTurn<float, 22, 16>(test::sampleBook(), "float 22x16"); }

TEST(SlotAssembly, ClampedSheetMatchesLookups) {
  const SimParams p = test::sceneFromText(
      "[sheet]\nwidth_mm = 120\nheight_mm = 100\nclamp = x0\nclamp_angle_deg = 10\npaper = copy\n"
      "[sim]\ngrid = 11x8\ndt = 0.0166667\n");
  BookSim<float, 11, 8> sim(p);
  for (int f = 0; f < 30; ++f) {
    if (f % 10 == 0) {
      const int nonzero = expectSlotsMatchLookups(sim, "sheet frame " + std::to_string(f));
      EXPECT_GT(nonzero, sim.solverInUse().size());
    }
    ASSERT_TRUE(sim.step().finite);
  }
}

}  // namespace
}  // namespace folio::sim
