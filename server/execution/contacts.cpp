#include "execution/contacts.hpp"

#include <algorithm>

namespace porthos::execution {

namespace {

std::string name_or(const mjModel& model, mjtObj type, int id, const char* fallback) {
  const char* name = mj_id2name(&model, type, id);
  return name != nullptr ? name : fallback;
}

}  // namespace

void record_contacts(const mjModel& model, const mjData& data, int robot_root,
                     const std::function<bool(int body)>& moving, bool skip_planes,
                     std::vector<std::string>& seen) {
  for (int i = 0; i < data.ncon; ++i) {
    const int g1 = data.contact[i].geom1;
    const int g2 = data.contact[i].geom2;
    const int b1 = model.geom_bodyid[g1];
    const int b2 = model.geom_bodyid[g2];
    const bool m1 = moving(b1);
    const bool m2 = moving(b2);
    if (m1 == m2) continue;
    const int part = m1 ? b1 : b2;
    const int other_geom = m1 ? g2 : g1;
    const int other = model.geom_bodyid[other_geom];
    if (other != 0 && model.body_rootid[other] == robot_root) continue;  // the robot itself
    if (skip_planes && model.geom_type[other_geom] == mjGEOM_PLANE) continue;
    const std::string pair = name_or(model, mjOBJ_BODY, part, "robot") + "/" +
                             (other == 0 ? name_or(model, mjOBJ_GEOM, other_geom, "world")
                                         : name_or(model, mjOBJ_BODY, other, "object"));
    if (std::find(seen.begin(), seen.end(), pair) == seen.end()) seen.push_back(pair);
  }
}

}  // namespace porthos::execution
