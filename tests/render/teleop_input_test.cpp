// The keyboard and gamepad input layer against its documented bindings (teleop_input.h,
// docs/viewer.md): synthetic key and joystick events in, the OperatorCommand out. No window.
#include "quadarm/app/teleop_input.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace {

using quadarm::app::JoystickDevice;
using quadarm::app::TeleopInput;
using quadarm::app::TeleopKey;
using quadarm::app::TeleopSpeeds;
using quadarm::control::Mode;
using quadarm::control::OperatorCommand;
namespace gp = quadarm::app::gamepad;

// Distinct speeds, so a binding that drives the wrong axis shows up as a wrong magnitude too.
TeleopSpeeds testSpeeds() {
  TeleopSpeeds s;
  s.ee_linear_m_s = 0.01;
  s.ee_angular_rad_s = 0.2;
  s.base_vx_m_s = 0.3;
  s.base_vy_m_s = 0.4;
  s.base_yaw_rate_rad_s = 0.5;
  // Caps out of the way (BaseCommandStaysWithinItsCaps tests them).
  s.base_vx_max_m_s = 10.0;
  s.base_vx_min_m_s = -10.0;
  s.base_vy_max_m_s = 10.0;
  s.base_yaw_rate_max_rad_s = 10.0;
  return s;
}

// The 9 command axes in one vector: ee linear (3), ee angular (3), base vx, vy, yaw rate.
Eigen::Matrix<double, 9, 1> axes(const OperatorCommand& c) {
  Eigen::Matrix<double, 9, 1> v;
  v << c.ee_twist, c.base_velocity;
  return v;
}

Eigen::Matrix<double, 9, 1> unitAxis(int index, double value) {
  Eigen::Matrix<double, 9, 1> v = Eigen::Matrix<double, 9, 1>::Zero();
  v[index] = value;
  return v;
}

struct Binding {
  TeleopKey key;
  bool shift;
  int axis;  // index into axes()
  double value;
};

// The table of teleop_input.h, written out with the test speeds.
const std::vector<Binding> kBindings = {
    {TeleopKey::W, false, 6, 0.3},  {TeleopKey::S, false, 6, -0.3},
    {TeleopKey::A, false, 7, 0.4},  {TeleopKey::D, false, 7, -0.4},
    {TeleopKey::Q, false, 8, 0.5},  {TeleopKey::E, false, 8, -0.5},
    {TeleopKey::I, false, 0, 0.01}, {TeleopKey::K, false, 0, -0.01},
    {TeleopKey::J, false, 1, 0.01}, {TeleopKey::L, false, 1, -0.01},
    {TeleopKey::U, false, 2, 0.01}, {TeleopKey::O, false, 2, -0.01},
    {TeleopKey::I, true, 3, 0.2},   {TeleopKey::K, true, 3, -0.2},
    {TeleopKey::J, true, 4, 0.2},   {TeleopKey::L, true, 4, -0.2},
    {TeleopKey::U, true, 5, 0.2},   {TeleopKey::O, true, 5, -0.2},
};

js_event axisEvent(int number, int value, bool initial = false) {
  js_event e{};
  e.type = JS_EVENT_AXIS | (initial ? JS_EVENT_INIT : 0);
  e.number = static_cast<__u8>(number);
  e.value = static_cast<__s16>(value);
  return e;
}

js_event buttonEvent(int number, bool down, bool initial = false) {
  js_event e{};
  e.type = JS_EVENT_BUTTON | (initial ? JS_EVENT_INIT : 0);
  e.number = static_cast<__u8>(number);
  e.value = down ? 1 : 0;
  return e;
}

TEST(TeleopInputTest, StartsStillInTheGivenMode) {
  const TeleopInput input(Mode::Manipulation, testSpeeds());
  EXPECT_EQ(axes(input.command()), (Eigen::Matrix<double, 9, 1>::Zero()));
  EXPECT_EQ(input.command().mode, Mode::Manipulation);
  EXPECT_FALSE(input.engaged());
}

TEST(TeleopInputTest, EachHeldKeyDrivesItsAxisAndReleaseStopsIt) {
  for (const Binding& b : kBindings) {
    TeleopInput input(Mode::Stand, testSpeeds());
    if (b.shift) input.onKey(TeleopKey::Shift, true);
    input.onKey(b.key, true);
    EXPECT_TRUE(axes(input.command()).isApprox(unitAxis(b.axis, b.value)))
        << "key " << static_cast<int>(b.key) << (b.shift ? " with shift" : "") << ": "
        << axes(input.command()).transpose();
    EXPECT_TRUE(input.engaged());
    input.onKey(b.key, false);
    EXPECT_EQ(axes(input.command()), (Eigen::Matrix<double, 9, 1>::Zero()));
  }
}

TEST(TeleopInputTest, HeldKeysAddUpAndOpposingKeysCancel) {
  TeleopInput input(Mode::Stand, testSpeeds());
  input.onKey(TeleopKey::W, true);
  input.onKey(TeleopKey::A, true);
  input.onKey(TeleopKey::I, true);
  EXPECT_TRUE(
      axes(input.command()).isApprox(unitAxis(6, 0.3) + unitAxis(7, 0.4) + unitAxis(0, 0.01)));
  input.onKey(TeleopKey::S, true);
  EXPECT_TRUE(axes(input.command()).isApprox(unitAxis(7, 0.4) + unitAxis(0, 0.01)));
}

TEST(TeleopInputTest, ShiftSwitchesAHeldKeyFromTranslationToRotation) {
  TeleopInput input(Mode::Stand, testSpeeds());
  input.onKey(TeleopKey::U, true);
  EXPECT_TRUE(axes(input.command()).isApprox(unitAxis(2, 0.01)));
  input.onKey(TeleopKey::Shift, true);
  EXPECT_TRUE(axes(input.command()).isApprox(unitAxis(5, 0.2)));
  input.onKey(TeleopKey::Shift, false);
  EXPECT_TRUE(axes(input.command()).isApprox(unitAxis(2, 0.01)));
}

TEST(TeleopInputTest, DigitKeysSwitchModes) {
  TeleopInput input(Mode::Stand, testSpeeds());
  input.onKey(TeleopKey::Digit2, true);
  EXPECT_EQ(input.command().mode, Mode::Manipulation);
  input.onKey(TeleopKey::Digit2, false);
  EXPECT_EQ(input.command().mode, Mode::Manipulation);  // a mode holds after the key is up
  input.onKey(TeleopKey::Digit3, true);
  EXPECT_EQ(input.command().mode, Mode::LocoManipulation);
  input.onKey(TeleopKey::Digit1, true);
  EXPECT_EQ(input.command().mode, Mode::Stand);
}

TEST(TeleopInputTest, SpeedKeysScaleTheCommandWithinBounds) {
  TeleopInput input(Mode::Stand, testSpeeds());
  input.onKey(TeleopKey::W, true);
  input.onKey(TeleopKey::Equal, true);
  EXPECT_DOUBLE_EQ(input.command().base_velocity.x(), 0.6);
  for (int i = 0; i < 10; ++i) input.onKey(TeleopKey::Equal, true);
  EXPECT_DOUBLE_EQ(input.speedScale(), quadarm::app::kMaxSpeedScale);
  EXPECT_DOUBLE_EQ(input.command().base_velocity.x(), 0.3 * quadarm::app::kMaxSpeedScale);
  for (int i = 0; i < 10; ++i) input.onKey(TeleopKey::Minus, true);
  EXPECT_DOUBLE_EQ(input.speedScale(), quadarm::app::kMinSpeedScale);
  EXPECT_DOUBLE_EQ(input.command().base_velocity.x(), 0.3 * quadarm::app::kMinSpeedScale);
}

// The base's caps hold at any speed scale and from keys and sticks alike; the end effector's
// speeds scale on.
TEST(TeleopInputTest, BaseCommandStaysWithinItsCaps) {
  const TeleopSpeeds defaults;
  TeleopInput input(Mode::LocoManipulation);  // the default speeds and caps
  for (int i = 0; i < 10; ++i) input.onKey(TeleopKey::Equal, true);
  ASSERT_DOUBLE_EQ(input.speedScale(), quadarm::app::kMaxSpeedScale);
  input.onKey(TeleopKey::W, true);
  input.onKey(TeleopKey::A, true);
  input.onKey(TeleopKey::Q, true);
  input.onKey(TeleopKey::I, true);
  EXPECT_DOUBLE_EQ(input.command().base_velocity.x(), defaults.base_vx_max_m_s);
  EXPECT_DOUBLE_EQ(input.command().base_velocity.y(), defaults.base_vy_max_m_s);
  EXPECT_DOUBLE_EQ(input.command().base_velocity.z(), defaults.base_yaw_rate_max_rad_s);
  EXPECT_DOUBLE_EQ(input.command().ee_twist[0],
                   defaults.ee_linear_m_s * quadarm::app::kMaxSpeedScale);
  input.releaseAll();
  input.onJoystick(axisEvent(gp::kAxisLeftY, gp::kAxisFullScale));   // full down: back
  input.onJoystick(axisEvent(gp::kAxisLeftX, gp::kAxisFullScale));   // full right
  input.onJoystick(axisEvent(gp::kAxisRightX, gp::kAxisFullScale));  // turn right
  EXPECT_DOUBLE_EQ(input.command().base_velocity.x(), defaults.base_vx_min_m_s);
  EXPECT_DOUBLE_EQ(input.command().base_velocity.y(), -defaults.base_vy_max_m_s);
  EXPECT_DOUBLE_EQ(input.command().base_velocity.z(), -defaults.base_yaw_rate_max_rad_s);
  // At scale 1 the default speeds are inside the caps: the keys give them unchanged.
  for (int i = 0; i < 2; ++i) input.onKey(TeleopKey::Minus, true);
  ASSERT_DOUBLE_EQ(input.speedScale(), 1.0);
  input.releaseAll();
  input.onKey(TeleopKey::S, true);
  input.onKey(TeleopKey::D, true);
  input.onKey(TeleopKey::E, true);
  EXPECT_DOUBLE_EQ(input.command().base_velocity.x(), -defaults.base_vx_m_s);
  EXPECT_DOUBLE_EQ(input.command().base_velocity.y(), -defaults.base_vy_m_s);
  EXPECT_DOUBLE_EQ(input.command().base_velocity.z(), -defaults.base_yaw_rate_rad_s);
}

TEST(TeleopInputTest, ReleaseAllStopsEverythingButKeepsTheMode) {
  TeleopInput input(Mode::Stand, testSpeeds());
  input.onKey(TeleopKey::Digit2, true);
  input.onKey(TeleopKey::W, true);
  input.onJoystick(axisEvent(gp::kAxisRightX, gp::kAxisFullScale));
  input.releaseAll();
  EXPECT_EQ(axes(input.command()), (Eigen::Matrix<double, 9, 1>::Zero()));
  EXPECT_EQ(input.command().mode, Mode::Manipulation);
}

TEST(TeleopInputTest, LeftStickDrivesTheBaseWithUpAndLeftPositive) {
  TeleopInput input(Mode::Stand, testSpeeds());
  input.onJoystick(axisEvent(gp::kAxisLeftY, -gp::kAxisFullScale));  // full up
  EXPECT_TRUE(axes(input.command()).isApprox(unitAxis(6, 0.3)));
  input.onJoystick(axisEvent(gp::kAxisLeftY, 0));
  input.onJoystick(axisEvent(gp::kAxisLeftX, -gp::kAxisFullScale));  // full left
  EXPECT_TRUE(axes(input.command()).isApprox(unitAxis(7, 0.4)));
  input.onJoystick(axisEvent(gp::kAxisLeftX, 0));
  input.onJoystick(axisEvent(gp::kAxisRightX, gp::kAxisFullScale));  // full right: turn right
  EXPECT_TRUE(axes(input.command()).isApprox(unitAxis(8, -0.5)));
  EXPECT_TRUE(input.engaged());
}

TEST(TeleopInputTest, ShouldersSwitchTheSticksToTheEndEffector) {
  TeleopInput input(Mode::Stand, testSpeeds());
  input.onJoystick(axisEvent(gp::kAxisRightY, -gp::kAxisFullScale));  // right stick up
  EXPECT_TRUE(axes(input.command()).isZero());  // without a shoulder, right y drives nothing
  input.onJoystick(buttonEvent(gp::kButtonLB, true));
  EXPECT_TRUE(axes(input.command()).isApprox(unitAxis(2, 0.01)));  // ee +z
  input.onJoystick(buttonEvent(gp::kButtonRB, true));              // RB wins over LB
  EXPECT_TRUE(axes(input.command()).isApprox(unitAxis(5, 0.2)));   // ee rotation about z
  input.onJoystick(buttonEvent(gp::kButtonRB, false));
  input.onJoystick(buttonEvent(gp::kButtonLB, false));
  input.onJoystick(axisEvent(gp::kAxisRightY, 0));
  input.onJoystick(buttonEvent(gp::kButtonLB, true));
  input.onJoystick(axisEvent(gp::kAxisLeftY, -gp::kAxisFullScale));
  input.onJoystick(axisEvent(gp::kAxisLeftX, gp::kAxisFullScale));  // right: ee -y
  EXPECT_TRUE(axes(input.command()).isApprox(unitAxis(0, 0.01) + unitAxis(1, -0.01)));
}

TEST(TeleopInputTest, StickDeadzoneIsZeroAndTheResponseIsContinuousAtItsEdge) {
  TeleopInput input(Mode::Stand, testSpeeds());
  const int edge = static_cast<int>(quadarm::app::kStickDeadzone * gp::kAxisFullScale);
  input.onJoystick(axisEvent(gp::kAxisLeftY, -edge));
  EXPECT_EQ(input.command().base_velocity.x(), 0.0);
  EXPECT_FALSE(input.engaged());  // resting noise inside the dead zone is no operator input
  input.onJoystick(axisEvent(gp::kAxisLeftY, -(edge + 33)));
  EXPECT_GT(input.command().base_velocity.x(), 0.0);
  EXPECT_LT(input.command().base_velocity.x(), 0.3 * 0.01);
  // Half-way between the dead zone's edge and full deflection gives half speed.
  const int half = -static_cast<int>(
      (quadarm::app::kStickDeadzone + (1.0 - quadarm::app::kStickDeadzone) / 2.0) *
      gp::kAxisFullScale);
  input.onJoystick(axisEvent(gp::kAxisLeftY, half));
  EXPECT_NEAR(input.command().base_velocity.x(), 0.15, 1e-4);
}

TEST(TeleopInputTest, KeyAndStickTogetherGiveFullSpeedNotDouble) {
  TeleopInput input(Mode::Stand, testSpeeds());
  input.onKey(TeleopKey::W, true);
  input.onJoystick(axisEvent(gp::kAxisLeftY, -gp::kAxisFullScale));
  EXPECT_DOUBLE_EQ(input.command().base_velocity.x(), 0.3);
}

TEST(TeleopInputTest, ButtonsSwitchModesButInitialStateEventsDoNot) {
  TeleopInput input(Mode::Stand, testSpeeds());
  input.onJoystick(buttonEvent(gp::kButtonA, true, /*initial=*/true));
  EXPECT_EQ(input.command().mode, Mode::Stand);
  EXPECT_FALSE(input.engaged());
  input.onJoystick(buttonEvent(gp::kButtonA, true));
  EXPECT_EQ(input.command().mode, Mode::Manipulation);
  input.onJoystick(buttonEvent(gp::kButtonY, true));
  EXPECT_EQ(input.command().mode, Mode::LocoManipulation);
  input.onJoystick(buttonEvent(gp::kButtonB, true));
  EXPECT_EQ(input.command().mode, Mode::Stand);
}

TEST(TeleopInputTest, InitialAxisEventsSetTheSticks) {
  TeleopInput input(Mode::Stand, testSpeeds());
  input.onJoystick(axisEvent(gp::kAxisLeftY, -gp::kAxisFullScale, /*initial=*/true));
  EXPECT_DOUBLE_EQ(input.command().base_velocity.x(), 0.3);
}

// A file of recorded js_event structs reads like the device: all events, then nothing more.
TEST(JoystickDeviceTest, ReadsRecordedEvents) {
  const std::string path = testing::TempDir() + "/js_events_" + std::to_string(::getpid());
  {
    std::ofstream out(path, std::ios::binary);
    const js_event events[] = {axisEvent(gp::kAxisLeftY, 0, true), buttonEvent(gp::kButtonA, true),
                               axisEvent(gp::kAxisLeftY, -gp::kAxisFullScale)};
    out.write(reinterpret_cast<const char*>(events), sizeof(events));
  }
  JoystickDevice device(path);
  TeleopInput input(Mode::Stand, testSpeeds());
  EXPECT_TRUE(device.poll(input));
  EXPECT_TRUE(device.connected());
  EXPECT_EQ(input.command().mode, Mode::Manipulation);
  EXPECT_DOUBLE_EQ(input.command().base_velocity.x(), 0.3);
  EXPECT_TRUE(device.poll(input));  // nothing new: the command holds
  EXPECT_DOUBLE_EQ(input.command().base_velocity.x(), 0.3);
  std::remove(path.c_str());
}

TEST(JoystickDeviceTest, AbsentDeviceIsNotConnected) {
  JoystickDevice device("/nonexistent/js0");
  TeleopInput input;
  EXPECT_FALSE(device.poll(input));
  EXPECT_FALSE(device.connected());
  EXPECT_EQ(axes(input.command()), (Eigen::Matrix<double, 9, 1>::Zero()));
}

}  // namespace
