#include "sim/robot_contacts.hpp"

#include <algorithm>
#include <map>
#include <string>
#include <utility>

namespace porthos::sim {

namespace {

std::string name_of(const mjModel& model, int body, int geom) {
  // The world body's geoms (floor, walls) are things of their own: named by geom.
  const char* name =
      body == 0 ? mj_id2name(&model, mjOBJ_GEOM, geom) : mj_id2name(&model, mjOBJ_BODY, body);
  return name != nullptr && *name != '\0' ? name : (body == 0 ? "world" : "object");
}

}  // namespace

std::vector<RobotContact> robot_contacts(const mjModel& model, const mjData& data,
                                         const model::RobotLayout& robot, int held_body,
                                         std::size_t max_pairs) {
  const int root = model.body_rootid[robot.base_body()];
  std::vector<int> wheel_bodies;
  for (const auto& wheel : robot.wheels()) wheel_bodies.push_back(model.dof_bodyid[wheel.dof_adr]);
  const auto& pads = robot.finger_geoms();
  std::map<std::pair<std::string, std::string>, double> forces;  // (link, with) -> N
  for (int c = 0; c < data.ncon; ++c) {
    const mjContact& contact = data.contact[c];
    int mine = contact.geom1;
    int other = contact.geom2;
    if (model.body_rootid[model.geom_bodyid[mine]] != root) std::swap(mine, other);
    const int body = model.geom_bodyid[mine];
    const int touched = model.geom_bodyid[other];
    if (model.body_rootid[body] != root || model.body_rootid[touched] == root) continue;
    const bool wheel =
        std::find(wheel_bodies.begin(), wheel_bodies.end(), body) != wheel_bodies.end();
    if (wheel && touched == 0) continue;                   // on the floor
    if (mine == pads[0] || mine == pads[1]) continue;      // the gripper reports these
    if (held_body >= 0 && touched == held_body) continue;  // what it holds
    mjtNum force[6];
    mj_contactForce(&model, &data, c, force);
    forces[{name_of(model, body, mine), name_of(model, touched, other)}] += std::abs(force[0]);
  }
  std::vector<RobotContact> out;
  out.reserve(forces.size());
  for (const auto& [pair, force] : forces) out.push_back({pair.first, pair.second, force});
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.force > b.force; });
  if (out.size() > max_pairs) out.resize(max_pairs);
  return out;
}

}  // namespace porthos::sim
