#include "quadarm/render/ffmpeg_encoder.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <vector>

#include "quadarm/render/render_error.h"

extern char** environ;

namespace quadarm::render {
namespace {

// x264's "veryfast" preset keeps encoding well ahead of the software rasteriser on two cores;
// CRF 23 is its default quality.
const char* const kPreset = "veryfast";
const char* const kCrf = "23";

int waitFor(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

}  // namespace

bool onPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  std::istringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + name;
    struct stat st {};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
        ::access(candidate.c_str(), X_OK) == 0) {
      return true;
    }
  }
  return false;
}

FfmpegEncoder::FfmpegEncoder(const std::string& output_path, int width, int height, int fps)
    : width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width % 2 != 0 || height % 2 != 0 || fps <= 0) {
    throw RenderError("video '" + output_path +
                      "': expected an even frame size and fps > 0, found " + std::to_string(width) +
                      " x " + std::to_string(height) + " at " + std::to_string(fps) + " fps");
  }
  // A socket pair rather than a pipe: send(MSG_NOSIGNAL) reports a dead ffmpeg as EPIPE instead
  // of raising SIGPIPE, which would kill the whole process. ffmpeg reads it as any stdin.
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) {
    throw RenderError(std::string("video: socketpair failed: ") + std::strerror(errno));
  }
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  const std::string rate = std::to_string(fps);
  const std::vector<std::string> args = {
      "ffmpeg",   "-hide_banner", "-loglevel",  "error",   "-nostats", "-y",       "-f", "rawvideo",
      "-pix_fmt", "rgb24",        "-s",         size,      "-r",       rate,       "-i", "pipe:0",
      "-an",      "-c:v",         "libx264",    "-preset", kPreset,    "-crf",     kCrf, "-pix_fmt",
      "yuv420p",  "-movflags",    "+faststart", "-f",      "mp4",      output_path};
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDIN_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  const int rc = posix_spawnp(&pid_, "ffmpeg", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  if (rc != 0) {
    ::close(fds[0]);
    pid_ = -1;
    throw RenderError(std::string("video: cannot start ffmpeg: ") + std::strerror(rc) +
                      " (install the Debian package ffmpeg)");
  }
  socket_fd_ = fds[0];
}

FfmpegEncoder::~FfmpegEncoder() {
  if (socket_fd_ >= 0) ::close(socket_fd_);
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    waitFor(pid_);
  }
}

void FfmpegEncoder::write(const unsigned char* rgb) {
  if (socket_fd_ < 0) throw RenderError("video: frame written after the stream was finished");
  std::size_t left = 3u * width_ * height_;
  while (left > 0) {
    const ssize_t n = ::send(socket_fd_, rgb, left, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw RenderError("video: ffmpeg stopped reading frames after " + std::to_string(frames_) +
                        " (" + std::strerror(errno) + "; its own message is above)");
    }
    rgb += n;
    left -= static_cast<std::size_t>(n);
  }
  ++frames_;
}

void FfmpegEncoder::finish() {
  if (socket_fd_ >= 0) {
    ::close(socket_fd_);
    socket_fd_ = -1;
  }
  if (pid_ <= 0) return;
  const int status = waitFor(pid_);
  pid_ = -1;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string how = WIFEXITED(status)
                                ? "exited with status " + std::to_string(WEXITSTATUS(status))
                                : "was killed by signal " + std::to_string(WTERMSIG(status));
    throw RenderError("video: ffmpeg " + how + " (its own message is above)");
  }
}

}  // namespace quadarm::render
