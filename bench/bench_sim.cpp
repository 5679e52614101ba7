// Simulation throughput: bare mj_step on the model (the baseline) against one Simulation::step
// with the controllers, and against the server's SimLoop at rtf "max"; then the real-time factor
// the loop holds at rtf 1.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include "model/scene.hpp"
#include "sim/sim_loop.hpp"
#include "sim/simulation.hpp"

using namespace porthos;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The controllers' torques for `steps` steps of the default scenario (standing, holding home).
std::vector<mjtNum> record_controls(const model::ScenePtr& scene, long steps) {
  sim::Simulation simulation(scene);
  const int nu = scene->model->nu;
  std::vector<mjtNum> controls(static_cast<std::size_t>(steps) * nu);
  for (long i = 0; i < steps; ++i) {
    simulation.step();
    std::copy_n(simulation.data().ctrl, nu, controls.begin() + i * nu);
  }
  return controls;
}

// Baseline: mj_step replaying the recorded torques, so it simulates the same motion as the
// controlled run without computing any control.
double bare_mj_step(const model::Scene& scene, const std::vector<mjtNum>& controls, long steps) {
  auto data = model::make_data(*scene.model);
  mj_resetDataKeyframe(scene.model.get(), data.get(), model::find_keyframe(*scene.model, "home"));
  mj_forward(scene.model.get(), data.get());
  const int nu = scene.model->nu;
  const auto start = Clock::now();
  for (long i = 0; i < steps; ++i) {
    std::copy_n(controls.begin() + i * nu, nu, data->ctrl);
    mj_step(scene.model.get(), data.get());
  }
  return steps / seconds_since(start);
}

double simulation_steps(const model::ScenePtr& scene, long steps) {
  sim::Simulation simulation(scene);
  const auto start = Clock::now();
  for (long i = 0; i < steps; ++i) simulation.step();
  return steps / seconds_since(start);
}

double loop_steps(const model::ScenePtr& scene, double seconds) {
  sim::SimLoop loop(scene, {std::nullopt, false});
  loop.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto first = loop.latest();
  const auto start = Clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  const auto last = loop.latest();
  const double wall = seconds_since(start);
  loop.stop();
  return (last->step - first->step) / wall;
}

double loop_rtf(const model::ScenePtr& scene, double seconds) {
  sim::SimLoop loop(scene, {1.0, false});
  loop.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto first = loop.latest();
  const auto start = Clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  const auto last = loop.latest();
  const double wall = seconds_since(start);
  loop.stop();
  return (last->sim_time - first->sim_time) / wall;
}

}  // namespace

int main(int argc, char** argv) {
  model::install_mujoco_handlers();
  const char* scene_name = argc > 1 ? argv[1] : "empty";
  const double seconds = argc > 2 ? std::atof(argv[2]) : 3.0;
  const auto scene = model::load_scene(scene_name, PORTHOS_MJCF_DIR);
  const double dt = scene->model->opt.timestep;
  std::printf("scene %s, timestep %.4f s, nq %d, nv %d, ngeom %d\n", scene_name, dt,
              scene->model->nq, scene->model->nv, scene->model->ngeom);

  const long steps = static_cast<long>(seconds * 40000);
  const auto controls = record_controls(scene, steps);
  // All three measured the same way: interleaved, three rounds, the best of each (the machine's
  // noise only ever slows a run down).
  double bare = 0.0;
  double controlled = 0.0;
  double loop = 0.0;
  for (int round = 0; round < 3; ++round) {
    bare = std::max(bare, bare_mj_step(*scene, controls, steps));
    controlled = std::max(controlled, simulation_steps(scene, steps));
    loop = std::max(loop, loop_steps(scene, seconds));
  }
  std::printf("bare mj_step                 %9.0f steps/s  (%6.1fx real time)\n", bare, bare * dt);
  std::printf("Simulation::step (controls)  %9.0f steps/s  ratio %.3f\n", controlled,
              controlled / bare);
  std::printf("SimLoop at rtf max           %9.0f steps/s  ratio %.3f\n", loop, loop / bare);
  const double rtf = loop_rtf(scene, seconds);
  std::printf("SimLoop at rtf 1: measured real-time factor %.4f\n", rtf);
  return 0;
}
