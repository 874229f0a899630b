#pragma once
// A headless OpenGL context: EGL on Mesa's surfaceless platform, which renders with the software
// rasteriser (llvmpipe) and needs no X server, no GPU and no window, so videos render in CI as
// root with no display. MuJoCo then draws into its own offscreen framebuffer (mjFB_OFFSCREEN),
// sized by the model's <visual><global offwidth offheight>.
#include <EGL/egl.h>

namespace quadarm::render {

class EglContext {
 public:
  // Initialises EGL, creates a desktop-OpenGL context and makes it current on this thread.
  // Throws RenderError naming the EGL call that failed and its error code.
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  void makeCurrent();  // again, e.g. after another context was used on this thread

 private:
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

}  // namespace quadarm::render
