#pragma once
// A failure of the rendering or video machinery (no OpenGL context, ffmpeg missing or failing):
// not bad input, but something the machine lacks or a tool that broke. The message names the
// step that failed and what it found.
#include <stdexcept>

namespace quadarm::render {

class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace quadarm::render
