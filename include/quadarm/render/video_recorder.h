#pragma once
// Records a run as an MP4 video: a RunObserver that renders the simulation offscreen (headless
// EGL) with a camera that follows the robot, at a fixed rate of simulated time, and streams the
// frames to ffmpeg (H.264). The file appears under its name only when the run completes; a run
// that throws leaves nothing behind.
#include <memory>
#include <string>
#include <vector>

#include "quadarm/app/run.h"
#include "quadarm/render/follow_camera.h"

namespace quadarm::render {

class EglContext;
class FfmpegEncoder;
class SceneRenderer;

struct VideoSettings {
  int fps = 30;  // frames per second of simulated time (and of playback)
  // Multisample anti-aliasing of the offscreen buffer, in place of the model's. Off by default:
  // with Mesa's software rasteriser 4x MSAA makes a 1280 x 720 frame six times slower (0.41 s
  // instead of 0.07 s on two cores), and H.264 at this size softens the edges anyway.
  int multisamples = 0;
  FollowCameraSettings camera;
};

class VideoRecorder : public app::RunObserver {
 public:
  // Checks everything that can be checked before a run: throws app::InputError when `path` cannot
  // be written or does not end in .mp4, RenderError when there is no offscreen OpenGL or no
  // ffmpeg. The frame size is the scene's offscreen buffer (<visual><global offwidth offheight>).
  explicit VideoRecorder(const std::string& path, const VideoSettings& settings = {});
  ~VideoRecorder() override;

  void onStart(const sim::Simulation& sim, const control::Controller& controller) override;
  void onControlPeriod(const sim::Simulation& sim, const control::Controller& controller) override;
  void onEnd(const sim::Simulation& sim) override;

  long framesWritten() const { return frames_; }

 private:
  void renderFrame(const sim::Simulation& sim, const control::Controller& controller);

  std::string path_;
  std::string temp_path_;
  VideoSettings settings_;
  std::unique_ptr<EglContext> gl_;
  std::unique_ptr<SceneRenderer> renderer_;
  std::unique_ptr<FfmpegEncoder> encoder_;
  FollowCamera camera_;
  std::vector<unsigned char> rgb_;
  long frames_ = 0;
  double last_frame_time_s_ = 0.0;
  bool committed_ = false;
};

}  // namespace quadarm::render
