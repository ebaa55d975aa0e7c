// The benchmark's configurations: see configurations.h.
#include "tools/bench/configurations.h"

#include <array>
#include <cstdio>
#include <sstream>

#include "core/error.h"

namespace folio::bench {
namespace {

std::string dtName(double dt) {
  char b[32];
  std::snprintf(b, sizeof b, "1/%.0f", 1.0 / dt);
  return b;
}

}  // namespace

std::string newtonName(int n) { return n >= kConverged ? "conv" : std::to_string(n); }

std::string describe(const Config& c) {
  std::ostringstream s;
  s << c.qx << 'x' << c.qy << ' ' << (c.precision == book::Precision::Double ? "double" : "float")
    << " N" << newtonName(c.newton) << (c.constraint_hessian ? " CH" : "") << ' ' << dtName(c.dt);
  if (c.solver != SolverKind::Skyline) s << ' ' << solverName(c.solver);
  if (c.hard_cover) s << " hard";
  return s.str();
}

std::vector<Config> configurations(bool tiny) {
  using book::Precision;
  std::vector<Config> v;
  auto add = [&](Config c) {
    c.name = describe(c);
    v.push_back(c);
  };
  Config def;
  def.is_default = true;
  if (tiny) {
    def.qx = 5, def.qy = 4;
    add(def);
    Config c = def;
    c.is_default = false;
    c.precision = Precision::Double;
    add(c);
    c = def, c.is_default = false, c.newton = 2;
    add(c);
    c = def, c.is_default = false, c.solver = SolverKind::SparseLu;
    add(c);
    c = def, c.is_default = false, c.qx = 8, c.qy = 6;
    add(c);
    Config ref;
    ref.qx = 8, ref.qy = 6, ref.precision = Precision::Double, ref.newton = 4;
    ref.dt = kFrame / 2, ref.reference = true;
    ref.name = "reference " + describe(ref);
    v.push_back(ref);
    return v;
  }
  add(def);
  const int grids[][2] = {{5, 4}, {8, 6}, {11, 8}, {16, 12}, {22, 16}};
  for (const auto& g : grids)
    for (Precision p : {Precision::Float, Precision::Double}) {
      if (g[0] == 11 && p == Precision::Float) continue;  // the default
      Config c;
      c.qx = g[0], c.qy = g[1], c.precision = p;
      if (g[0] >= 22) c.max_frames = kReferenceFrames;
      add(c);
    }
  for (int n : {2, 3, kConverged}) {
    Config c;
    c.newton = n;
    add(c);
  }
  {
    Config c;
    c.precision = Precision::Double, c.newton = kConverged;
    add(c);
  }
  // The grid's own error: converged at the reference's time step, only the grid differs from it.
  for (const auto& g : {std::array{11, 8}, std::array{16, 12}}) {
    Config c;
    c.qx = g[0], c.qy = g[1], c.precision = Precision::Double, c.newton = kConverged;
    c.dt = kFrame / 4, c.max_frames = kReferenceFrames;
    add(c);
  }
  for (int n : {1, 2}) {
    Config c;
    c.constraint_hessian = true, c.newton = n;
    add(c);
  }
  for (double dt : {1.0 / 30, 1.0 / 120}) {
    Config c;
    c.dt = dt;
    add(c);
  }
  for (SolverKind s : {SolverKind::SparseLu, SolverKind::SimplicialLdltFloat, SolverKind::DenseLdlt}) {
    Config c;
    c.solver = s;
    add(c);
  }
  {
    Config c;
    c.hard_cover = true;
    add(c);
  }
  Config ref;
  ref.qx = 22, ref.qy = 16, ref.precision = Precision::Double, ref.newton = kConverged;
  ref.dt = kFrame / 4, ref.reference = true, ref.max_frames = kReferenceFrames;
  ref.name = "reference " + describe(ref);
  v.push_back(ref);
  return v;
}

book::SceneSpec sceneFor(const std::string& text, const std::string& source, const Config& c) {
  std::string t = text;
  if (c.hard_cover) {
    const auto at = t.find("type = soft");
    if (at == std::string::npos) throw InputError(source, 0, "no 'type = soft' line to make a hard cover of");
    t.replace(at, 11, "type = hard");
  }
  book::SceneSpec spec = book::parseSceneText(t, source);
  spec.sim.grid_x = c.qx;
  spec.sim.grid_y = c.qy;
  spec.sim.precision = c.precision;
  spec.sim.newton_iterations = c.newton;
  spec.sim.constraint_hessian = c.constraint_hessian;
  spec.sim.dt = c.dt;
  return spec;
}

}  // namespace folio::bench
