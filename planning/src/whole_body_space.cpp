#include <algorithm>
#include <cmath>
#include <numbers>

#include "turn_drive_turn.hpp"
#include "whole_body_problem.hpp"

namespace porthos::planning {

namespace ob = ompl::base;

namespace {

constexpr std::size_t kBaseValues = 3;  // x, y, theta

double arm_distance(const WholeBodyConfiguration& a, const WholeBodyConfiguration& b) {
  double sum = 0.0;
  for (std::size_t k = 0; k < a.arm.size(); ++k)
    sum += (a.arm[k] - b.arm[k]) * (a.arm[k] - b.arm[k]);
  return std::sqrt(sum);
}

}  // namespace

Isometry root_at(const PlanningScene& scene, const Pose2D& pose) {
  Isometry root = Isometry::Identity();
  root.translation() = Eigen::Vector3d(pose.x, pose.y, scene.base_pose.translation().z());
  root.linear() = Eigen::AngleAxisd(pose.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return root;
}

WholeBodyConfiguration between(const WholeBodyConfiguration& a, const WholeBodyConfiguration& b,
                               double t, double turn_weight) {
  WholeBodyConfiguration out;
  out.base = turn_drive_turn(a.base, b.base).at(a.base, t, turn_weight);
  out.arm.resize(a.arm.size());
  for (std::size_t k = 0; k < a.arm.size(); ++k) out.arm[k] = a.arm[k] + t * (b.arm[k] - a.arm[k]);
  return out;
}

WholeBodySpace::WholeBodySpace(const WholeBodyPlanProblem& problem)
    : ob::RealVectorStateSpace(static_cast<unsigned>(kBaseValues + problem.arm.size())),
      turn_weight_(problem.request.turn_weight),
      arm_weight_(problem.request.arm_weight) {
  ob::RealVectorBounds bounds(getDimension());
  bounds.setLow(0, problem.bounds.x_low);
  bounds.setHigh(0, problem.bounds.x_high);
  bounds.setLow(1, problem.bounds.y_low);
  bounds.setHigh(1, problem.bounds.y_high);
  bounds.setLow(2, -std::numbers::pi);
  bounds.setHigh(2, std::numbers::pi);
  const auto& variables = problem.scene->robot->variables();
  for (std::size_t k = 0; k < problem.arm.size(); ++k) {
    bounds.setLow(static_cast<unsigned>(kBaseValues + k), variables[problem.arm[k]].limits.lower);
    bounds.setHigh(static_cast<unsigned>(kBaseValues + k), variables[problem.arm[k]].limits.upper);
  }
  setBounds(bounds);
  setName("WholeBody");
}

WholeBodyConfiguration WholeBodySpace::configuration(const ob::State* state, std::size_t arm) {
  const auto* v = state->as<StateType>()->values;
  return {{v[0], v[1], v[2]}, std::vector<double>(v + kBaseValues, v + kBaseValues + arm)};
}

void WholeBodySpace::set(ob::State* state, const WholeBodyConfiguration& c) {
  auto* v = state->as<StateType>()->values;
  v[0] = c.base.x;
  v[1] = c.base.y;
  v[2] = c.base.theta;
  std::copy(c.arm.begin(), c.arm.end(), v + kBaseValues);
}

double WholeBodySpace::distance(const ob::State* a, const ob::State* b) const {
  const std::size_t arm = getDimension() - kBaseValues;
  const auto ca = configuration(a, arm);
  const auto cb = configuration(b, arm);
  return turn_drive_turn(ca.base, cb.base).length(turn_weight_) +
         arm_weight_ * arm_distance(ca, cb);
}

void WholeBodySpace::interpolate(const ob::State* from, const ob::State* to, double t,
                                 ob::State* state) const {
  const std::size_t arm = getDimension() - kBaseValues;
  set(state, between(configuration(from, arm), configuration(to, arm), t, turn_weight_));
}

void WholeBodySpace::enforceBounds(ob::State* state) const {
  auto* v = state->as<StateType>()->values;
  v[2] = std::remainder(v[2], 2.0 * std::numbers::pi);
  ob::RealVectorStateSpace::enforceBounds(state);
}

bool WholeBodySpace::satisfiesBounds(const ob::State* state) const {
  const auto* v = state->as<StateType>()->values;
  for (unsigned k = 0; k < getDimension(); ++k) {
    if (k == 2) continue;  // any heading
    if (v[k] < bounds_.low[k] - 1e-9 || v[k] > bounds_.high[k] + 1e-9) return false;
  }
  return std::isfinite(v[2]);
}

double WholeBodySpace::getMaximumExtent() const {
  const double plane =
      std::hypot(bounds_.high[0] - bounds_.low[0], bounds_.high[1] - bounds_.low[1]);
  double arm = 0.0;
  for (unsigned k = kBaseValues; k < getDimension(); ++k) {
    arm += (bounds_.high[k] - bounds_.low[k]) * (bounds_.high[k] - bounds_.low[k]);
  }
  return plane + turn_weight_ * 2.0 * std::numbers::pi + arm_weight_ * std::sqrt(arm);
}

WholeBodyChecker::WholeBodyChecker(const WholeBodyPlanProblem& problem, double arm_padding,
                                   double base_padding)
    : problem_(problem),
      base_(problem.scene,
            [&] {
              BaseCollisionOptions options;
              options.objects = problem.request.collision.objects;
              options.octomap = problem.request.collision.octomap;
              options.padding = base_padding;
              options.without_variables = problem.arm;
              return options;
            }()),
      arm_(problem.scene,
           [&] {
             auto options = problem.request.collision;
             options.padding = arm_padding;
             options.moving_variables = problem.arm;
             return options;
           }()),
      scratch_(problem.scene->current) {}

WholeBodyChecker::WholeBodyChecker(const WholeBodyPlanProblem& problem)
    : WholeBodyChecker(problem, checked_padding(problem.request.collision.padding),
                       checked_padding(problem.request.base_padding)) {}

bool WholeBodyChecker::valid(const WholeBodyConfiguration& c) {
  if (!base_.valid(c.base)) return false;
  arm_.set_base_pose(root_at(*problem_.scene, c.base));
  for (std::size_t k = 0; k < problem_.arm.size(); ++k) scratch_[problem_.arm[k]] = c.arm[k];
  return arm_.valid(scratch_);
}

int check_steps(const WholeBodyPlanProblem& problem, const TravelBound& arm,
                const WholeBodyConfiguration& a, const WholeBodyConfiguration& b, double step) {
  const double w = problem.request.turn_weight;
  const double base =
      turn_drive_turn(a.base, b.base).length(w) * std::max(1.0, problem.base_reach / w);
  const double travel = base + arm.travel(a.arm, b.arm);
  return std::max(1, static_cast<int>(std::ceil(travel / step)));
}

}  // namespace porthos::planning
