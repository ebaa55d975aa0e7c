// folio-sim: the command-line face of the simulation core. Replays a gesture script on a book
// (or runs a validation sheet), and prints per-frame statistics; see README.md for the contract.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "book/book_file.h"
#include "core/error.h"
#include "input/gesture_driver.h"
#include "input/gesture_script.h"
#include "reader/turn_lifecycle.h"
#include "sim/simulation_probe.h"
#include "tools/tool_main.h"

namespace {

using folio::InputError;

struct Options {
  std::string scene, gesture, dump;
  std::optional<int> frames;
  bool settle = false, json = false, trace = false;
  std::optional<double> dt;
  std::optional<int> newton;
  std::optional<folio::book::Precision> precision;
  std::optional<folio::book::Contact> contact;
  // Model knobs no book file sets (experiments such as the report's seed-preset section).
  std::optional<double> gravity, air_damping;
  bool exact_hessian = false, no_corrections = false, project_corrections = false;
  std::optional<double> kkt_tolerance;
  int screen_w = 1872, screen_h = 1404;
};

const char* kUsage =
    "usage: folio-sim --scene FILE [--gesture FILE] [--frames N | --settle] [--dt S] [--newton K]\n"
    "                 [--precision float|double] [--contact auto|project|step] [--screen WxH]\n"
    "                 [--dump-nodes FILE] [--json]\n"
    "                 [--trace]   (one line a frame on stderr)\n"
    "  experiments: [--gravity G] (m/s^2) [--air-damping D] (1/s) [--exact-hessian]\n"
    "               [--no-corrections] (no Newton iterations after the collisions)\n"
    "               [--project-corrections] (rows far off restored by a projection)\n"
    "               [--kkt-tolerance R] (relative residual the Newton systems are refined to)\n";

[[noreturn]] void usageError(const std::string& what) { folio::tools::usageError("folio-sim", what); }

double number(const std::string& opt, const std::string& v, double lo, double hi) {
  return folio::tools::numberArg("folio-sim", opt, v, lo, hi);
}

Options parseArgs(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usageError(a + " needs a value");
      return argv[++i];
    };
    if (a == "--scene") o.scene = value();
    else if (a == "--gesture") o.gesture = value();
    else if (a == "--frames") o.frames = int(number(a, value(), 1, 1e7));
    else if (a == "--settle") o.settle = true;
    else if (a == "--dt") o.dt = number(a, value(), 0.0005, 0.2);
    else if (a == "--newton") o.newton = int(number(a, value(), 1, 50));
    else if (a == "--gravity") o.gravity = number(a, value(), 0, 100);
    else if (a == "--air-damping") o.air_damping = number(a, value(), 0, 100);
    else if (a == "--exact-hessian") o.exact_hessian = true;
    else if (a == "--no-corrections") o.no_corrections = true;
    else if (a == "--project-corrections") o.project_corrections = true;
    else if (a == "--kkt-tolerance") o.kkt_tolerance = number(a, value(), 1e-15, 1);
    else if (a == "--precision") {
      const std::string v = value();
      if (v == "float") o.precision = folio::book::Precision::Float;
      else if (v == "double") o.precision = folio::book::Precision::Double;
      else usageError("--precision: expected float or double, got '" + v + "'");
    } else if (a == "--contact") {
      const std::string v = value();
      if (v == "auto") o.contact = folio::book::Contact::Auto;
      else if (v == "project") o.contact = folio::book::Contact::Project;
      else if (v == "step") o.contact = folio::book::Contact::Step;
      else usageError("--contact: expected auto, project or step, got '" + v + "'");
    } else if (a == "--screen") {
      const std::string v = value();
      const auto x = v.find('x');
      if (x == std::string::npos) usageError("--screen: expected WxH, got '" + v + "'");
      o.screen_w = int(number(a, v.substr(0, x), 16, 16384));
      o.screen_h = int(number(a, v.substr(x + 1), 16, 16384));
    } else if (a == "--dump-nodes") o.dump = value();
    else if (a == "--json") o.json = true;
    else if (a == "--trace") o.trace = true;
    else if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      std::exit(0);
    } else usageError("unknown option '" + a + "'");
  }
  if (o.scene.empty()) usageError("--scene is required");
  if (o.frames && o.settle) usageError("--frames and --settle exclude each other");
  return o;
}

// folio-sim's JSON contract reports 0 (not NaN) for an empty set (e.g. no frame at rest).
double percentile(const std::vector<double>& v, double q) {
  return v.empty() ? 0.0 : folio::tools::percentile(v, q);
}

void dumpNodes(const folio::sim::SimulationProbe& sim, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw InputError(path, 0, "cannot write the node dump");
  out << "kind,i,j,x_mm,y_mm,z_mm\n";
  auto row = [&](const char* kind, int i, int j, const Eigen::Vector3d& p) {
    out << kind << ',' << i << ',' << j << ',' << p.x() * 1e3 << ',' << p.y() * 1e3 << ','
        << p.z() * 1e3 << '\n';
  };
  if (sim.hasActivePage())
    for (int i = 0; i <= sim.gridX(); ++i)
      for (int j = 0; j <= sim.gridY(); ++j) row("page", i, j, sim.pageNode(i, j));
  for (int k = 0; k < sim.midlineCount(); ++k) row("midline", k, 0, sim.midlineNode(k));
  for (int k = 0; k < sim.coverCount(); ++k) row("cover", k, 0, sim.coverNode(k));
}

int run(const Options& o) {
  folio::book::SceneSpec spec = folio::book::loadSceneFile(o.scene);
  if (o.dt) spec.sim.dt = *o.dt;
  if (o.newton) spec.sim.newton_iterations = *o.newton;
  if (o.precision) spec.sim.precision = *o.precision;
  if (o.contact) spec.sim.contact = *o.contact;
  std::vector<folio::input::TouchEvent> events;
  if (!o.gesture.empty()) events = folio::input::loadGestureFile(o.gesture);

  folio::sim::SimParams params = folio::sim::deriveParams(spec);
  if (o.gravity) params.gravity = *o.gravity;
  if (o.air_damping) params.air_damping = *o.air_damping;
  if (o.exact_hessian) params.project_hessian = false;
  if (o.no_corrections) params.max_corrections = 0;
  if (o.project_corrections) params.project_corrections = true;
  if (o.kkt_tolerance) params.kkt_tolerance = *o.kkt_tolerance;
  // The spec overload names the grid when it is not built in.
  auto sim = folio::sim::createSimulationProbe(params);
  if (!sim) sim = folio::sim::createSimulationProbe(spec);
  const auto camera =
      folio::input::GestureDriver::flatSpreadCamera(*sim, float(o.screen_w) / float(o.screen_h));
  folio::input::GestureDriver driver(*sim, camera);

  const double dt = spec.sim.dt;
  const double last_input_s = events.empty() ? 0.0 : events.back().t_ms * 1e-3;
  const long max_frames = o.frames ? long(*o.frames) : long(std::ceil((last_input_s + 20.0) / dt)) + 1;
  std::vector<double> solved_ms, rest_ms;
  solved_ms.reserve(std::size_t(max_frames));
  rest_ms.reserve(std::size_t(max_frames));

  const int left_before = sim->leftLeaves();
  double stretch_max = 0, stretch_max_sum = 0, stretch_rms_sum = 0, dog_max = 0, pen_max = 0;
  double cres_max = 0;
  // The seed's wording ("when turning the active page") may mean only the frames the page is held
  // and its RMSE may pool every edge of every frame: those variants too, to bound the comparison.
  double held_max_sum = 0, held_rms_sum = 0, rms_sq_sum = 0;
  long held_frames = 0;
  long page_frames = 0, nonfinite = 0, frames = 0, inertia_corrections = 0;
  long newton_iterations = 0, corrections = 0;  // over the run (an iteration factors the KKT once)
  bool settled = false;
  std::size_t next_event = 0;
  folio::reader::TurnLifecycle turns;
  for (long f = 0; f < max_frames; ++f) {
    const double t_ms = double(f) * dt * 1e3;
    while (next_event < events.size() && events[next_event].t_ms <= t_ms)
      driver.apply(events[next_event++]);
    driver.follow();  // a thrown flick's follow-through
    const auto t0 = std::chrono::steady_clock::now();
    const folio::sim::StepInfo info = turns.step(*sim);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    (info.solved ? solved_ms : rest_ms).push_back(ms);
    ++frames;
    if (!info.finite) ++nonfinite;
    inertia_corrections += info.inertia_corrections;
    newton_iterations += info.newton_iterations;
    corrections += info.corrections;
    cres_max = std::max(cres_max, info.constraint_residual);
    const folio::sim::FrameMetrics m = sim->metrics();
    if (o.trace) {
      // The turn as the lifecycle sees it: leaves on the left, the page held or falling, where
      // its fore-edge is (mean X and Y over the edge, mm) and whether it lies.
      double fx = 0, fy = 0;
      if (sim->hasActivePage()) {
        for (int j = 0; j <= sim->gridY(); ++j) {
          fx += sim->pageNode(sim->gridX(), j).x();
          fy += sim->pageNode(sim->gridX(), j).y();
        }
        fx *= 1e3 / (sim->gridY() + 1);
        fy *= 1e3 / (sim->gridY() + 1);
      }
      std::fprintf(stderr,
                   "frame %ld t %.3f solved %d rest %d newton %d corrections %d halvings %d inertia %d "
                   "kkt_res %.2e c_res %.2e stretch %.4f rms %.5f pen %.3f mm speed %.4f m/s %.3f ms "
                   "left %d page %d held %d lying %d merged %d fore %.1f %.1f mm\n",
                   f, t_ms * 1e-3, info.solved, info.at_rest, info.newton_iterations, info.corrections,
                   info.line_search_halvings, info.inertia_corrections, info.kkt_residual,
                   info.constraint_residual, m.stretch_max, m.stretch_rms, m.penetration * 1e3,
                   info.max_speed, ms,
                   sim->leftLeaves(), sim->hasActivePage(), sim->grabbed(), info.fore_edge_lying,
                   info.merged, fx, fy);
    }
    if (m.has_page) {
      ++page_frames;
      stretch_max = std::max(stretch_max, m.stretch_max);
      stretch_max_sum += m.stretch_max;
      stretch_rms_sum += m.stretch_rms;
      rms_sq_sum += m.stretch_rms * m.stretch_rms;
      if (sim->grabbed()) {
        ++held_frames;
        held_max_sum += m.stretch_max;
        held_rms_sum += m.stretch_rms;
      }
      dog_max = std::max(dog_max, m.dog_residual);
      pen_max = std::max(pen_max, m.penetration);
    }
    const bool inputs_done = next_event >= events.size() && t_ms >= last_input_s * 1e3;
    settled = inputs_done && info.at_rest;
    if (!o.frames && settled) break;
  }
  if (!o.dump.empty()) dumpNodes(*sim, o.dump);

  const double med = percentile(solved_ms, 0.5), p99 = percentile(solved_ms, 0.99);
  const double mean_max = page_frames ? stretch_max_sum / double(page_frames) : 0.0;
  const double mean_rms = page_frames ? stretch_rms_sum / double(page_frames) : 0.0;
  const double pooled_rms = page_frames ? std::sqrt(rms_sq_sum / double(page_frames)) : 0.0;
  const double held_max = held_frames ? held_max_sum / double(held_frames) : 0.0;
  const double held_rms = held_frames ? held_rms_sum / double(held_frames) : 0.0;
  std::printf("frames %ld (solved %zu, at rest %zu), step median %.4f ms, p99 %.4f ms\n", frames,
              solved_ms.size(), rest_ms.size(), med, p99);
  std::printf("stretch max %.4f, per-frame max mean %.4f, rms %.5f; DOG residual max %.2e rad; "
              "penetration max %.4f mm\n",
              stretch_max, mean_max, mean_rms, dog_max, pen_max * 1e3);
  std::printf("leaves left %d -> %d, settled %s, non-finite frames %ld, inertia corrections %ld\n",
              left_before, sim->leftLeaves(), settled ? "yes" : "no", nonfinite, inertia_corrections);
  if (o.json) {
    std::printf(
        "{\"frames\": %ld, \"frames_solved\": %zu, \"step_ms_median\": %.6f, \"step_ms_p99\": %.6f, "
        "\"rest_step_ms_median\": %.6f, \"stretch_max\": %.6f, \"stretch_max_mean\": %.6f, "
        "\"stretch_rmse\": %.6f, \"stretch_rmse_pooled\": %.6f, \"stretch_max_mean_held\": %.6f, "
        "\"stretch_rmse_held\": %.6f, \"held_frames\": %ld, \"dog_residual_max\": %.6g, "
        "\"penetration_max_mm\": %.6f, "
        "\"constraint_residual_max\": %.6g, \"nonfinite_frames\": %ld, \"inertia_corrections\": %ld, "
        "\"newton_iterations\": %ld, \"corrections\": %ld, "
        "\"settled\": %s, \"left_leaves_before\": %d, \"left_leaves_after\": %d, "
        "\"grid\": \"%dx%d\", \"precision\": \"%s\", \"dt\": %.6g, \"newton\": %d, "
        "\"kkt_size\": %d, \"kkt_bandwidth\": %d, \"state_bytes\": %zu}\n",
        frames, solved_ms.size(), med, p99, percentile(rest_ms, 0.5), stretch_max, mean_max,
        mean_rms, pooled_rms, held_max, held_rms, held_frames, dog_max, pen_max * 1e3, cres_max, nonfinite,
        inertia_corrections, newton_iterations, corrections,
        settled ? "true" : "false", left_before, sim->leftLeaves(), sim->gridX(), sim->gridY(),
        spec.sim.precision == folio::book::Precision::Double ? "double" : "float", dt,
        spec.sim.newton_iterations, sim->kktSize(), sim->kktBandwidth(), sim->stateBytes());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parseArgs(argc, argv);
  return folio::tools::runTool("folio-sim", [&] { return run(o); });
}
