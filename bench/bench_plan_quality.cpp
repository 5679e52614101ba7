// Plans you can trust, as figures (issue 13): each line beside the figure the review measured
// before the fix, which no longer has code to run.
//   1. margins: a 1 cm plate over table_can's can, seeded plans from one side of the can to the
//      other with 1 cm padding; the path's clearance re-checked densely (1 mrad joint steps,
//      FCL distances, independent of the planner's travel bound);
//   2. arm timing limits: 400 random 7-joint paths with corners, the worst one-sample velocity
//      change over the acceleration limit (review: 1.5x), and a 1 rad shoulder_base move against
//      the bang-bang minimum;
//   3. base timing limits: 200 planner-like control sequences, the worst forward-difference
//      acceleration over the limit;
//   4. seeds: the same seeded plan alone and beside a second planning thread, equal or not.
//
//   porthos-bench-plan-quality [seeds=20]

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <thread>
#include <vector>

#include "bench_support.hpp"
#include "porthos/planning/arm_planner.hpp"
#include "porthos/planning/base_trajectory.hpp"
#include "porthos/planning/ik.hpp"
#include "porthos/planning/ompl_support.hpp"
#include "porthos/planning/trajectory.hpp"
#include "sim/simulation.hpp"
#include "world/planning_scene_builder.hpp"

using namespace porthos;
using namespace porthos::planning;

namespace {

Isometry gripper_pose(double x, double y, double z) {
  Isometry t = Isometry::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  t.linear() = Eigen::Quaterniond(-0.5, -0.5, -0.5, 0.5).toRotationMatrix();
  return t;
}

WorldObject plate() {
  WorldObject object{"plate", Isometry::Identity(), {}};
  object.pose.translation() = Eigen::Vector3d(0.48, 0.0, 0.62);
  Shape box;
  box.type = Shape::Type::box;
  box.size = {0.12, 0.12, 0.005};
  object.shapes.push_back(box);
  return object;
}

// The smallest world distance along a path, joint steps of at most 1 mrad.
double dense_clearance(CollisionChecker& distance, const ArmPlanResult& result,
                       const JointVector& start) {
  double closest = std::numeric_limits<double>::infinity();
  JointVector q = start;
  for (std::size_t i = 1; i < result.path.size(); ++i) {
    const auto& a = result.path[i - 1];
    const auto& b = result.path[i];
    double span = 0.0;
    for (std::size_t j = 0; j < a.size(); ++j) span = std::max(span, std::abs(b[j] - a[j]));
    const int steps = std::max(1, static_cast<int>(std::ceil(span / 0.001)));
    for (int s = 0; s <= steps; ++s) {
      for (std::size_t j = 0; j < a.size(); ++j) {
        q[result.variables[j]] = a[j] + (b[j] - a[j]) * s / steps;
      }
      closest = std::min(closest, distance.clearance(q).distance);
    }
  }
  return closest;
}

void margins(const model::ScenePtr& scene, int seeds) {
  sim::Simulation simulation(scene);
  sim::StateSnapshot state;
  simulation.fill_snapshot(state);
  auto world = std::make_shared<PlanningScene>(*world::build_planning_scene(state, nullptr));
  world->objects.push_back(plate());
  const auto& robot = *world->robot;
  IkRequest ik;
  ik.target = gripper_pose(0.45406, -0.18, 0.4447);
  world->current = solve_ik(robot, robot.group("arm"), world->current, ik).solutions.at(0);
  const PlanningScenePtr frozen = world;
  CollisionOptions exact;
  exact.self = false;
  exact.moving_variables = robot.group("arm");
  CollisionChecker distance(frozen, exact);
  int solved = 0, below = 0;
  std::vector<double> reported, dense, times;
  for (int seed = 1; seed <= seeds; ++seed) {
    ArmPlanRequest request;
    request.seed = seed;
    request.timeout = 5.0;
    request.collision.padding = 0.01;
    request.goal = PoseGoal{gripper_pose(0.45406, 0.18, 0.4447)};
    const auto result = plan_arm(frozen, request);
    if (!result.success) continue;
    ++solved;
    const double closest = dense_clearance(distance, result, frozen->current);
    below += closest < 0.01 - 1e-4;
    reported.push_back(result.min_clearance);
    dense.push_back(closest);
    times.push_back(result.planning_time + result.simplify_time);
  }
  std::printf("1. margins, 1 cm plate over the can, 1 cm padding, %d seeds\n", seeds);
  std::printf(
      "   solved %d/%d; paths closer than the padding (dense re-check): %d "
      "(review, before: 6 of 10 penetrating the plate, all under 2 mm)\n",
      solved, seeds, below);
  if (!dense.empty()) {
    std::printf(
        "   dense clearance: min %.4f m, median %.4f m; reported min_clearance: min %.4f m\n",
        *std::min_element(dense.begin(), dense.end()), bench::median(dense),
        *std::min_element(reported.begin(), reported.end()));
    std::printf("   planning + simplification: median %.2f ms\n", 1e3 * bench::median(times));
  }
}

// Over samples and joints: the largest forward difference of velocity over its limit.
double worst_acceleration(const Trajectory& t, const TimingLimits& limits) {
  double worst = 0.0;
  for (std::size_t k = 0; k + 1 < t.time.size(); ++k) {
    for (std::size_t j = 0; j < limits.acceleration.size(); ++j) {
      const double dv = t.velocities[k + 1][j] - t.velocities[k][j];
      worst = std::max(worst, std::abs(dv) / (t.time[k + 1] - t.time[k]) / limits.acceleration[j]);
    }
  }
  return worst;
}

void arm_timing() {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> joint(-2.0, 2.0);
  const TimingLimits limits{{1.0, 1.0, 3.74, 1.0, 1.0, 1.0, 1.0},
                            {3.0, 2.0, 4.0, 3.0, 5.0, 5.0, 5.0}};
  double worst = 0.0;
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<std::vector<double>> path;
    for (int k = 0; k < 2 + trial % 5; ++k) {
      std::vector<double> q(7);
      for (double& x : q) x = joint(rng);
      path.push_back(q);
    }
    worst = std::max(worst, worst_acceleration(time_parameterize(path, limits), limits));
  }
  const TimingLimits one{{7.48}, {4.0}};
  const auto move = time_parameterize({{0.0}, {1.0}}, one);
  std::printf(
      "2. arm timing, 400 random paths with corners: worst velocity change %.3fx the "
      "acceleration limit (review, before: 1.5x)\n",
      worst);
  std::printf(
      "   1 rad shoulder_base at 4 rad/s^2: %.3f s, bang-bang minimum 1.000 s (before: "
      "1.41 s)\n",
      move.duration());
}

void base_timing() {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> v(-1.0, 1.0), w(-0.785, 0.785), d(0.1, 1.5);
  BaseMotionLimits limits;
  limits.max_accel = 0.7 * 0.5;
  limits.max_alpha = 0.7 * 1.5;
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Pose2D> states = {{0, 0, 0}};
    std::vector<BaseControl> controls;
    for (int c = 0; c < 6; ++c) {
      controls.push_back({{v(rng), w(rng)}, d(rng)});
      states.push_back(
          integrate_twist(states.back(), controls.back().twist, controls.back().duration));
    }
    const auto t = time_parameterize(dense_path(states, controls, 0.05), limits);
    for (std::size_t k = 1; k < t.twists.size(); ++k) {
      const double dt = t.time[k] - t.time[k - 1];
      if (dt <= 0.0) continue;
      worst = std::max(worst, std::abs(t.twists[k].v - t.twists[k - 1].v) / dt / limits.max_accel);
      worst = std::max(worst,
                       std::abs(t.twists[k].omega - t.twists[k - 1].omega) / dt / limits.max_alpha);
    }
  }
  std::printf("3. base timing, 200 control sequences: worst acceleration %.3fx the limit\n", worst);
}

void seeds(const model::ScenePtr& scene, int count) {
  sim::Simulation simulation(scene);
  sim::StateSnapshot state;
  simulation.fill_snapshot(state);
  const auto world = world::build_planning_scene(state, nullptr);
  const auto plan = [&](std::uint64_t seed) {
    ArmPlanRequest request;
    request.seed = seed;
    request.planner = "RRT";
    request.goal = PoseGoal{gripper_pose(0.45406, 0.18, 0.4447)};
    return plan_arm(world, request).path;
  };
  int same = 0, distinct_seeds = 0;
  std::vector<std::vector<std::vector<double>>> alone;
  for (int seed = 1; seed <= count; ++seed) alone.push_back(plan(seed));
  for (int seed = 1; seed <= count; ++seed) {
    std::vector<std::vector<double>> other;
    std::thread neighbour([&] { other = plan(1000 + seed); });
    const auto beside = plan(seed);
    neighbour.join();
    same += beside == alone[seed - 1];
  }
  for (int seed = 2; seed <= count; ++seed) distinct_seeds += alone[seed - 1] != alone[0];
  std::printf(
      "4. seeds, RRT, %d seeds: the same path alone and beside another planning thread "
      "%d/%d; paths differing from seed 1's %d/%d\n",
      count, same, count, distinct_seeds, count - 1);
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  const int count = argc > 1 ? std::max(1, std::atoi(argv[1])) : 20;
  model::install_mujoco_handlers();
  set_ompl_log_sink([](bool, const std::string&) {});
  const auto scene = model::load_scene("table_can", PORTHOS_MJCF_DIR);
  margins(scene, count);
  arm_timing();
  base_timing();
  seeds(scene, count);
  return 0;
}
