#include "render/renderer.hpp"

#include <GL/gl.h>

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include <spdlog/spdlog.h>

namespace porthos::render {

namespace {

constexpr int kMaxGeoms = 4000;

// Anything drawn with alpha below 1: geoms, sites, materials, tendons, skins.
bool has_translucent(const mjModel& m) {
  const auto any = [](const float* rgba, int n) {
    for (int i = 0; i < n; ++i) {
      if (rgba[4 * i + 3] < 1.0f) return true;
    }
    return false;
  };
  return any(m.geom_rgba, m.ngeom) || any(m.site_rgba, m.nsite) || any(m.mat_rgba, m.nmat) ||
         any(m.tendon_rgba, m.ntendon) || any(m.skin_rgba, m.nskin);
}

}  // namespace

Renderer::Renderer(model::ScenePtr scene) { build(std::move(scene)); }

Renderer::~Renderer() { release(); }

void Renderer::build(model::ScenePtr scene) {
  scene_ = std::move(scene);
  const mjModel* model = scene_->model.get();
  flat_depth_ = !has_translucent(*model);
  if (!gl_) gl_ = std::make_unique<OsMesaContext>();
  gl_->make_current();
  data_ = model::make_data(*model);
  mjv_defaultOption(&option_);
  mjv_defaultScene(&vscene_);
  mjv_makeScene(model, &vscene_, kMaxGeoms);
  // Fast settings for a software renderer: no shadows, reflections, skybox or fog
  // (offsamples=0 and shadowsize=0 are set in the model).
  vscene_.flags[mjRND_SHADOW] = 0;
  vscene_.flags[mjRND_REFLECTION] = 0;
  vscene_.flags[mjRND_SKYBOX] = 0;
  vscene_.flags[mjRND_FOG] = 0;
  vscene_.flags[mjRND_HAZE] = 0;
  mjr_defaultContext(&context_);
  mjr_makeContext(model, &context_, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN) {
    throw std::runtime_error("MuJoCo: the off-screen framebuffer is not available");
  }
  max_width_ = context_.offWidth;
  max_height_ = context_.offHeight;
  ready_ = true;
}

void Renderer::release() {
  if (!ready_) return;
  mjr_freeContext(&context_);
  mjv_freeScene(&vscene_);
  ready_ = false;
}

void Renderer::lose_context() {
  release();
  gl_.reset();
}

void Renderer::ensure_ready(const model::ScenePtr& scene) {
  if (ready_ && scene == scene_) return;
  if (ready_) release();
  if (!gl_) ++rebuilds_;
  build(scene ? scene : scene_);
}

const mjData& Renderer::pose(const sim::StateSnapshot& state) {
  ensure_ready(state.scene);
  const mjModel* model = scene_->model.get();
  mjData* data = data_.get();
  if (static_cast<int>(state.qpos.size()) != model->nq) {
    throw std::runtime_error("snapshot does not match the renderer's model");
  }
  std::copy(state.qpos.begin(), state.qpos.end(), data->qpos);
  std::copy(state.qvel.begin(), state.qvel.end(), data->qvel);
  data->time = state.sim_time;
  mj_kinematics(model, data);
  mj_camlight(model, data);
  return *data;
}

namespace {

mjvCamera camera_for(const CameraView& view) {
  mjvCamera camera;
  mjv_defaultCamera(&camera);
  if (view.camera_id >= 0) {
    camera.type = mjCAMERA_FIXED;
    camera.fixedcamid = view.camera_id;
  } else {
    camera.type = mjCAMERA_FREE;
    for (int k = 0; k < 3; ++k) camera.lookat[k] = view.lookat[k];
    camera.distance = view.distance;
    camera.azimuth = view.azimuth;
    camera.elevation = view.elevation;
  }
  return camera;
}

// The GL camera MuJoCo used, as the frame's pinhole model and pose. Without stereo it renders
// from the average of its two eye cameras (each offset by half the inter-pupillary distance).
void set_geometry(Frame& frame, const mjvScene& scene) {
  const mjvGLCamera gl = mjv_averageCamera(&scene.camera[0], &scene.camera[1]);
  frame.near = gl.frustum_near;
  frame.far = gl.frustum_far;
  const double tan_half_v = (gl.frustum_top - gl.frustum_bottom) / (2.0 * frame.near);
  frame.intrinsics.fy = frame.height / (2.0 * tan_half_v);
  frame.intrinsics.fx = frame.intrinsics.fy;
  frame.intrinsics.cx = frame.width / 2.0;
  frame.intrinsics.cy = frame.height / 2.0 + (gl.frustum_top + gl.frustum_bottom) / 2.0 /
                                                 frame.near * frame.intrinsics.fy;
  const double f[3] = {gl.forward[0], gl.forward[1], gl.forward[2]};
  const double u[3] = {gl.up[0], gl.up[1], gl.up[2]};
  const double r[3] = {f[1] * u[2] - f[2] * u[1], f[2] * u[0] - f[0] * u[2],
                       f[0] * u[1] - f[1] * u[0]};
  for (int k = 0; k < 3; ++k) {
    frame.camera.position[k] = gl.pos[k];
    frame.camera.rotation[3 * k + 0] = r[k];   // x: right
    frame.camera.rotation[3 * k + 1] = -u[k];  // y: down
    frame.camera.rotation[3 * k + 2] = f[k];   // z: forward
  }
}

// Rows flipped (OpenGL reads bottom-up) and depth made metric along the optical axis.
void store_pixels(Frame& frame, const std::vector<std::uint8_t>& rgb,
                  const std::vector<float>& depth) {
  const int w = frame.width;
  const int h = frame.height;
  const std::size_t pixels = static_cast<std::size_t>(w) * h;
  if (!rgb.empty()) {
    frame.rgb.resize(pixels * 3);
    for (int y = 0; y < h; ++y) {
      std::copy_n(rgb.data() + static_cast<std::size_t>(h - 1 - y) * w * 3, w * 3,
                  frame.rgb.data() + static_cast<std::size_t>(y) * w * 3);
    }
  }
  if (!depth.empty()) {
    frame.depth.resize(pixels);
    const double ratio = 1.0 - frame.near / frame.far;
    for (int y = 0; y < h; ++y) {
      const float* in = depth.data() + static_cast<std::size_t>(h - 1 - y) * w;
      float* out = frame.depth.data() + static_cast<std::size_t>(y) * w;
      for (int x = 0; x < w; ++x) {
        const double d = in[x];
        out[x] = d >= 1.0 ? 0.0f : static_cast<float>(frame.near / (1.0 - d * ratio));
      }
    }
  }
}

}  // namespace

Frame Renderer::render(const sim::StateSnapshot& state, const RenderRequest& request) {
  const auto start = std::chrono::steady_clock::now();
  pose(state);
  if (request.width < 1 || request.height < 1 || request.width > max_width_ ||
      request.height > max_height_) {
    throw std::invalid_argument("image size outside the off-screen buffer");
  }
  mjvCamera camera = camera_for(request.view);
  gl_->make_current();
  mjv_updateScene(scene_->model.get(), data_.get(), &option_, nullptr, &camera, mjCAT_ALL,
                  &vscene_);
  const mjrRect viewport{0, 0, request.width, request.height};
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  // Depth alone: segmentation mode draws flat colours, without lighting or textures, which on
  // llvmpipe are most of a frame's time. The depth buffer is the same (flat_depth_).
  vscene_.flags[mjRND_SEGMENT] = !request.rgb && flat_depth_ ? 1 : 0;
  mjr_render(viewport, &vscene_, &context_);
  vscene_.flags[mjRND_SEGMENT] = 0;
  const std::size_t pixels = static_cast<std::size_t>(request.width) * request.height;
  std::vector<std::uint8_t> rgb(request.rgb ? pixels * 3 : 0);
  std::vector<float> depth(request.depth ? pixels : 0);
  mjr_readPixels(request.rgb ? rgb.data() : nullptr, request.depth ? depth.data() : nullptr,
                 viewport, &context_);
  if (const GLenum error = glGetError(); error != GL_NO_ERROR) {
    lose_context();  // rebuilt on the next render
    throw std::runtime_error("OpenGL error " + std::to_string(error) + " while rendering");
  }
  Frame frame;
  frame.width = request.width;
  frame.height = request.height;
  frame.sim_time = state.sim_time;
  frame.step = state.step;
  set_geometry(frame, vscene_);
  store_pixels(frame, rgb, depth);
  frame.render_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return frame;
}

}  // namespace porthos::render
