#include "quadarm/render/scene_renderer.h"

#include <cstring>

namespace quadarm::render {
namespace {

// Room for the model's own geoms plus the markers.
constexpr int kMaxSceneGeoms = 2000;

model::MjModelPtr copyWithSamples(const mjModel& model, int samples) {
  if (samples < 0) return nullptr;
  model::MjModelPtr copy(mj_copyModel(nullptr, &model));
  copy->vis.quality.offsamples = samples;
  return copy;
}

}  // namespace

SceneRenderer::SceneRenderer(const mjModel& model, Framebuffer target, int offscreen_samples)
    : model_copy_(copyWithSamples(model, offscreen_samples)),
      model_(model_copy_ ? *model_copy_ : model),
      data_copy_(model::makeData(&model_)) {
  mjv_defaultOption(&option_);
  mjv_defaultScene(&scene_);
  mjr_defaultContext(&context_);
  mjv_makeScene(&model_, &scene_, kMaxSceneGeoms);
  mjr_makeContext(&model_, &context_, mjFONTSCALE_150);
  mjr_setBuffer(target == Framebuffer::Offscreen ? mjFB_OFFSCREEN : mjFB_WINDOW, &context_);
}

SceneRenderer::~SceneRenderer() {
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
}

void SceneRenderer::render(const mjData& data, mjvCamera& camera, const MarkerSources& markers,
                           const mjrRect& viewport) {
  // mjv_updateScene takes a mutable mjData (it uses its scratch stack); the copy keeps the
  // simulation's own data untouched. mj_copyData reuses the copy's buffers: no allocation.
  mj_copyData(data_copy_.get(), &model_, &data);
  mjv_updateScene(&model_, data_copy_.get(), &option_, nullptr, &camera, mjCAT_ALL, &scene_);
  addMarkers(model_, *data_copy_, markers, scene_);
  mjr_render(viewport, &scene_, &context_);
}

void SceneRenderer::readPixels(const mjrRect& viewport, std::vector<unsigned char>& rgb) const {
  const std::size_t row_bytes = 3 * static_cast<std::size_t>(viewport.width);
  const std::size_t bytes = row_bytes * viewport.height;
  bottom_up_.resize(bytes);
  rgb.resize(bytes);
  mjr_readPixels(bottom_up_.data(), nullptr, viewport, &context_);
  // OpenGL's rows start at the bottom of the image; images and video frames start at the top.
  for (int r = 0; r < viewport.height; ++r) {
    std::memcpy(rgb.data() + r * row_bytes,
                bottom_up_.data() + (viewport.height - 1 - r) * row_bytes, row_bytes);
  }
}

}  // namespace quadarm::render
