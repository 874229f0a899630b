#pragma once
// The operator's keyboard and gamepad as a command source: key events and Linux joystick events
// (struct js_event from /dev/input/js*) in, an OperatorCommand out, the same command a scenario
// timeline gives. No window system here: the viewer translates its window's keys to TeleopKey, and
// tests feed synthetic events. Bindings and the gamepad mapping are documented in docs/viewer.md.
//
// Keyboard (hold a key to move; release stops; the sum of held keys is the command):
//   W / S      base forward / back (+vx / -vx)     I / K   end effector +x / -x (world)
//   A / D      base left / right   (+vy / -vy)     J / L   end effector +y / -y
//   Q / E      base turn left / right (+yaw rate)  U / O   end effector +z / -z
//   Shift + I/K, J/L, U/O   rotate the end effector about world x, y, z instead (+ / -)
//   1 / 2 / 3  mode stand / manipulation / loco-manipulation
//   - / =      halve / double the speeds (x0.25 .. x4); the base's stay within TeleopSpeeds' caps
//
// Gamepad (the Linux joystick API's layout for Xbox-style pads: axes 0/1 left stick x/y, 3/4
// right stick x/y, y positive down; buttons 0 A, 1 B, 3 Y, 4 LB, 5 RB). Stick up and stick left
// are positive. Deflections inside kStickDeadzone of the centre count as zero.
//   no shoulder held   left stick: base vx (up/down), vy (left/right); right stick x: yaw rate
//   LB held            left stick: end effector x (up/down), y (left/right); right stick y: z
//   RB held            as LB, but rotation about world x, y, z (RB wins when both are held)
//   A / B / Y          mode manipulation / stand / loco-manipulation
#include <linux/joystick.h>

#include <array>
#include <chrono>
#include <string>

#include "quadarm/control/operator_command.h"

namespace quadarm::app {

enum class TeleopKey {
  // base velocity
  W,
  S,
  A,
  D,
  Q,
  E,
  // end-effector twist
  I,
  K,
  J,
  L,
  U,
  O,
  Shift,  // held: I K J L U O rotate instead of translate
  // modes
  Digit1,
  Digit2,
  Digit3,
  // speed scale
  Minus,
  Equal,
};
inline constexpr int kNumTeleopKeys = static_cast<int>(TeleopKey::Equal) + 1;

// Full-speed commands at scale 1 (a held key; a stick at full deflection).
struct TeleopSpeeds {
  double ee_linear_m_s = 0.05;
  double ee_angular_rad_s = 0.3;
  double base_vx_m_s = 0.3;
  double base_vy_m_s = 0.15;
  double base_yaw_rate_rad_s = 0.5;
  // The base command stays within these at any speed scale: the speeds the trot is tested at
  // (scenarios/trot_flat.yaml: 0.5 m/s forward, 0.3 back and sideways, 0.6 rad/s turning). The
  // trotting controller limits the command's acceleration, not its speed: at x4 the keys asked
  // for 1.2 m/s forward or 0.6 m/s sideways, and it fell at both.
  double base_vx_max_m_s = 0.5;          // forward
  double base_vx_min_m_s = -0.3;         // backward
  double base_vy_max_m_s = 0.3;          // either way
  double base_yaw_rate_max_rad_s = 0.6;  // either way
};

// Fraction of a stick's travel around the centre that counts as zero (worn sticks rest off zero).
inline constexpr double kStickDeadzone = 0.1;
inline constexpr double kMinSpeedScale = 0.25;
inline constexpr double kMaxSpeedScale = 4.0;

// Joystick API numbers of the mapping above.
namespace gamepad {
inline constexpr int kAxisLeftX = 0;
inline constexpr int kAxisLeftY = 1;
inline constexpr int kAxisRightX = 3;
inline constexpr int kAxisRightY = 4;
inline constexpr int kButtonA = 0;
inline constexpr int kButtonB = 1;
inline constexpr int kButtonY = 3;
inline constexpr int kButtonLB = 4;
inline constexpr int kButtonRB = 5;
inline constexpr int kAxisFullScale = 32767;
}  // namespace gamepad

class TeleopInput {
 public:
  explicit TeleopInput(control::Mode initial_mode = control::Mode::Stand,
                       const TeleopSpeeds& speeds = {});

  // A key went down (pressed) or up. Key repeats may be passed as presses.
  void onKey(TeleopKey key, bool pressed);
  // One event read from a joystick device. Initial-state events (JS_EVENT_INIT) set the sticks
  // but never switch modes.
  void onJoystick(const js_event& event);

  // Forgets held keys and the gamepad's sticks and buttons (focus lost, gamepad unplugged).
  void releaseAll();
  void releaseGamepad();
  void setMode(control::Mode mode);

  const control::OperatorCommand& command() const { return command_; }
  double speedScale() const { return speed_scale_; }
  // True once a binding was used: the viewer hands the robot from the timeline to the operator.
  bool engaged() const { return engaged_; }
  void disengage() { engaged_ = false; }

 private:
  static constexpr int kNumAxes = 8;  // an Xbox pad's: two sticks, two triggers, the d-pad
  void update();

  TeleopSpeeds speeds_;
  double speed_scale_ = 1.0;
  std::array<bool, kNumTeleopKeys> held_{};  // indexed by TeleopKey
  std::array<double, kNumAxes>
      axis_{};  // gamepad axes in [-1, 1] after the dead zone, joystick signs
  bool lb_ = false;
  bool rb_ = false;
  bool engaged_ = false;
  control::OperatorCommand command_;
};

// A Linux joystick device (/dev/input/jsN), read without blocking. Absent or unplugged devices
// are retried at most once a second, so a gamepad may be plugged in while the viewer runs.
class JoystickDevice {
 public:
  explicit JoystickDevice(std::string path);
  ~JoystickDevice();
  JoystickDevice(const JoystickDevice&) = delete;
  JoystickDevice& operator=(const JoystickDevice&) = delete;

  // Feeds all pending events to `input`. Returns whether the device is connected.
  bool poll(TeleopInput& input);
  bool connected() const { return fd_ >= 0; }
  const std::string& path() const { return path_; }
  const std::string& name() const { return name_; }  // the driver's name of the pad

 private:
  void tryOpen();
  void close();

  std::string path_;
  std::string name_;
  int fd_ = -1;
  std::chrono::steady_clock::time_point last_try_{};
  bool tried_ = false;
};

}  // namespace quadarm::app
