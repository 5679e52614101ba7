// Whole-body plans (base and arm together) against the strongest sequential baseline, in
// two_tables: the gripper 15 cm above the can on table_a (1.3 m ahead), out of the arm's reach from
// the start, with seeds 1..N.
//   whole body: one plan in SE(2) x R^7 (group whole_body), base and arm moving at once;
//   baseline:   drive, then reach, as a pick does it: a Reeds-Shepp base plan at the drive's
//               full speed to the base pose the whole-body plan chose, then an arm plan to the
//               same arm goal from there.
// Figures: success, planning wall time (median), motion time (median) and its ratio, base
// travel, validity checks.
//   porthos-bench-whole-body [seeds=20]

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "bench_support.hpp"
#include "motion/base_defaults.hpp"
#include "porthos/planning/arm_planner.hpp"
#include "porthos/planning/base_placement.hpp"
#include "porthos/planning/base_planner.hpp"
#include "porthos/planning/whole_body_planner.hpp"
#include "sim/simulation.hpp"
#include "world/planning_scene_builder.hpp"

using namespace porthos;
using namespace porthos::planning;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

struct Figures {
  int successes = 0;
  std::vector<double> planning;  // s of wall time, every stage
  std::vector<double> motion;    // s of timed motion
  std::vector<double> travel;    // m driven
  std::vector<double> checks;
};

void print(const char* name, const Figures& f, int runs) {
  std::printf("%-28s %2d/%-2d  planning %7.1f ms  motion %6.2f s  travel %5.2f m  checks %6.0f\n",
              name, f.successes, runs, 1000.0 * bench::median(f.planning), bench::median(f.motion),
              bench::median(f.travel), bench::median(f.checks));
}

// Drive to the whole-body plan's base pose, then move the arm to its arm goal: the motion time
// both take one after the other, or a negative value when either fails.
double drive_then_reach(const PlanningScenePtr& world, const WholeBodyPlanResult& whole,
                        const model::DriveLimits& limits, std::uint64_t seed, Figures& f) {
  const auto started = Clock::now();
  auto drive = motion::default_base_plan(whole.goal.base, limits);
  drive.mode = BasePlanRequest::Mode::reeds_shepp;
  drive.reverse = true;
  drive.seed = seed;
  drive.timeout = 10.0;
  const auto base = plan_base(world, drive);
  if (!base.success) return -1.0;
  ArmPlanRequest reach;
  reach.goal = JointGoal{whole.goal.arm};
  reach.seed = seed;
  const auto arm = plan_arm(with_base_at(*world, whole.goal.base), reach);
  if (!arm.success) return -1.0;
  f.planning.push_back(seconds_since(started));
  f.travel.push_back(base.path_length);
  f.checks.push_back(static_cast<double>(base.validity_checks + arm.validity_checks));
  return base.trajectory.duration() + arm.trajectory.duration();
}

}  // namespace

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 20;
  model::install_mujoco_handlers();
  const auto scene = model::load_scene("two_tables", PORTHOS_MJCF_DIR);
  sim::Simulation simulation(scene);
  sim::StateSnapshot state;
  simulation.fill_snapshot(state);
  const auto world = world::build_planning_scene(state, nullptr);
  const auto* can = world->find_object("can");
  WholeBodyPoseGoal goal;
  goal.target = Isometry::Identity();
  goal.target.translation() = can->pose.translation() + Eigen::Vector3d(0, 0, 0.15);
  goal.orientation = false;
  goal.position_tolerance = 0.005;

  Figures whole, sequential;
  std::vector<double> ratios;
  for (int seed = 1; seed <= seeds; ++seed) {
    WholeBodyPlanRequest request;
    request.goal = goal;
    request.seed = static_cast<std::uint64_t>(seed);
    request.timeout = 20.0;
    request.base_limits = motion::default_base_plan({}, scene->robot.drive_limits()).limits;
    const auto started = Clock::now();
    const auto result = plan_whole_body(world, request);
    if (!result.success) continue;
    ++whole.successes;
    whole.planning.push_back(seconds_since(started));
    whole.motion.push_back(result.arm_trajectory.duration());
    whole.travel.push_back(result.base_travel);
    whole.checks.push_back(static_cast<double>(result.validity_checks));
    const double one_after_the_other = drive_then_reach(world, result, scene->robot.drive_limits(),
                                                        request.seed.value(), sequential);
    if (one_after_the_other < 0.0) continue;
    ++sequential.successes;
    sequential.motion.push_back(one_after_the_other);
    ratios.push_back(result.arm_trajectory.duration() / one_after_the_other);
  }
  std::printf("two_tables, gripper 15 cm above the can (out of reach from the start), %d seeds\n",
              seeds);
  print("whole body (one plan)", whole, seeds);
  print("drive, then reach", sequential, seeds);
  std::printf(
      "motion time, whole body / drive-then-reach: median %.2f (same base goal, same arm "
      "goal)\n",
      bench::median(ratios));
  return whole.successes == seeds ? 0 : 1;
}
