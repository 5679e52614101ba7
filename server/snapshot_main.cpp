// porthos-snapshot: renders PNGs of a scene headless (no HTTP), optionally after placing the robot.
// For documentation images and CI artefacts.
//
//   porthos-snapshot --scene table_can --joint shoulder_pitch=0.9 --camera overview --out a.png
//   porthos-snapshot --scene narrow_passage --base 5,10,0 --camera kinect --kind depth --out d.png

#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "model/mujoco_ptr.hpp"
#include "model/scene.hpp"
#include "perception/png.hpp"
#include "render/kinect_model.hpp"
#include "render/renderer.hpp"
#include "sim/simulation.hpp"

namespace {

std::vector<double> numbers(const std::string& text, std::size_t count, const char* what) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(std::stod(item));
  if (out.size() != count) {
    throw std::invalid_argument(std::string(what) + " needs " + std::to_string(count) + " numbers");
  }
  return out;
}

struct Options {
  std::string scene_name = "empty";
  std::string mjcf_dir = PORTHOS_MJCF_DIR;
  std::string keyframe = "home";
  std::vector<std::string> joints;
  std::string base;
  double settle = 1.0;
  std::string camera = "overview";
  std::string kind = "rgb";
  int width = 800;
  int height = 600;
  std::string lookat;
  double distance = 2.5;
  double azimuth = 150.0;
  double elevation = -25.0;
  bool no_realism = false;
  std::string out;
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("--scene", o.scene_name, "scene name or MJCF path")->capture_default_str();
  app.add_option("--mjcf-dir", o.mjcf_dir)->capture_default_str();
  app.add_option("--keyframe", o.keyframe, "start state")->capture_default_str();
  app.add_option("--joint", o.joints, "joint=value (rad or m), repeatable");
  app.add_option("--base", o.base, "base pose x,y,theta");
  app.add_option("--settle", o.settle, "seconds simulated (controllers holding) before the shot")
      ->capture_default_str();
  app.add_option("--camera", o.camera, "overview, kinect or a model camera")->capture_default_str();
  app.add_option("--kind", o.kind, "rgb or depth (16-bit, mm)")
      ->check(CLI::IsMember({"rgb", "depth"}));
  app.add_option("--width", o.width)->capture_default_str();
  app.add_option("--height", o.height)->capture_default_str();
  app.add_option("--lookat", o.lookat, "overview camera target x,y,z (default: near the robot)");
  app.add_option("--distance", o.distance)->capture_default_str();
  app.add_option("--azimuth", o.azimuth)->capture_default_str();
  app.add_option("--elevation", o.elevation)->capture_default_str();
  app.add_flag("--no-realism", o.no_realism, "Kinect depth without range limits and noise");
  app.add_option("--out", o.out, "output PNG")->required();
}

// The scene loaded, the robot posed and settled.
porthos::sim::StateSnapshot settled_state(const Options& o, const porthos::model::ScenePtr& scene) {
  porthos::sim::Simulation simulation(scene);
  simulation.reset(o.keyframe);
  std::map<std::string, double> targets;
  for (const auto& item : o.joints) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || !scene->robot.find_joint(item.substr(0, eq))) {
      throw std::invalid_argument("--joint wants name=value with a robot joint, got " + item);
    }
    targets[item.substr(0, eq)] = std::stod(item.substr(eq + 1));
  }
  std::optional<porthos::planning::Pose2D> base_pose;
  if (!o.base.empty()) {
    const auto v = numbers(o.base, 3, "--base");
    base_pose = porthos::planning::Pose2D{v[0], v[1], v[2]};
  }
  simulation.teleport(base_pose, targets);
  for (long i = 0; i < std::lround(o.settle / simulation.timestep()); ++i) simulation.step();

  porthos::sim::StateSnapshot state;
  simulation.fill_snapshot(state);
  return state;
}

void shoot(const Options& o) {
  porthos::model::install_mujoco_handlers();
  const auto scene = porthos::model::load_scene(o.scene_name, o.mjcf_dir);
  const auto state = settled_state(o, scene);
  porthos::render::Renderer renderer(scene);
  porthos::render::RenderRequest request;
  request.width = o.width;
  request.height = o.height;
  request.rgb = o.kind == "rgb";
  request.depth = o.kind == "depth";
  if (o.camera != "overview") {
    request.view.camera_id = mj_name2id(scene->model.get(), mjOBJ_CAMERA, o.camera.c_str());
    if (request.view.camera_id < 0) throw std::invalid_argument("unknown camera " + o.camera);
  } else {
    if (o.lookat.empty()) {
      request.view.lookat = {state.base_pose.x + 0.2, state.base_pose.y, 0.45};
    } else {
      const auto v = numbers(o.lookat, 3, "--lookat");
      request.view.lookat = {v[0], v[1], v[2]};
    }
    request.view.distance = o.distance;
    request.view.azimuth = o.azimuth;
    request.view.elevation = o.elevation;
  }
  auto frame = renderer.render(state, request);
  std::string png;
  if (request.depth) {
    porthos::render::KinectModel kinect;
    kinect.enabled = !o.no_realism && request.view.camera_id == scene->robot.kinect_camera();
    kinect.apply(frame.depth, 0);
    png = porthos::perception::encode_png_gray16(
        porthos::perception::depth_to_millimetres(frame.depth), frame.width, frame.height);
  } else {
    png = porthos::perception::encode_png_rgb8(frame.rgb, frame.width, frame.height);
  }
  std::ofstream file(o.out, std::ios::binary);
  file << png;
  if (!file) throw std::runtime_error("cannot write " + o.out);
  std::cout << o.out << ": " << frame.width << "x" << frame.height << " " << o.kind << ", sim time "
            << state.sim_time << " s\n";
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  CLI::App app{"Render PNG snapshots of a Porthos scene without starting the server"};
  add_options(app, options);
  CLI11_PARSE(app, argc, argv);
  try {
    shoot(options);
  } catch (const std::exception& error) {
    std::cerr << "porthos-snapshot: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
