#include "quadarm/render/egl_context.h"

#include <EGL/eglext.h>

#include <sstream>
#include <string>

#include "quadarm/render/render_error.h"

namespace quadarm::render {
namespace {

[[noreturn]] void fail(const std::string& call) {
  std::ostringstream msg;
  msg << "offscreen OpenGL: " << call << " failed (EGL error 0x" << std::hex << eglGetError()
      << "); headless rendering needs Mesa's EGL (Debian packages libegl1, libegl-mesa0, "
         "libgl1-mesa-dri)";
  throw RenderError(msg.str());
}

// Mesa's surfaceless platform needs neither a display server nor a GPU; where it is missing
// (another vendor's EGL) the default display is the next best thing.
EGLDisplay openDisplay() {
  const auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_platform_display != nullptr) {
    EGLDisplay d =
        get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (d != EGL_NO_DISPLAY) return d;
  }
  return eglGetDisplay(EGL_DEFAULT_DISPLAY);
}

}  // namespace

EglContext::EglContext() {
  display_ = openDisplay();
  if (display_ == EGL_NO_DISPLAY) fail("eglGetDisplay");
  EGLint major = 0, minor = 0;
  if (eglInitialize(display_, &major, &minor) != EGL_TRUE) fail("eglInitialize");

  // MuJoCo renders into its own framebuffer object and the context is made current without a
  // surface, so any pbuffer-capable config will do (the default, EGL_WINDOW_BIT, matches none on
  // the surfaceless platform); 8-bit colour, depth and stencil are what MuJoCo asks for.
  const EGLint attributes[] = {EGL_RED_SIZE,
                               8,
                               EGL_GREEN_SIZE,
                               8,
                               EGL_BLUE_SIZE,
                               8,
                               EGL_ALPHA_SIZE,
                               8,
                               EGL_DEPTH_SIZE,
                               24,
                               EGL_STENCIL_SIZE,
                               8,
                               EGL_SURFACE_TYPE,
                               EGL_PBUFFER_BIT,
                               EGL_RENDERABLE_TYPE,
                               EGL_OPENGL_BIT,
                               EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (eglChooseConfig(display_, attributes, &config, 1, &count) != EGL_TRUE || count < 1) {
    const EGLint any_gl[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                             EGL_NONE};
    if (eglChooseConfig(display_, any_gl, &config, 1, &count) != EGL_TRUE || count < 1) {
      eglTerminate(display_);
      fail("eglChooseConfig (an OpenGL-renderable config)");
    }
  }
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
    eglTerminate(display_);
    fail("eglBindAPI(EGL_OPENGL_API)");
  }
  context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, nullptr);
  if (context_ == EGL_NO_CONTEXT) {
    eglTerminate(display_);
    fail("eglCreateContext");
  }
  if (eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) != EGL_TRUE) {
    eglDestroyContext(display_, context_);
    eglTerminate(display_);
    fail("eglMakeCurrent (surfaceless)");
  }
}

EglContext::~EglContext() {
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
  eglTerminate(display_);
}

void EglContext::makeCurrent() {
  if (eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) != EGL_TRUE) {
    fail("eglMakeCurrent (surfaceless)");
  }
}

}  // namespace quadarm::render
