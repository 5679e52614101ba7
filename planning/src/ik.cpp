#include "porthos/planning/ik.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>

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
  double best = std::numeric_limits<double>::infinity();
  for (int attempt = 0; attempt < request.max_attempts; ++attempt) {
    if (attempt > 0 && std::chrono::steady_clock::now() > deadline) break;
    ++result.attempts;
    JointVector q = restart(model, group, seed, attempt, rng);
    Errors last;
    if (descend(model, group, q, link, request, last)) {
      if (request.accept && !request.accept(q)) {
        ++result.rejected;
        continue;
      }
      const bool distinct =
          std::none_of(result.solutions.begin(), result.solutions.end(),
                       [&](const JointVector& s) { return distance(s, q, group) < 0.05; });
      if (distinct) result.solutions.push_back(q);
      if (static_cast<int>(result.solutions.size()) >= request.max_solutions) break;
    } else if (last.position + 0.1 * last.orientation < best) {
      best = last.position + 0.1 * last.orientation;
      result.position_error = last.position;
      result.orientation_error = last.orientation;
    }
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

}  // namespace porthos::planning
