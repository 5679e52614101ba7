// Thesis table 4.2 in table_can: the arm in the camera-clear pose (ROBOT.md section 8) lets the
// Kinect fill a 3 cm OctoMap; then each planner plans 20 times, against the OctoMap only, from
// the as-coded start pose to the as-coded goal pose (link7 orientation (-0.5, -0.5, 0.5, -0.5),
// base frame), around the can, once free and once with the orientation path constraint
// (0.1 rad). Prints mean/median planning and simplification times, gripper path length and
// success next to the thesis's figures, and writes OMPL benchmark logs.
//
//   porthos-bench-arm-planning [runs=20] [log-prefix=arm_benchmark]

#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include <octomap/OcTree.h>

#include "bench_support.hpp"
#include "perception/octomap_integrator.hpp"
#include "perception/self_filter.hpp"
#include "porthos/planning/arm_planner.hpp"
#include "porthos/planning/ik.hpp"
#include "porthos/planning/ompl_support.hpp"
#include "render/kinect_model.hpp"
#include "render/renderer.hpp"
#include "sim/simulation.hpp"
#include "world/planning_scene_builder.hpp"

using namespace porthos;
using namespace porthos::planning;
using porthos::bench::mean;
using porthos::bench::median;

namespace {

struct Thesis {
  double path;  // mean gripper path (m)
  double time;  // mean planning time (s)
};
const std::map<std::string, Thesis> kThesis = {{"RRT", {1.07, 1.34}},
                                               {"RRTConnect", {0.6968, 0.09}},
                                               {"PRM", {1.0548, 0.25}},
                                               {"KPIECE1", {1.2727, 0.36}},
                                               {"EST", {1.5225, 0.58}}};

Isometry pose(double x, double y, double z, Eigen::Quaterniond q) {
  Isometry t = Isometry::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  t.linear() = q.toRotationMatrix();
  return t;
}

const Eigen::Quaterniond kGripper(-0.5, -0.5, -0.5, 0.5);  // (x, y, z, w) = (-0.5, -0.5, 0.5, -0.5)

struct Run {
  bool solved = false;
  double time = 0.0;
  double simplify = 0.0;
  double length = 0.0;
  double ee = 0.0;
  std::size_t states = 0;
  std::size_t checks = 0;
  double wall = 0.0;  // the whole call: goal IK, checker set-up, planning, post-processing
};

void write_log(const std::string& path, const std::string& experiment, double time_limit, int runs,
               double total, const std::vector<std::pair<std::string, std::vector<Run>>>& data) {
  bench::OmplLog log{
      experiment,
      "Porthos table_can, 7-DOF Cyton arm, OctoMap 3 cm only, start (0.45406, -0.18, "
      "0.4447) goal (0.45406, 0.18, 0.4447)",
      time_limit,
      runs,
      total,
      "geometric_",
      {"time REAL", "solved BOOLEAN", "simplification time REAL", "solution length REAL",
       "gripper path length REAL", "graph states INTEGER", "validity checks INTEGER"},
      {}};
  for (const auto& [name, list] : data) {
    std::vector<std::vector<double>> values;
    for (const auto& r : list) {
      values.push_back({r.time, r.solved ? 1.0 : 0.0, r.simplify, r.length, r.ee,
                        static_cast<double>(r.states), static_cast<double>(r.checks)});
    }
    log.planners.emplace_back(name, std::move(values));
  }
  bench::write_ompl_log(path, log);
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // figures appear as they come
  const int runs = argc > 1 ? std::atoi(argv[1]) : 20;
  const std::string prefix = argc > 2 ? argv[2] : "arm_benchmark";
  model::install_mujoco_handlers();
  set_ompl_log_sink([](bool, const std::string&) {});
  const auto scene = model::load_scene("table_can", PORTHOS_MJCF_DIR);
  sim::Simulation simulation(scene);
  const auto& robot = *scene->planning_robot;
  const auto& arm = robot.group("arm");

  // 1. The camera-clear pose, by IK (its link7 pose is recorded in the lab's positions.txt).
  IkRequest clear;
  clear.target =
      pose(0.28454, -0.15722, 0.70554, Eigen::Quaterniond(0.70712, 0.7071, -0.000503, -0.00041502));
  const auto clear_ik = solve_ik(robot, arm, robot.default_positions(), clear);
  std::map<std::string, double> clear_joints;
  for (int v : arm) clear_joints[robot.variables()[v].name] = clear_ik.solutions.at(0)[v];
  simulation.teleport(std::nullopt, clear_joints);
  for (int i = 0; i < 500; ++i) simulation.step();

  // 2. Let the Kinect fill the OctoMap (10 noisy frames, robot filtered out).
  sim::StateSnapshot state;
  simulation.fill_snapshot(state);
  auto octree = std::make_shared<octomap::OcTree>(0.03);
  {
    render::Renderer renderer(scene);
    render::RenderRequest kinect;
    kinect.view.camera_id = scene->robot.kinect_camera();
    kinect.rgb = false;
    for (std::uint64_t frame = 0; frame < 10; ++frame) {
      auto f = renderer.render(state, kinect);
      render::KinectModel{}.apply(f.depth, frame);
      const auto shapes =
          perception::robot_shapes(*scene->model, renderer.pose(state), scene->robot);
      perception::integrate_frame(*octree, f, perception::self_mask(f, shapes, 0.03), {4.0});
    }
  }
  std::size_t occupied = 0;
  for (auto it = octree->begin_leafs(); it != octree->end_leafs(); ++it)
    occupied += octree->isNodeOccupied(*it);
  std::printf("OctoMap: %zu leaves, %zu occupied (3 cm, 10 Kinect frames)\n",
              octree->getNumLeafNodes(), occupied);

  // 3. The start: the as-coded start pose, reached by IK (collision-free against the OctoMap).
  auto world = world::build_planning_scene(state, octree);
  CollisionOptions octomap_only;
  octomap_only.objects = false;
  octomap_only.padding = 0.01;
  octomap_only.moving_variables = arm;
  CollisionChecker checker(world, octomap_only);
  IkRequest start_ik;
  start_ik.target = pose(0.45406, -0.18, 0.4447, kGripper);
  start_ik.accept = [&](const JointVector& q) { return checker.valid(q); };
  const auto start = solve_ik(robot, arm, world->current, start_ik);
  auto scene_at_start = std::make_shared<PlanningScene>(*world);
  scene_at_start->current = start.solutions.at(0);

  // 4. The benchmark.
  std::vector<std::string> planners = {"RRTConnect", "RRT",       "PRM",      "KPIECE1", "EST",
                                       "BiTRRT",     "LBKPIECE1", "BKPIECE1", "SBL",     "BiEST"};
  if (const char* only = getenv("PORTHOS_PLANNERS")) planners = {only};
  // The baseline in the same run: RRT-Connect with FCL alone answering every check, no leaps
  // (CollisionOptions::box_proofs off), as the checker was before issue 18.
  const std::string kBaseline = "RRTConnect_fcl_only";
  if (!getenv("PORTHOS_NO_BASELINE")) planners.push_back(kBaseline);  // e.g. for a profile
  for (const bool constrained : {false, true}) {
    if (getenv("PORTHOS_FREE_ONLY") && constrained) break;
    std::printf("\n%s, %d runs per planner, timeout 10 s\n",
                constrained ? "WITH the orientation path constraint (0.1 rad)" : "free", runs);
    std::printf("%-11s %7s %9s %9s %9s %9s %9s %9s %8s %7s | %-14s\n", "planner", "success",
                "plan mean", "plan med", "simp mean", "simp med", "total med", "call med",
                "ee path", "checks", "thesis path/s");
    std::vector<std::pair<std::string, std::vector<Run>>> data;
    std::pair<double, double> rrt_connect{0.0, 0.0};  // total median (s), checks per plan
    const auto begin = std::chrono::steady_clock::now();
    for (const auto& name : planners) {
      if (constrained && name == "BiTRRT") {
        std::printf("%-11s refused with a path constraint (it can loop past its timeout)\n",
                    name.c_str());
        continue;
      }
      std::vector<Run> list;
      for (int r = 0; r < runs; ++r) {
        ArmPlanRequest request;
        request.planner = name == kBaseline ? "RRTConnect" : name;
        request.timeout = 10.0;
        request.seed = r + 1;
        request.collision = octomap_only;
        request.collision.box_proofs = name != kBaseline;
        request.goal = PoseGoal{pose(0.45406, 0.18, 0.4447, kGripper)};
        if (getenv("PORTHOS_GOALS")) request.goal_samples = std::atoi(getenv("PORTHOS_GOALS"));
        if (getenv("PORTHOS_RANGE")) request.params["range"] = getenv("PORTHOS_RANGE");
        if (getenv("PORTHOS_RES")) request.resolution = std::atof(getenv("PORTHOS_RES"));
        if (getenv("PORTHOS_PAD")) request.collision.padding = std::atof(getenv("PORTHOS_PAD"));
        if (constrained) {
          OrientationConstraint c;
          c.orientation =
              Eigen::Quaterniond(world->base_pose.linear() * kGripper.toRotationMatrix());
          request.path_constraint = c;
        }
        Run run;
        try {
          const auto call = std::chrono::steady_clock::now();
          const auto result = plan_arm(scene_at_start, request);
          const double wall =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - call).count();
          if (!result.success)
            std::printf("  %s run %d failed: %s\n", name.c_str(), r + 1, result.error.c_str());
          run = {result.success,         result.planning_time,
                 result.simplify_time,   result.path_length,
                 result.ee_path_length,  result.states_sampled,
                 result.validity_checks, wall};
        } catch (const PlanRequestError& error) {
          std::printf("  %s: %s\n", name.c_str(), error.what());
        }
        list.push_back(run);
      }
      std::vector<double> plan, simplify, total, ee, wall;
      int solved = 0;
      double checks = 0;
      for (const auto& r : list) {
        if (!r.solved) continue;
        ++solved;
        plan.push_back(r.time);
        simplify.push_back(r.simplify);
        total.push_back(r.time + r.simplify);
        wall.push_back(r.wall);
        ee.push_back(r.ee);
        checks += r.checks;
      }
      const auto thesis = kThesis.find(name);
      char thesis_text[64] = "";
      if (thesis != kThesis.end() && !constrained) {
        std::snprintf(thesis_text, sizeof(thesis_text), "%.4f m %.2f s", thesis->second.path,
                      thesis->second.time);
      }
      std::printf(
          "%-11s %4d/%-2d %7.2fms %7.2fms %7.2fms %7.2fms %7.2fms %7.2fms %7.4fm %7.0f | %s\n",
          name.c_str(), solved, runs, mean(plan) * 1e3, median(plan) * 1e3, mean(simplify) * 1e3,
          median(simplify) * 1e3, median(total) * 1e3, median(wall) * 1e3, mean(ee),
          solved ? checks / solved : 0.0, thesis_text);
      data.emplace_back(name, list);
      if (name == "RRTConnect") rrt_connect = {median(total), solved ? checks / solved : 0.0};
      if (name == kBaseline && rrt_connect.first > 0.0 && solved > 0) {
        const double us_now = rrt_connect.first / rrt_connect.second * 1e6;
        const double us_then = median(total) / (checks / solved) * 1e6;
        std::printf(
            "RRTConnect against FCL alone: total med %.2f vs %.2f ms, ratio %.3f; checks per plan "
            "%.0f vs %.0f; total time per check %.2f vs %.2f us\n",
            rrt_connect.first * 1e3, median(total) * 1e3, rrt_connect.first / median(total),
            rrt_connect.second, checks / solved, us_now, us_then);
      }
    }
    const double spent =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    const std::string path = prefix + (constrained ? "_constrained.log" : "_free.log");
    write_log(path, constrained ? "table_can_constrained" : "table_can_free", 10.0, runs, spent,
              data);
    std::printf("OMPL benchmark log: %s\n", path.c_str());
  }
  return 0;
}
