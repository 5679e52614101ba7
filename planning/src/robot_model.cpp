#include "porthos/planning/robot_model.hpp"

#include <algorithm>
#include <stdexcept>

namespace porthos::planning {

RobotModel::RobotModel(std::string name, std::vector<Link> links, std::vector<Variable> variables,
                       std::map<std::string, std::vector<int>> groups,
                       const std::string& end_effector)
    : name_(std::move(name)),
      links_(std::move(links)),
      variables_(std::move(variables)),
      groups_(std::move(groups)) {
  for (std::size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].parent >= static_cast<int>(i)) {
      throw std::invalid_argument("robot model: link '" + links_[i].name +
                                  "' comes before its parent");
    }
  }
  end_effector_ = link_index(end_effector);
  if (end_effector_ < 0) throw std::invalid_argument("robot model: no link '" + end_effector + "'");
}

int RobotModel::link_index(std::string_view name) const {
  for (std::size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int RobotModel::variable_index(std::string_view name) const {
  for (std::size_t i = 0; i < variables_.size(); ++i) {
    if (variables_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

const std::vector<int>& RobotModel::group(std::string_view name) const {
  const auto it = groups_.find(std::string(name));
  if (it == groups_.end()) throw std::invalid_argument("no group '" + std::string(name) + "'");
  return it->second;
}

std::vector<double> RobotModel::default_positions() const {
  std::vector<double> q(variables_.size(), 0.0);
  for (std::size_t i = 0; i < q.size(); ++i) {
    const auto& l = variables_[i].limits;
    if (l.bounded) q[i] = std::clamp(0.0, l.lower, l.upper);
  }
  return q;
}

std::vector<bool> RobotModel::links_moved_by(const std::vector<int>& variables) const {
  std::vector<bool> moved(links_.size(), false);
  for (std::size_t i = 0; i < links_.size(); ++i) {
    const auto& link = links_[i];
    const bool own = link.variable >= 0 && std::find(variables.begin(), variables.end(),
                                                     link.variable) != variables.end();
    moved[i] = own || (link.parent >= 0 && moved[link.parent]);
  }
  return moved;
}

}  // namespace porthos::planning
