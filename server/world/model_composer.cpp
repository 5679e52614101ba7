#include "world/model_composer.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <functional>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <mujoco/mujoco.h>
#include <tinyxml2.h>

namespace porthos::world {

namespace {

using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;
using tinyxml2::XMLNode;

constexpr const char* kComposedName = "porthos_composed.xml";

// joint name -> qpos values, per keyframe name.
using KeyframeTable = std::map<std::string, std::map<std::string, std::vector<double>>>;

int qpos_size(int type) { return type == mjJNT_FREE ? 7 : type == mjJNT_BALL ? 4 : 1; }

KeyframeTable keyframes_of(const mjModel& m) {
  KeyframeTable table;
  for (int k = 0; k < m.nkey; ++k) {
    const char* key = mj_id2name(&m, mjOBJ_KEY, k);
    auto& joints = table[key != nullptr ? key : "key" + std::to_string(k)];
    for (int j = 0; j < m.njnt; ++j) {
      const char* name = mj_id2name(&m, mjOBJ_JOINT, j);
      if (name == nullptr) continue;
      const mjtNum* q = m.key_qpos + k * m.nq + m.jnt_qposadr[j];
      joints[name] = std::vector<double>(q, q + qpos_size(m.jnt_type[j]));
    }
  }
  return table;
}

std::string join(const double* values, int n) {
  std::ostringstream out;
  out.precision(17);
  for (int i = 0; i < n; ++i) out << (i ? " " : "") << values[i];
  return out.str();
}

XMLElement* find_include(XMLElement* element) {
  for (XMLElement* child = element->FirstChildElement(); child != nullptr;
       child = child->NextSiblingElement()) {
    if (std::strcmp(child->Name(), "include") == 0) return child;
    if (XMLElement* found = find_include(child)) return found;
  }
  return nullptr;
}

// Replaces every <include file="..."> by its file's top-level children (paths relative to the
// main file's directory, as MuJoCo resolves them), until none is left.
void expand_includes(XMLDocument& doc, const std::filesystem::path& dir) {
  for (int expanded = 0; expanded < 256; ++expanded) {
    XMLElement* include = find_include(doc.RootElement());
    if (include == nullptr) return;
    const char* file = include->Attribute("file");
    if (file == nullptr) throw std::runtime_error("<include> without file");
    const auto path =
        std::filesystem::path(file).is_absolute() ? std::filesystem::path(file) : dir / file;
    XMLDocument included;
    if (included.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) {
      throw std::runtime_error("cannot read include " + path.string());
    }
    XMLNode* parent = include->Parent();
    XMLNode* anchor = include;
    for (const XMLElement* part = included.RootElement()->FirstChildElement(); part != nullptr;
         part = part->NextSiblingElement()) {
      anchor = parent->InsertAfterChild(anchor, part->DeepClone(&doc));
    }
    parent->DeleteChild(include);
  }
  throw std::runtime_error("too many includes");
}

XMLElement* find_body(XMLElement* element, const std::string& name) {
  for (XMLElement* child = element->FirstChildElement(); child != nullptr;
       child = child->NextSiblingElement()) {
    if (std::strcmp(child->Name(), "body") == 0 && child->Attribute("name") &&
        name == child->Attribute("name")) {
      return child;
    }
    if (XMLElement* found = find_body(child, name)) return found;
  }
  return nullptr;
}

void set_pose(XMLElement* element, const std::array<double, 3>& position,
              const std::array<double, 4>& quaternion) {
  element->SetAttribute("pos", join(position.data(), 3).c_str());
  element->SetAttribute("quat", join(quaternion.data(), 4).c_str());
  element->DeleteAttribute("euler");
  element->DeleteAttribute("axisangle");
  element->DeleteAttribute("xyaxes");
  element->DeleteAttribute("zaxis");
}

XMLElement* object_body(XMLDocument& doc, const SceneObject& object, bool with_joint) {
  XMLElement* body = doc.NewElement("body");
  body->SetAttribute("name", object.name.c_str());
  set_pose(body, object.position, object.quaternion);
  if (with_joint && object.dynamic) {
    XMLElement* joint = doc.NewElement("freejoint");
    joint->SetAttribute("name", object.name.c_str());
    body->InsertEndChild(joint);
  }
  for (std::size_t i = 0; i < object.shapes.size(); ++i) {
    const auto& shape = object.shapes[i];
    XMLElement* geom = doc.NewElement("geom");
    geom->SetAttribute("name", (object.name + "/" + std::to_string(i)).c_str());
    const char* type = shape.type == ObjectShape::Type::box        ? "box"
                       : shape.type == ObjectShape::Type::cylinder ? "cylinder"
                                                                   : "sphere";
    geom->SetAttribute("type", type);
    const int sizes = shape.type == ObjectShape::Type::box        ? 3
                      : shape.type == ObjectShape::Type::cylinder ? 2
                                                                  : 1;
    geom->SetAttribute("size", join(shape.size.data(), sizes).c_str());
    geom->SetAttribute("pos", join(shape.position.data(), 3).c_str());
    geom->SetAttribute("quat", join(shape.quaternion.data(), 4).c_str());
    geom->SetAttribute("rgba", join(shape.rgba.data(), 4).c_str());
    geom->SetAttribute("group", 0);
    geom->SetAttribute("condim", 4);
    geom->SetAttribute("friction", "1.0 0.01 0.0001");
    if (object.dynamic) geom->SetAttribute("mass", object.mass / object.shapes.size());
    body->InsertEndChild(geom);
  }
  return body;
}

struct VfsDeleter {
  void operator()(mjVFS* vfs) const {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};

mjModel* compile(const XMLDocument& doc, const std::filesystem::path& dir) {
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  const std::string text(printer.CStr());
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), kComposedName, static_cast<int>(text.size())) != 0) {
    throw std::runtime_error("cannot allocate the composed model in memory");
  }
  const int file = mj_findFileVFS(vfs.get(), kComposedName);
  std::memcpy(vfs->filedata[file], text.data(), text.size());
  std::array<char, 2048> error{};
  mjModel* model = mj_loadXML((dir / kComposedName).c_str(), vfs.get(), error.data(), error.size());
  if (model == nullptr)
    throw std::runtime_error(std::string("cannot compile the scene: ") + error.data());
  return model;
}

// Moves each held body under its link (its free joint removed), or creates it there; the link
// and the fingers it may touch do not collide with it.
void attach_bodies(XMLDocument& doc, const Composition& composition) {
  XMLElement* root = doc.RootElement();
  XMLElement* contact = doc.NewElement("contact");
  root->InsertEndChild(contact);
  for (const auto& attachment : composition.attachments) {
    XMLElement* link = find_body(root, attachment.link);
    if (link == nullptr) throw std::runtime_error("no link '" + attachment.link + "' to attach to");
    XMLElement* body = find_body(root, attachment.object);
    if (body == nullptr) {
      const auto it =
          std::find_if(composition.objects.begin(), composition.objects.end(),
                       [&](const SceneObject& o) { return o.name == attachment.object; });
      if (it == composition.objects.end()) {
        throw std::runtime_error("no object '" + attachment.object + "' to attach");
      }
      body = object_body(doc, *it, false);
    } else {
      XMLNode* detached = body->DeepClone(&doc);
      body->Parent()->DeleteChild(body);
      body = detached->ToElement();
      for (XMLElement* j = body->FirstChildElement(); j != nullptr;) {
        XMLElement* next = j->NextSiblingElement();
        const bool free = std::strcmp(j->Name(), "freejoint") == 0 ||
                          (std::strcmp(j->Name(), "joint") == 0 && j->Attribute("type") &&
                           std::strcmp(j->Attribute("type"), "free") == 0);
        if (free) body->DeleteChild(j);
        j = next;
      }
    }
    set_pose(body, attachment.position, attachment.quaternion);
    link->InsertEndChild(body);
    for (const auto& touch : attachment.touch_links) {
      XMLElement* exclude = doc.NewElement("exclude");
      exclude->SetAttribute("body1", touch.c_str());
      exclude->SetAttribute("body2", attachment.object.c_str());
      contact->InsertEndChild(exclude);
    }
  }
}

// The added objects that are not held, as free or static bodies of the world.
void add_objects(XMLDocument& doc, const Composition& composition) {
  XMLElement* world = doc.NewElement("worldbody");
  doc.RootElement()->InsertEndChild(world);
  for (const auto& object : composition.objects) {
    const bool attached =
        std::any_of(composition.attachments.begin(), composition.attachments.end(),
                    [&](const Attachment& a) { return a.object == object.name; });
    if (!attached) world->InsertEndChild(object_body(doc, object, true));
  }
}

// Keyframes rebuilt by joint name for the model `m` compiled from `doc`: each joint takes its
// override, else its value in the old keyframe, else the model's default.
void rebuild_keyframes(XMLDocument& doc, const mjModel& m, const KeyframeTable& keyframes,
                       const Composition& composition) {
  XMLElement* keyframe = doc.NewElement("keyframe");
  doc.RootElement()->InsertEndChild(keyframe);
  for (const auto& [name, joints] : keyframes) {
    std::vector<double> qpos(m.qpos0, m.qpos0 + m.nq);
    for (int j = 0; j < m.njnt; ++j) {
      const char* joint = mj_id2name(&m, mjOBJ_JOINT, j);
      if (joint == nullptr) continue;
      const int n = qpos_size(m.jnt_type[j]);
      const std::vector<double>* values = nullptr;
      if (auto o = composition.keyframe_overrides.find(joint);
          o != composition.keyframe_overrides.end()) {
        values = &o->second;
      } else if (auto k = joints.find(joint); k != joints.end()) {
        values = &k->second;
      }
      if (values != nullptr && static_cast<int>(values->size()) == n) {
        std::copy(values->begin(), values->end(), qpos.begin() + m.jnt_qposadr[j]);
      }
    }
    XMLElement* key = doc.NewElement("key");
    key->SetAttribute("name", name.c_str());
    key->SetAttribute("qpos", join(qpos.data(), m.nq).c_str());
    keyframe->InsertEndChild(key);
  }
}

void remove_keyframes(XMLDocument& doc) {
  XMLElement* root = doc.RootElement();
  for (XMLElement* key = root->FirstChildElement("keyframe"); key != nullptr;) {
    XMLElement* next = key->NextSiblingElement("keyframe");
    root->DeleteChild(key);
    key = next;
  }
}

}  // namespace

model::ScenePtr compose_scene(const std::filesystem::path& scene_file,
                              const std::filesystem::path& mjcf_dir, const Composition& composition,
                              const model::Scene* same_robot) {
  (void)mjcf_dir;
  XMLDocument doc;
  if (doc.LoadFile(scene_file.c_str()) != tinyxml2::XML_SUCCESS) {
    throw std::runtime_error("cannot read scene " + scene_file.string() + ": " + doc.ErrorStr());
  }
  const auto dir = scene_file.parent_path();
  expand_includes(doc, dir);
  // The keyframes to rebuild: those of the scene as last composed (or as loaded).
  KeyframeTable keyframes;
  if (same_robot != nullptr) keyframes = keyframes_of(*same_robot->model);
  remove_keyframes(doc);
  add_objects(doc, composition);
  attach_bodies(doc, composition);

  // Compile once to learn the joints, then again with the keyframes rebuilt by joint name.
  auto first = model::adopt_model(compile(doc, dir));
  if (!keyframes.empty()) rebuild_keyframes(doc, *first, keyframes, composition);
  auto scene = std::make_shared<model::Scene>();
  scene->model = keyframes.empty() ? first : model::adopt_model(compile(doc, dir));
  scene->name = scene_file.stem().string();
  scene->path = scene_file;
  scene->robot = model::RobotLayout::from_model(*scene->model);
  for (const auto& attachment : composition.attachments) {
    scene->attached.push_back({attachment.object, attachment.link, attachment.touch_links});
  }
  model::attach_planning_model(*scene, same_robot);
  return scene;
}

}  // namespace porthos::world
