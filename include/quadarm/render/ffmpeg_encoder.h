#pragma once
// ffmpeg as a child process that reads raw RGB frames on its standard input and writes an H.264
// MP4 file. The child is always reaped: finish() waits for it, the destructor of an unfinished
// encoder kills it (the caller removes the partial file).
#include <sys/types.h>

#include <string>

namespace quadarm::render {

class FfmpegEncoder {
 public:
  // Starts `ffmpeg` from PATH writing `output_path` as MP4 whatever its name ends with. Width and
  // height must be even (yuv420p). Throws RenderError when ffmpeg cannot be started.
  FfmpegEncoder(const std::string& output_path, int width, int height, int fps);
  ~FfmpegEncoder();
  FfmpegEncoder(const FfmpegEncoder&) = delete;
  FfmpegEncoder& operator=(const FfmpegEncoder&) = delete;

  // One frame of width * height * 3 bytes, rows from the top. Throws RenderError when ffmpeg has
  // stopped reading (it exited: its own message is on stderr).
  void write(const unsigned char* rgb);
  // Ends the stream and waits for ffmpeg. Throws RenderError when it did not exit with 0.
  void finish();

  long frames() const { return frames_; }

 private:
  int width_;
  int height_;
  int socket_fd_ = -1;  // our end of the frame stream
  pid_t pid_ = -1;
  long frames_ = 0;
};

// True when an executable `name` is in one of PATH's directories.
bool onPath(const std::string& name);

}  // namespace quadarm::render
