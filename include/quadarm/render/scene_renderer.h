#pragma once
// Draws a model's scene (the robot, the terrain, the tracking markers) into the current OpenGL
// context: the part that the offscreen video and the viewer's window share. Owns MuJoCo's
// visual handles (mjvScene, mjrContext) and frees them.
#include <vector>

#include <mujoco/mujoco.h>

#include "quadarm/model/mujoco_handles.h"
#include "quadarm/render/tracking_markers.h"

namespace quadarm::render {

enum class Framebuffer {
  Offscreen,  // MuJoCo's own framebuffer object, sized by the model's offwidth x offheight
  Window,     // the current context's default framebuffer (a GLFW window)
};

class SceneRenderer {
 public:
  // Needs a current OpenGL context (an EglContext or a GLFW window's). `model` must outlive this.
  // `offscreen_samples` >= 0 overrides the model's multisampling of the offscreen buffer
  // (<visual><quality offsamples>); the scene is then drawn from a private copy of the model.
  SceneRenderer(const mjModel& model, Framebuffer target, int offscreen_samples = -1);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // Renders `data` (read only: the scene is built from a private copy) seen by `camera` into
  // `viewport`, with the markers (tracking_markers.h).
  void render(const mjData& data, mjvCamera& camera, const MarkerSources& markers,
              const mjrRect& viewport);

  // The pixels of `viewport` in the target framebuffer, RGB, rows from the top of the image.
  void readPixels(const mjrRect& viewport, std::vector<unsigned char>& rgb) const;

  // The offscreen framebuffer's size (the model's <visual><global offwidth offheight>).
  mjrRect offscreenViewport() const { return {0, 0, context_.offWidth, context_.offHeight}; }

  // For text overlays (mjr_overlay) and mouse camera moves (mjv_moveCamera).
  const mjrContext& context() const { return context_; }
  const mjvScene& scene() const { return scene_; }
  mjvOption& options() { return option_; }

 private:
  model::MjModelPtr model_copy_;  // only with an offscreen_samples override
  const mjModel& model_;
  model::MjDataPtr data_copy_;
  mjvOption option_;
  mjvScene scene_;
  mjrContext context_;
  mutable std::vector<unsigned char> bottom_up_;  // mjr_readPixels' row order, reused
};

}  // namespace quadarm::render
