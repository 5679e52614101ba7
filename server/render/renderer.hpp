#pragma once
// Off-screen rendering of a simulation snapshot with MuJoCo's renderer on OSMesa.
//
// Thread ownership: a Renderer (its OSMesa context, mjrContext, mjvScene and its own mjData, a copy
// of the snapshot's state) belongs to the thread that created it; the render thread in the server.

#include <memory>

#include <mujoco/mujoco.h>

#include "model/mujoco_ptr.hpp"
#include "model/scene.hpp"
#include "render/frame.hpp"
#include "render/osmesa_context.hpp"
#include "sim/snapshot.hpp"

namespace porthos::render {

class Renderer {
 public:
  explicit Renderer(model::ScenePtr scene);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders the state of `state` (its qpos/qvel on its scene's model). Throws std::runtime_error
  // when OpenGL reports an error; the context is rebuilt before the next render.
  Frame render(const sim::StateSnapshot& state, const RenderRequest& request);

  int max_width() const { return max_width_; }
  int max_height() const { return max_height_; }
  // Sets the state without rendering (self-filtering needs the robot's geometry at that time).
  const mjData& pose(const sim::StateSnapshot& state);

  // Drops the GL context as a lost context would (tests of the recovery path).
  void lose_context();
  int context_rebuilds() const { return rebuilds_; }

 private:
  void build(model::ScenePtr scene);
  void release();
  void ensure_ready(const model::ScenePtr& scene);

  model::ScenePtr scene_;
  std::unique_ptr<OsMesaContext> gl_;
  model::DataPtr data_;
  mjvScene vscene_{};
  mjrContext context_{};
  mjvOption option_{};
  bool ready_ = false;
  // Depth-only renders draw in segmentation mode (no lighting or textures), unless the model
  // has something translucent: segmentation draws it opaque, which changes the depth.
  bool flat_depth_ = false;
  int rebuilds_ = 0;
  int max_width_ = 0;
  int max_height_ = 0;
};

}  // namespace porthos::render
