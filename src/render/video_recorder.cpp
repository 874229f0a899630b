#include "quadarm/render/video_recorder.h"

#include <unistd.h>

#include <filesystem>

#include "quadarm/app/input_error.h"
#include "quadarm/model/input_file.h"
#include "quadarm/render/egl_context.h"
#include "quadarm/render/ffmpeg_encoder.h"
#include "quadarm/render/render_error.h"
#include "quadarm/render/scene_renderer.h"

namespace quadarm::render {
namespace fs = std::filesystem;
namespace {

// Frame k shows the first control period that ends after k / fps; the slack keeps round-off in
// the simulated clock from adding or dropping a frame at the end of a run.
constexpr double kFrameSlack_s = 1e-9;

void checkWritable(const std::string& path) {
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (target.extension() != ".mp4") {
    throw app::InputError("--video '" + path + "': expected a file name ending in .mp4, found '" +
                          target.extension().string() + "'");
  }
  // Non-throwing status: a path the system cannot resolve (too long, a symlink loop) is bad
  // input, reported like any other.
  std::error_code error;
  const fs::file_status dir_status = fs::status(dir, error);
  if (!fs::is_directory(dir_status)) {
    const bool unresolvable = error && dir_status.type() != fs::file_type::not_found;
    throw app::InputError("--video '" + path + "': expected an existing directory '" +
                          dir.string() + "', found " +
                          (unresolvable ? error.message() : std::string("none")));
  }
  const fs::file_status status = fs::status(target, error);
  if (status.type() != fs::file_type::not_found) {
    if (const auto problem = model::notARegularFile(path)) {
      throw app::InputError("--video '" + path +
                            "': expected a regular file or a new file name, found " + *problem);
    }
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    throw app::InputError("--video '" + path + "': cannot write in '" + dir.string() + "'");
  }
}

Eigen::Vector3d trunkPosition(const sim::Simulation& sim) {
  const mjtNum* q = sim.mjdata().qpos;  // the free joint's position comes first
  return {q[0], q[1], q[2]};
}

}  // namespace

VideoRecorder::VideoRecorder(const std::string& path, const VideoSettings& settings)
    : path_(path), settings_(settings), camera_(settings.camera) {
  checkWritable(path);
  if (settings_.fps <= 0 || settings_.multisamples < 0) {
    throw app::InputError("--video: expected a frame rate > 0 and multisamples >= 0, found " +
                          std::to_string(settings_.fps) + " fps, " +
                          std::to_string(settings_.multisamples) + " samples");
  }
  if (!onPath("ffmpeg")) {
    throw RenderError("--video '" + path +
                      "': needs ffmpeg on PATH, found none (install the Debian package ffmpeg)");
  }
  gl_ = std::make_unique<EglContext>();
  temp_path_ = path + ".partial-" + std::to_string(::getpid());
}

VideoRecorder::~VideoRecorder() {
  if (committed_) return;
  encoder_.reset();  // kills ffmpeg if it still runs
  std::error_code ignored;
  fs::remove(temp_path_, ignored);
}

void VideoRecorder::onStart(const sim::Simulation& sim, const control::Controller&) {
  gl_->makeCurrent();
  renderer_ = std::make_unique<SceneRenderer>(sim.mjmodel(), Framebuffer::Offscreen,
                                              settings_.multisamples);
  const mjrRect vp = renderer_->offscreenViewport();
  encoder_ = std::make_unique<FfmpegEncoder>(temp_path_, vp.width, vp.height, settings_.fps);
  camera_.reset(trunkPosition(sim));
  last_frame_time_s_ = sim.time_s();
  frames_ = 0;
}

void VideoRecorder::onControlPeriod(const sim::Simulation& sim,
                                    const control::Controller& controller) {
  while (static_cast<double>(frames_) / settings_.fps < sim.time_s() - kFrameSlack_s) {
    renderFrame(sim, controller);
  }
}

void VideoRecorder::renderFrame(const sim::Simulation& sim, const control::Controller& controller) {
  camera_.update(trunkPosition(sim), sim.time_s() - last_frame_time_s_);
  last_frame_time_s_ = sim.time_s();
  const Eigen::Vector3d trunk = trunkPosition(sim);
  MarkerSources markers;
  markers.tracking = controller.tracking();
  markers.ground_z_m = sim.terrainHeightBelow(trunk);
  const mjrRect vp = renderer_->offscreenViewport();
  renderer_->render(sim.mjdata(), camera_.camera(), markers, vp);
  renderer_->readPixels(vp, rgb_);
  encoder_->write(rgb_.data());
  ++frames_;
}

void VideoRecorder::onEnd(const sim::Simulation&) {
  if (!encoder_) throw RenderError("--video '" + path_ + "': the run ended before it started");
  encoder_->finish();
  encoder_.reset();
  std::error_code error;
  fs::rename(temp_path_, path_, error);
  if (error) {
    throw app::InputError("--video '" + path_ + "': expected the file to be written, found " +
                          error.message());
  }
  committed_ = true;
}

}  // namespace quadarm::render
