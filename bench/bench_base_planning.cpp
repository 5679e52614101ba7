// Thesis table 4.1 in narrow_passage: two 10 x 20 m halves joined by a 1 m gap, start (1, 1, 0),
// goal (17, 17, -pi). Each control planner (the thesis's RRT, EST, KPIECE1, and SST, PDST) plans
// `runs` times (seeds 1..runs, 30 s limit) with the defaults of POST /v1/plan (group base): the
// whole robot's footprint, (v, omega) in [0, 1] x [-pi/4, pi/4], Euler steps of 0.05 s, goal
// reached within 5 cm / 0.1 rad or by a collision-free Dubins connection from within 1 m. The
// geometric Dubins mode (RRTConnect) runs too. Prints success, mean valid sampled states and
// path states next to the thesis's, planning time and path length; writes an OMPL benchmark log.
//
//   porthos-bench-base-planning [runs=20] [log-prefix=base_benchmark]

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "porthos/planning/base_planner.hpp"
#include "porthos/planning/ompl_support.hpp"
#include "sim/simulation.hpp"
#include "world/planning_scene_builder.hpp"

using namespace porthos;
using namespace porthos::planning;
using porthos::bench::mean;
using porthos::bench::median;

namespace {

struct Thesis {
  double states;       // mean valid sampled states
  double path_states;  // mean states in the path
};
const std::map<std::string, Thesis> kThesis = {
    {"RRT", {261809.3, 62.35}}, {"EST", {56849.65, 80.9}}, {"KPIECE1", {25271.9, 128.9}}};

struct Variant {
  std::string label;
  std::string planner;
  BasePlanRequest::Mode mode;
};

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  const int runs = argc > 1 ? std::atoi(argv[1]) : 20;
  const std::string prefix = argc > 2 ? argv[2] : "base_benchmark";
  set_ompl_log_sink([](bool, const std::string&) {});
  model::install_mujoco_handlers();
  const auto scene = model::load_scene("narrow_passage", PORTHOS_MJCF_DIR);
  sim::Simulation simulation(scene);
  sim::StateSnapshot state;
  simulation.fill_snapshot(state);
  const auto planning_scene = world::build_planning_scene(state, nullptr);
  const Pose2D start = base_pose_2d(*planning_scene);
  std::printf(
      "narrow_passage: start (%.3f, %.3f, %.3f), goal (17, 17, -pi), %d runs per planner, "
      "30 s limit\n",
      start.x, start.y, start.theta, runs);

  const double limit = 30.0;
  const std::vector<Variant> variants = {
      {"RRT", "RRT", BasePlanRequest::Mode::control},
      {"EST", "EST", BasePlanRequest::Mode::control},
      {"KPIECE1", "KPIECE1", BasePlanRequest::Mode::control},
      {"SST", "SST", BasePlanRequest::Mode::control},
      {"PDST", "PDST", BasePlanRequest::Mode::control},
      {"dubins:RRTConnect", "RRTConnect", BasePlanRequest::Mode::dubins},
  };
  std::printf("%-18s %7s %12s %10s %9s %9s %9s %9s | %12s %8s\n", "planner", "success", "states",
              "path st.", "plan mean", "plan med", "length", "exec est", "thesis states",
              "path st.");
  bench::OmplLog log{
      "narrow_passage_base",
      "Porthos narrow_passage, P3-AT footprint, SE(2) x (v, omega), start (1, 1, 0) "
      "goal (17, 17, -pi)",
      limit,
      runs,
      0.0,
      "control_",
      {"time REAL", "solved BOOLEAN", "graph states INTEGER", "solution segments INTEGER",
       "solution length REAL", "solution duration REAL", "validity checks INTEGER"},
      {}};
  const auto began = std::chrono::steady_clock::now();
  for (const auto& variant : variants) {
    std::vector<double> states, path_states, times, lengths, durations;
    std::vector<std::vector<double>> values;
    int solved = 0;
    for (int run = 0; run < runs; ++run) {
      BasePlanRequest request;
      request.mode = variant.mode;
      request.planner = variant.planner;
      request.goal = {17.0, 17.0, -std::numbers::pi};
      request.timeout = limit;
      request.seed = run + 1;
      const auto result = plan_base(planning_scene, request);
      if (result.success) {
        ++solved;
        states.push_back(static_cast<double>(result.states_sampled));
        path_states.push_back(static_cast<double>(result.path_states));
        times.push_back(result.planning_time);
        lengths.push_back(result.path_length);
        durations.push_back(result.trajectory.duration());
      }
      values.push_back({result.planning_time, result.success ? 1.0 : 0.0,
                        static_cast<double>(result.states_sampled),
                        static_cast<double>(result.path_states), result.path_length,
                        result.trajectory.duration(), static_cast<double>(result.validity_checks)});
    }
    log.planners.emplace_back(variant.label, std::move(values));
    const auto thesis = kThesis.find(variant.planner);
    const bool compare = thesis != kThesis.end() && variant.mode == BasePlanRequest::Mode::control;
    char reference[64] = "";
    if (compare) {
      std::snprintf(reference, sizeof(reference), "%12.1f %8.2f", thesis->second.states,
                    thesis->second.path_states);
    }
    std::printf("%-18s %4d/%-2d %12.1f %10.2f %8.3fs %8.3fs %8.2fm %8.1fs | %s\n",
                variant.label.c_str(), solved, runs, mean(states), mean(path_states), mean(times),
                median(times), mean(lengths), mean(durations), reference);
  }
  log.total_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  const std::string path = prefix + "_narrow_passage.log";
  bench::write_ompl_log(path, log);
  std::printf(
      "(states: valid states in the planner's tree; exec est: the timed path's duration)\n"
      "OMPL benchmark log: %s\n",
      path.c_str());
}
