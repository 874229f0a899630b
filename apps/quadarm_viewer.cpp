// quadarm-viewer: a window onto a scenario. The simulation runs in real time (or slowed down),
// can be paused, stepped and reset; the operator drives the robot with the keyboard or a gamepad
// (app/teleop_input.h), or lets the scenario's timeline play. The only GUI code of the project.
// Key bindings, the gamepad mapping and running it under Xvfb: docs/viewer.md.
// Exit codes: 0 ok, 2 bad input or no window could be opened (the message says which).
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>

#include "quadarm/app/controller_factory.h"
#include "quadarm/app/input_error.h"
#include "quadarm/app/random_teleop.h"
#include "quadarm/app/scenario.h"
#include "quadarm/app/scenario_setup.h"
#include "quadarm/app/teleop_input.h"
#include "quadarm/app/timeline.h"
#include "quadarm/model/input_file.h"
#include "quadarm/model/robot_model.h"
#include "quadarm/render/follow_camera.h"
#include "quadarm/render/png_writer.h"
#include "quadarm/render/render_error.h"
#include "quadarm/render/scene_renderer.h"
#include "quadarm/sim/simulation.h"

namespace {

namespace fs = std::filesystem;
using quadarm::app::TeleopKey;
using quadarm::control::Mode;

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitInternalError = 3;

// Simulated time the loop may fall behind the wall clock before it gives up catching up (s): on a
// slow machine the simulation then runs slower than real time instead of stalling the window.
constexpr double kMaxCatchUp_s = 0.1;
// Slow motion: the speed is halved or doubled between these (1 = real time).
constexpr double kMinSpeed = 1.0 / 16.0;
constexpr double kMaxSpeed = 1.0;
// Zoom per notch of the mouse wheel, in MuJoCo's relative camera-move units.
constexpr double kScrollZoomStep = 0.05;

std::string g_glfw_error;  // GLFW reports errors through a C callback; the last one, for messages

void onGlfwError(int, const char* description) {
  g_glfw_error = description;
}

// RAII for the GLFW library (glfwInit / glfwTerminate); the window has its own owner below.
class GlfwSession {
 public:
  GlfwSession() {
    glfwSetErrorCallback(onGlfwError);
    if (glfwInit() != GLFW_TRUE) {
      throw quadarm::render::RenderError(
          "cannot open a window: " + g_glfw_error +
          " (no display? run it under Xvfb: xvfb-run -a -s '-screen 0 1280x720x24' "
          "quadarm-viewer SCENARIO; see docs/viewer.md)");
    }
  }
  ~GlfwSession() { glfwTerminate(); }
  GlfwSession(const GlfwSession&) = delete;
  GlfwSession& operator=(const GlfwSession&) = delete;
};

struct WindowDeleter {
  void operator()(GLFWwindow* w) const { glfwDestroyWindow(w); }
};
using WindowPtr = std::unique_ptr<GLFWwindow, WindowDeleter>;

std::optional<TeleopKey> teleopKey(int glfw_key) {
  switch (glfw_key) {
    case GLFW_KEY_W:
      return TeleopKey::W;
    case GLFW_KEY_S:
      return TeleopKey::S;
    case GLFW_KEY_A:
      return TeleopKey::A;
    case GLFW_KEY_D:
      return TeleopKey::D;
    case GLFW_KEY_Q:
      return TeleopKey::Q;
    case GLFW_KEY_E:
      return TeleopKey::E;
    case GLFW_KEY_I:
      return TeleopKey::I;
    case GLFW_KEY_K:
      return TeleopKey::K;
    case GLFW_KEY_J:
      return TeleopKey::J;
    case GLFW_KEY_L:
      return TeleopKey::L;
    case GLFW_KEY_U:
      return TeleopKey::U;
    case GLFW_KEY_O:
      return TeleopKey::O;
    case GLFW_KEY_LEFT_SHIFT:
    case GLFW_KEY_RIGHT_SHIFT:
      return TeleopKey::Shift;
    case GLFW_KEY_1:
    case GLFW_KEY_KP_1:
      return TeleopKey::Digit1;
    case GLFW_KEY_2:
    case GLFW_KEY_KP_2:
      return TeleopKey::Digit2;
    case GLFW_KEY_3:
    case GLFW_KEY_KP_3:
      return TeleopKey::Digit3;
    case GLFW_KEY_MINUS:
    case GLFW_KEY_KP_SUBTRACT:
      return TeleopKey::Minus;
    case GLFW_KEY_EQUAL:
    case GLFW_KEY_KP_ADD:
      return TeleopKey::Equal;
    default:
      return std::nullopt;
  }
}

const char* const kHelpKeys =
    "W S / A D / Q E\nI K / J L / U O\nShift + I K J L U O\n1 2 3\n- =\nSpace\nN\n[ ]\n"
    "Backspace\nF\nF12\nLeft drag / right drag, wheel\nH\nEsc";
const char* const kHelpActions =
    "base vx / vy / yaw rate\nend effector x / y / z\nend effector rotation about x / y / z\n"
    "stand / manipulation / loco-manipulation\nteleop speeds / 2, x 2\npause\n"
    "one control period (paused)\nslower / faster\nreset\ncontact forces\nscreenshot\n"
    "rotate / zoom the camera\nhelp\nquit";

// One run of the scenario in the viewer: the simulation, its controller, and the timeline that
// gives the commands until the operator takes over.
class Session {
 public:
  explicit Session(const quadarm::app::Scenario& scenario)
      : scenario_(scenario),
        robot_(scenario.robot_path),
        sim_(scenario.scene_path, scenario.sim),
        controller_(quadarm::app::makeController(scenario.controller, robot_)),
        q0_(quadarm::app::initialPose(scenario, robot_)),
        events_(quadarm::app::expandTimeline(scenario.timeline, 0)) {
    quadarm::app::addPushes(scenario, events_, sim_);
    reset();
  }

  void reset() {
    sim_.reset(q0_, quadarm::model::VectorV::Zero());
    controller_->reset(sim_.state());
    timeline_.emplace(events_, scenario_.initial_mode);
    command_ = timeline_->at(0.0);
    fell_ = false;
  }

  // One control period, commanded by the operator when `operator_command` is set, else by the
  // timeline. Does nothing once the robot has fallen.
  void step(const quadarm::control::OperatorCommand* operator_command) {
    if (fell_) return;
    const quadarm::control::RobotState state = sim_.state();
    const quadarm::control::OperatorCommand& timeline_command = timeline_->at(state.t_s);
    command_ = operator_command != nullptr ? *operator_command : timeline_command;
    controller_->compute(state, command_, joint_command_);
    fell_ = !sim_.stepControlPeriod(joint_command_);
  }

  Mode timelineMode() const { return timeline_mode_; }
  void noteTimelineMode() { timeline_mode_ = timeline_->at(sim_.time_s()).mode; }
  const quadarm::sim::Simulation& sim() const { return sim_; }
  const quadarm::control::Controller& controller() const { return *controller_; }
  const quadarm::control::OperatorCommand& command() const { return command_; }
  bool fell() const { return fell_; }

 private:
  const quadarm::app::Scenario& scenario_;
  quadarm::model::RobotModel robot_;
  quadarm::sim::Simulation sim_;
  std::unique_ptr<quadarm::control::Controller> controller_;
  quadarm::model::VectorQ q0_;
  std::vector<quadarm::app::TimelineEvent> events_;  // the timeline, random_teleop expanded
  std::optional<quadarm::app::TimelinePlayer> timeline_;
  quadarm::control::OperatorCommand command_;
  quadarm::control::JointCommand joint_command_;
  Mode timeline_mode_ = Mode::Stand;
  bool fell_ = false;
};

struct ViewerOptions {
  int width_px = 1280;
  int height_px = 720;
  long frames = 0;  // 0: until the window is closed
  std::string screenshot_path;
  std::string gamepad_path = "/dev/input/js0";
};

Eigen::Vector3d trunkPosition(const quadarm::sim::Simulation& sim) {
  const mjtNum* q = sim.mjdata().qpos;  // the free joint's position comes first
  return {q[0], q[1], q[2]};
}

class Viewer {
 public:
  Viewer(const quadarm::app::Scenario& scenario, const ViewerOptions& options)
      : options_(options),
        session_(scenario),
        teleop_(scenario.initial_mode),
        gamepad_(options.gamepad_path) {
    glfwWindowHint(GLFW_SAMPLES, 4);
    window_.reset(glfwCreateWindow(options.width_px, options.height_px,
                                   ("quadarm-viewer: " + scenario.name).c_str(), nullptr, nullptr));
    if (!window_) {
      throw quadarm::render::RenderError("cannot open a " + std::to_string(options.width_px) +
                                         " x " + std::to_string(options.height_px) +
                                         " OpenGL window: " + g_glfw_error);
    }
    glfwMakeContextCurrent(window_.get());
    glfwSwapInterval(1);
    renderer_.emplace(session_.sim().mjmodel(), quadarm::render::Framebuffer::Window);
    camera_.reset(trunkPosition(session_.sim()));

    glfwSetWindowUserPointer(window_.get(), this);
    glfwSetKeyCallback(window_.get(), [](GLFWwindow* w, int key, int, int action, int) {
      self(w).onKey(key, action);
    });
    glfwSetWindowFocusCallback(window_.get(), [](GLFWwindow* w, int focused) {
      if (focused == GLFW_FALSE) self(w).teleop_.releaseAll();  // no key stays held
    });
    glfwSetMouseButtonCallback(window_.get(), [](GLFWwindow* w, int, int, int) {
      self(w).left_button_ = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
      self(w).right_button_ = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
    });
    glfwSetCursorPosCallback(window_.get(),
                             [](GLFWwindow* w, double x, double y) { self(w).onCursor(x, y); });
    glfwSetScrollCallback(window_.get(), [](GLFWwindow* w, double, double dy) {
      self(w).moveCamera(mjMOUSE_ZOOM, 0.0, -kScrollZoomStep * dy);
    });
  }

  // The loop: input, simulation up to the wall clock (times the speed), one frame.
  void run() {
    double last_s = glfwGetTime();
    while (glfwWindowShouldClose(window_.get()) == GLFW_FALSE) {
      glfwPollEvents();
      if (!teleop_.engaged()) {
        // Until the operator takes over, a mode switch starts from the timeline's mode.
        session_.noteTimelineMode();
        teleop_.setMode(session_.timelineMode());
      }
      gamepad_.poll(teleop_);
      const double now_s = glfwGetTime();
      advance(now_s - last_s);
      last_s = now_s;
      draw();
      ++frames_;
      const bool last_frame = options_.frames > 0 && frames_ >= options_.frames;
      if (last_frame && !options_.screenshot_path.empty()) screenshot(options_.screenshot_path);
      glfwSwapBuffers(window_.get());
      if (last_frame) break;
    }
  }

  long frames() const { return frames_; }
  double simTime_s() const { return session_.sim().time_s(); }

 private:
  static Viewer& self(GLFWwindow* w) { return *static_cast<Viewer*>(glfwGetWindowUserPointer(w)); }

  void onKey(int key, int action) {
    if (const std::optional<TeleopKey> k = teleopKey(key)) {
      if (action != GLFW_REPEAT) teleop_.onKey(*k, action == GLFW_PRESS);
      return;
    }
    if (action == GLFW_RELEASE) return;
    switch (key) {
      case GLFW_KEY_SPACE:
        paused_ = !paused_;
        break;
      case GLFW_KEY_N:
        if (paused_) ++pending_steps_;
        break;
      case GLFW_KEY_LEFT_BRACKET:
        speed_ = std::max(kMinSpeed, speed_ / 2.0);
        break;
      case GLFW_KEY_RIGHT_BRACKET:
        speed_ = std::min(kMaxSpeed, speed_ * 2.0);
        break;
      case GLFW_KEY_BACKSPACE:
        session_.reset();
        teleop_.releaseAll();
        teleop_.disengage();
        camera_.reset(trunkPosition(session_.sim()));
        sim_debt_s_ = 0.0;
        break;
      case GLFW_KEY_F:
        renderer_->options().flags[mjVIS_CONTACTFORCE] ^= 1;
        break;
      case GLFW_KEY_F12:
        screenshot("quadarm-viewer-" + std::to_string(++screenshots_) + ".png");
        break;
      case GLFW_KEY_H:
      case GLFW_KEY_F1:
        help_ = !help_;
        break;
      case GLFW_KEY_ESCAPE:
        glfwSetWindowShouldClose(window_.get(), GLFW_TRUE);
        break;
      default:
        break;
    }
  }

  void onCursor(double x, double y) {
    const double dx = x - cursor_x_, dy = y - cursor_y_;
    cursor_x_ = x;
    cursor_y_ = y;
    if (left_button_) moveCamera(mjMOUSE_ROTATE_V, dx, dy);
    if (right_button_) moveCamera(mjMOUSE_ZOOM, dx, dy);
  }

  // Mouse moves in pixels; MuJoCo wants them relative to the window height.
  void moveCamera(int action, double dx_px, double dy_px) {
    int width = 0, height = 0;
    glfwGetWindowSize(window_.get(), &width, &height);
    if (height <= 0) return;
    mjv_moveCamera(&session_.sim().mjmodel(), action, dx_px / height, dy_px / height,
                   &renderer_->scene(), &camera_.camera());
  }

  void advance(double wall_dt_s) {
    const double period_s = session_.sim().controlPeriod_s();
    const quadarm::control::OperatorCommand* op = teleop_.engaged() ? &teleop_.command() : nullptr;
    const double t0_s = session_.sim().time_s();
    if (paused_ || session_.fell()) {
      sim_debt_s_ = 0.0;
      for (; pending_steps_ > 0; --pending_steps_) session_.step(op);
    } else {
      sim_debt_s_ = std::min(sim_debt_s_ + wall_dt_s * speed_, kMaxCatchUp_s);
      while (sim_debt_s_ >= period_s && !session_.fell()) {
        session_.step(op);
        sim_debt_s_ -= period_s;
      }
    }
    camera_.update(trunkPosition(session_.sim()), session_.sim().time_s() - t0_s);
  }

  void draw() {
    mjrRect viewport = {0, 0, 0, 0};
    glfwGetFramebufferSize(window_.get(), &viewport.width, &viewport.height);
    const quadarm::sim::Simulation& sim = session_.sim();
    quadarm::render::MarkerSources markers;
    markers.tracking = session_.controller().tracking();
    markers.ground_z_m = sim.terrainHeightBelow(trunkPosition(sim));
    renderer_->render(sim.mjdata(), camera_.camera(), markers, viewport);
    drawStatus(viewport);
  }

  void drawStatus(const mjrRect& viewport) {
    const quadarm::control::OperatorCommand& c =
        teleop_.engaged() ? teleop_.command() : session_.command();
    char speed[64];
    std::snprintf(speed, sizeof(speed), "x%.3g%s", speed_,
                  session_.fell() ? "  (fell: Backspace resets)" : (paused_ ? "  (paused)" : ""));
    // A trotting controller's gait and the CoM's distance from the MPC's reference.
    const quadarm::control::TrackingDiagnostics* tracking = session_.controller().tracking();
    const bool loco = tracking != nullptr && tracking->loco;
    char gait[128] = "";
    if (loco) {
      std::snprintf(gait, sizeof(gait), "\n%s\n%.1f mm", tracking->gait_mode,
                    1e3 * (tracking->com_ref_pos_m - tracking->com_pos_m).head<2>().norm());
    }
    char values[1024];
    std::snprintf(values, sizeof(values),
                  "%.3f s\n%s\n%s\n%s\n%+.3f %+.3f %+.3f\n%+.3f %+.3f %+.3f\n"
                  "%+.3f %+.3f %+.3f\nx%.3g\n%s%s",
                  session_.sim().time_s(), speed,
                  teleop_.engaged() ? "operator (keyboard / gamepad)" : "scenario timeline",
                  quadarm::control::toString(c.mode), c.ee_twist[0], c.ee_twist[1], c.ee_twist[2],
                  c.ee_twist[3], c.ee_twist[4], c.ee_twist[5], c.base_velocity[0],
                  c.base_velocity[1], c.base_velocity[2], teleop_.speedScale(),
                  gamepad_.connected() ? gamepad_.name().c_str() : "none", gait);
    const std::string labels = std::string(
                                   "time\nspeed\ncommands from\nmode\nEE v (m/s)\nEE w (rad/s)\n"
                                   "base vx vy (m/s) yaw (rad/s)\nteleop speed\ngamepad") +
                               (loco ? "\ngait\nCoM to its reference (xy)" : "");
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, labels.c_str(), values,
                &renderer_->context());
    if (help_) {
      mjr_overlay(mjFONT_NORMAL, mjGRID_TOPRIGHT, viewport, kHelpKeys, kHelpActions,
                  &renderer_->context());
    } else {
      mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, viewport, "H", "help", &renderer_->context());
    }
  }

  // The frame just drawn (the back buffer, before the swap) as a PNG.
  void screenshot(const std::string& path) {
    mjrRect viewport = {0, 0, 0, 0};
    glfwGetFramebufferSize(window_.get(), &viewport.width, &viewport.height);
    std::vector<unsigned char> rgb;
    renderer_->readPixels(viewport, rgb);
    quadarm::render::writePng(path, viewport.width, viewport.height, rgb);
  }

  ViewerOptions options_;
  Session session_;
  quadarm::app::TeleopInput teleop_;
  quadarm::app::JoystickDevice gamepad_;
  WindowPtr window_;  // after GlfwSession (in main), before the renderer that uses its context
  std::optional<quadarm::render::SceneRenderer> renderer_;
  quadarm::render::FollowCamera camera_;
  bool paused_ = false;
  bool help_ = false;
  bool left_button_ = false;
  bool right_button_ = false;
  double cursor_x_ = 0.0;
  double cursor_y_ = 0.0;
  double speed_ = 1.0;
  double sim_debt_s_ = 0.0;  // simulated time owed to the wall clock (s)
  int pending_steps_ = 0;
  int screenshots_ = 0;
  long frames_ = 0;
};

void checkScreenshotPath(const std::string& path) {
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (target.extension() != ".png") {
    throw quadarm::app::InputError("--screenshot '" + path +
                                   "': expected a file name ending in .png, found '" +
                                   target.extension().string() + "'");
  }
  if (!fs::is_directory(dir)) {
    throw quadarm::app::InputError("--screenshot '" + path + "': expected an existing directory '" +
                                   dir.string() + "', found none");
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"quadarm-viewer: drive the arm-mounted quadruped of a scenario in a window"};
  std::string scenario_path;
  ViewerOptions options;
  app.add_option("scenario", scenario_path, "Scenario YAML file")->required();
  app.add_option("--frames", options.frames, "Quit after this many frames (0: when closed)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--screenshot", options.screenshot_path,
                 "With --frames: write the last frame here (PNG)");
  app.add_option("--gamepad", options.gamepad_path, "Linux joystick device")->capture_default_str();
  app.add_option("--width", options.width_px, "Window width (pixels)")
      ->check(CLI::Range(64, 8192))
      ->capture_default_str();
  app.add_option("--height", options.height_px, "Window height (pixels)")
      ->check(CLI::Range(64, 8192))
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "quadarm-viewer: " << e.what() << " (see quadarm-viewer --help)\n";
    return kExitBadInput;
  }
  try {
    if (!options.screenshot_path.empty()) {
      if (options.frames == 0) {
        throw quadarm::app::InputError("--screenshot: expected --frames N as well, found none");
      }
      checkScreenshotPath(options.screenshot_path);
    }
    const quadarm::app::Scenario scenario = quadarm::app::loadScenario(scenario_path);
    const GlfwSession glfw;
    Viewer viewer(scenario, options);
    viewer.run();
    if (options.frames > 0) {
      std::cout << "quadarm-viewer: " << viewer.frames() << " frames, simulated "
                << viewer.simTime_s() << " s";
      if (!options.screenshot_path.empty()) std::cout << ", screenshot " << options.screenshot_path;
      std::cout << "\n";
    }
    return kExitOk;
  } catch (const quadarm::app::InputError& e) {
    std::cerr << "quadarm-viewer: " << e.what() << "\n";
  } catch (const quadarm::model::ModelError& e) {
    std::cerr << "quadarm-viewer: " << e.what() << "\n";
  } catch (const quadarm::render::RenderError& e) {
    std::cerr << "quadarm-viewer: " << e.what() << "\n";
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the system refuses (too long, a symlink loop) is bad input, as in quadarm.
    std::cerr << "quadarm-viewer: " << e.path1().string() << ": expected a usable path, found "
              << e.code().message() << "\n";
  } catch (const std::exception& e) {
    // A defect, not bad input: reported in one line with its own exit code, never an abort.
    std::cerr << "quadarm-viewer: internal error: " << quadarm::model::oneLine(e.what()) << "\n";
    return kExitInternalError;
  }
  return kExitBadInput;
}
