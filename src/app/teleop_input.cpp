#include "quadarm/app/teleop_input.h"

#include <fcntl.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>

namespace quadarm::app {
namespace {

int index(TeleopKey key) {
  return static_cast<int>(key);
}

// A raw axis value (-32767 .. 32767) as a deflection in [-1, 1], zero inside the dead zone and
// rising continuously from its edge.
double deflection(int raw) {
  const double x = std::clamp(static_cast<double>(raw) / gamepad::kAxisFullScale, -1.0, 1.0);
  const double magnitude = std::abs(x);
  if (magnitude <= kStickDeadzone) return 0.0;
  return std::copysign((magnitude - kStickDeadzone) / (1.0 - kStickDeadzone), x);
}

constexpr auto kRetryPeriod = std::chrono::seconds(1);

}  // namespace

TeleopInput::TeleopInput(control::Mode initial_mode, const TeleopSpeeds& speeds) : speeds_(speeds) {
  command_.mode = initial_mode;
}

void TeleopInput::onKey(TeleopKey key, bool pressed) {
  held_[index(key)] = pressed;
  if (pressed) {
    engaged_ = true;
    switch (key) {
      case TeleopKey::Digit1:
        command_.mode = control::Mode::Stand;
        break;
      case TeleopKey::Digit2:
        command_.mode = control::Mode::Manipulation;
        break;
      case TeleopKey::Digit3:
        command_.mode = control::Mode::LocoManipulation;
        break;
      case TeleopKey::Minus:
        speed_scale_ = std::max(kMinSpeedScale, speed_scale_ / 2.0);
        break;
      case TeleopKey::Equal:
        speed_scale_ = std::min(kMaxSpeedScale, speed_scale_ * 2.0);
        break;
      default:
        break;
    }
  }
  update();
}

void TeleopInput::onJoystick(const js_event& event) {
  const bool initial = (event.type & JS_EVENT_INIT) != 0;
  const int type = event.type & ~JS_EVENT_INIT;
  if (type == JS_EVENT_AXIS) {
    if (event.number >= kNumAxes) return;
    axis_[event.number] = deflection(event.value);
    if (!initial && axis_[event.number] != 0.0) engaged_ = true;
  } else if (type == JS_EVENT_BUTTON) {
    const bool down = event.value != 0;
    if (event.number == gamepad::kButtonLB) lb_ = down;
    if (event.number == gamepad::kButtonRB) rb_ = down;
    // A button held while the device is opened reports as an initial event: never a mode switch.
    if (down && !initial) {
      engaged_ = true;
      if (event.number == gamepad::kButtonA) command_.mode = control::Mode::Manipulation;
      if (event.number == gamepad::kButtonB) command_.mode = control::Mode::Stand;
      if (event.number == gamepad::kButtonY) command_.mode = control::Mode::LocoManipulation;
    }
  }
  update();
}

void TeleopInput::releaseAll() {
  held_.fill(false);
  releaseGamepad();
}

void TeleopInput::releaseGamepad() {
  axis_.fill(0.0);
  lb_ = false;
  rb_ = false;
  update();
}

void TeleopInput::setMode(control::Mode mode) {
  command_.mode = mode;
}

void TeleopInput::update() {
  const auto key = [this](TeleopKey k) { return held_[index(k)] ? 1.0 : 0.0; };
  const auto keys = [&](TeleopKey plus, TeleopKey minus) { return key(plus) - key(minus); };
  const bool shift = held_[index(TeleopKey::Shift)];

  const Eigen::Vector3d key_base(keys(TeleopKey::W, TeleopKey::S), keys(TeleopKey::A, TeleopKey::D),
                                 keys(TeleopKey::Q, TeleopKey::E));
  const Eigen::Vector3d key_ee(keys(TeleopKey::I, TeleopKey::K), keys(TeleopKey::J, TeleopKey::L),
                               keys(TeleopKey::U, TeleopKey::O));

  // The joystick API's y axes point down and its x axes right; the mapping wants up and left.
  const double left_up = -axis_[gamepad::kAxisLeftY];
  const double left_left = -axis_[gamepad::kAxisLeftX];
  const double right_up = -axis_[gamepad::kAxisRightY];
  const double right_left = -axis_[gamepad::kAxisRightX];
  const Eigen::Vector3d pad_ee(left_up, left_left, right_up);
  const Eigen::Vector3d pad_base(left_up, left_left, right_left);

  Eigen::Vector3d linear = shift ? Eigen::Vector3d::Zero() : key_ee;
  Eigen::Vector3d angular = shift ? key_ee : Eigen::Vector3d::Zero();
  Eigen::Vector3d base = key_base;
  if (rb_) {
    angular += pad_ee;
  } else if (lb_) {
    linear += pad_ee;
  } else {
    base += pad_base;
  }
  // A key and a stick pushed the same way give full speed, not double.
  const auto unit = [](const Eigen::Vector3d& v) { return v.cwiseMax(-1.0).cwiseMin(1.0); };
  const double s = speed_scale_;
  command_.ee_twist.head<3>() = unit(linear) * speeds_.ee_linear_m_s * s;
  command_.ee_twist.tail<3>() = unit(angular) * speeds_.ee_angular_rad_s * s;
  const Eigen::Vector3d b = unit(base);
  command_.base_velocity = Eigen::Vector3d(
      std::clamp(b.x() * speeds_.base_vx_m_s * s, speeds_.base_vx_min_m_s, speeds_.base_vx_max_m_s),
      std::clamp(b.y() * speeds_.base_vy_m_s * s, -speeds_.base_vy_max_m_s,
                 speeds_.base_vy_max_m_s),
      std::clamp(b.z() * speeds_.base_yaw_rate_rad_s * s, -speeds_.base_yaw_rate_max_rad_s,
                 speeds_.base_yaw_rate_max_rad_s));
}

JoystickDevice::JoystickDevice(std::string path) : path_(std::move(path)) {}

JoystickDevice::~JoystickDevice() {
  close();
}

void JoystickDevice::tryOpen() {
  const auto now = std::chrono::steady_clock::now();
  if (tried_ && now - last_try_ < kRetryPeriod) return;
  tried_ = true;
  last_try_ = now;
  fd_ = ::open(path_.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) return;
  char name[128] = {};
  name_ = ::ioctl(fd_, JSIOCGNAME(sizeof(name) - 1), name) >= 0 ? std::string(name) : path_;
}

void JoystickDevice::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool JoystickDevice::poll(TeleopInput& input) {
  if (fd_ < 0) tryOpen();
  if (fd_ < 0) return false;
  js_event event{};
  for (;;) {
    const ssize_t n = ::read(fd_, &event, sizeof(event));
    if (n == static_cast<ssize_t>(sizeof(event))) {
      input.onJoystick(event);
      continue;
    }
    // A device with no new event says EAGAIN; a file of recorded events ends (n == 0). Anything
    // else (ENODEV: unplugged) closes the device; the sticks fall back to the centre.
    if (n == 0 || (n < 0 && (errno == EAGAIN || errno == EINTR))) return true;
    close();
    input.releaseGamepad();
    return false;
  }
}

}  // namespace quadarm::app
