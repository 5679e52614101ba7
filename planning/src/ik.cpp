#include "porthos/planning/ik.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <random>
#include <sstream>

#include <Eigen/Dense>

namespace porthos::planning {

namespace {

constexpr int kIterations = 150;
constexpr double kDamping = 0.02;
constexpr double kMaxStep = 0.4;  // rad per iteration

struct Errors {
  Eigen::Matrix<double, 6, 1> e;
  double position = 0.0;
  double orientation = 0.0;
};

Errors errors(const RobotModel& model, const JointVector& q, int link, const Isometry& target,
              bool orientation) {
  const Isometry pose = link_pose(model, q, link);
  Errors out;
  out.e.head<3>() = target.translation() - pose.translation();
  out.e.tail<3>() =
      orientation ? rotation_error(pose.linear(), target.linear()) : Eigen::Vector3d::Zero();
  out.position = out.e.head<3>().norm();
  out.orientation = out.e.tail<3>().norm();
  return out;
}

// Damped least squares from q; true when it converged within the tolerances.
bool descend(const RobotModel& model, const std::vector<int>& group, JointVector& q, int link,
             const IkRequest& request, Errors& last) {
  const int n = static_cast<int>(group.size());
  for (int it = 0; it < kIterations; ++it) {
    last = errors(model, q, link, request.target, request.orientation);
    if (last.position <= request.position_tolerance &&
        last.orientation <= request.orientation_tolerance) {
      return true;
    }
    Eigen::MatrixXd j = jacobian(model, q, link, group);
    Eigen::VectorXd e = last.e;
    if (!request.orientation) {
      j = j.topRows<3>().eval();
      e = last.e.head<3>();
    }
    const Eigen::MatrixXd jjt =
        j * j.transpose() + kDamping * kDamping * Eigen::MatrixXd::Identity(j.rows(), j.rows());
    Eigen::VectorXd dq = j.transpose() * jjt.ldlt().solve(e);
    const double norm = dq.norm();
    if (norm > kMaxStep) dq *= kMaxStep / norm;
    for (int k = 0; k < n; ++k) {
      const auto& limits = model.variables()[group[k]].limits;
      double& value = q[group[k]];
      value += dq[k];
      if (limits.bounded) value = std::clamp(value, limits.lower, limits.upper);
    }
  }
  last = errors(model, q, link, request.target, request.orientation);
  return last.position <= request.position_tolerance &&
         last.orientation <= request.orientation_tolerance;
}

// Where attempt `attempt` starts: the seed itself, then alternately near it (most goals are close
// to where the arm is; the spread grows with the attempts) and anywhere within the limits.
JointVector restart(const RobotModel& model, const std::vector<int>& group, const JointVector& seed,
                    int attempt, std::mt19937_64& rng) {
  JointVector q = seed;
  if (attempt == 0) return q;
  const double spread = std::min(1.5, 0.1 * attempt);
  for (int v : group) {
    const auto& limits = model.variables()[v].limits;
    if (attempt % 2 == 1) {
      q[v] = std::clamp(seed[v] + std::normal_distribution<double>(0.0, spread)(rng), limits.lower,
                        limits.upper);
    } else {
      q[v] = std::uniform_real_distribution<double>(limits.lower, limits.upper)(rng);
    }
  }
  return q;
}

double distance(const JointVector& a, const JointVector& b, const std::vector<int>& group) {
  double sum = 0.0;
  for (int v : group) sum += (a[v] - b[v]) * (a[v] - b[v]);
  return std::sqrt(sum);
}

// How far the target lies beyond the chain's reach: from the first joint of `group` on the chain to
// `link`, no configuration puts `link` farther than the sum of the links' offsets (a revolute
// joint turns about an axis through its own frame's origin, so each offset keeps its length; a
// prismatic one adds its longest extension). 0 when within reach, or when a joint is unbounded.
double beyond_reach(const RobotModel& model, const std::vector<int>& group, const JointVector& seed,
                    int link, const Eigen::Vector3d& target) {
  const auto& links = model.links();
  const auto moved_by_group = [&](int l) {
    const int v = links[l].variable;
    return v >= 0 && std::find(group.begin(), group.end(), v) != group.end();
  };
  double reach = 0.0;
  int first = -1;  // the topmost chain link moved by the group
  for (int l = link; l >= 0; l = links[l].parent) {
    if (moved_by_group(l)) first = l;
  }
  if (first < 0) return 0.0;  // the group does not move the link
  for (int l = link; l != first; l = links[l].parent) {
    reach += links[l].origin.translation().norm();
    if (links[l].joint_type == JointType::prismatic) {
      const auto& limits = model.variables()[links[l].variable].limits;
      if (!limits.bounded) return 0.0;
      // A joint the group leaves alone stays where the seed has it, which may be past a limit.
      const double longest = std::max(
          {std::abs(limits.lower), std::abs(limits.upper), std::abs(seed[links[l].variable])});
      reach += longest * links[l].axis.norm();
    }
  }
  if (links[first].joint_type == JointType::prismatic) return 0.0;  // it moves its own origin
  const double distance = (target - link_pose(model, seed, first).translation()).norm();
  return std::max(0.0, distance - reach);
}

// Keeps `q` unless a solution within 0.05 rad of it is kept already.
void add_distinct(std::vector<JointVector>& solutions, JointVector q,
                  const std::vector<int>& group) {
  const bool distinct = std::none_of(solutions.begin(), solutions.end(), [&](const JointVector& s) {
    return distance(s, q, group) < 0.05;
  });
  if (distinct) solutions.push_back(std::move(q));
}

}  // namespace

IkResult solve_ik(const RobotModel& model, const std::vector<int>& group, const JointVector& seed,
                  const IkRequest& request) {
  const int link = request.link >= 0 ? request.link : model.end_effector();
  // The attempt budget decides the answer, so a seed gives the same one whatever the load; the
  // wall-clock limit only guards against a pathological request.
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(request.hard_timeout));
  std::mt19937_64 rng(request.seed);
  IkResult result;
  if (const double beyond = beyond_reach(model, group, seed, link, request.target.translation());
      beyond > request.position_tolerance) {
    result.beyond_reach = beyond;
    result.position_error = beyond;  // no pose of the chain comes closer
    return result;
  }
  double best = std::numeric_limits<double>::infinity();
  const auto enough = [&](const std::vector<JointVector>& found) {
    return static_cast<int>(found.size()) >= request.max_solutions;
  };
  std::vector<JointVector> otherwise;  // accept_otherwise's, in the order found
  for (int attempt = 0; attempt < request.max_attempts; ++attempt) {
    if (attempt > 0 && std::chrono::steady_clock::now() > deadline) break;
    ++result.attempts;
    JointVector q = restart(model, group, seed, attempt, rng);
    Errors last;
    if (descend(model, group, q, link, request, last)) {
      if (request.accept && !request.accept(q)) {
        ++result.rejected;
        if (request.accept_otherwise && !enough(otherwise) && request.accept_otherwise(q)) {
          add_distinct(otherwise, std::move(q), group);
        }
        continue;
      }
      add_distinct(result.solutions, std::move(q), group);
      if (enough(result.solutions)) break;
    } else if (last.position + 0.1 * last.orientation < best) {
      best = last.position + 0.1 * last.orientation;
      result.position_error = last.position;
      result.orientation_error = last.orientation;
    }
  }
  if (result.solutions.empty() && !otherwise.empty()) {
    result.solutions = std::move(otherwise);
    result.otherwise = true;
  }
  std::sort(result.solutions.begin(), result.solutions.end(),
            [&](const JointVector& a, const JointVector& b) {
              return distance(a, seed, group) < distance(b, seed, group);
            });
  if (!result.solutions.empty()) {
    const auto e =
        errors(model, result.solutions.front(), link, request.target, request.orientation);
    result.position_error = e.position;
    result.orientation_error = e.orientation;
  }
  return result;
}

std::string unreachable_reason(const IkResult& result) {
  std::ostringstream out;
  if (result.beyond_reach > 0.0) {
    out << std::setprecision(4) << result.beyond_reach << " m beyond the arm's reach";
  } else {
    out << "closest: " << result.position_error * 1000 << " mm, " << result.orientation_error
        << " rad off after " << result.attempts << " IK attempts";
  }
  return out.str();
}

}  // namespace porthos::planning
