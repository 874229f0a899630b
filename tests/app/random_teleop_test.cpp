// The seeded random operator (random_teleop): its mode switches (issue 10) come every
// [min, max] s, never repeat the mode, give every loco-manipulation an arm target, and leave the
// twists, base velocities and pushes of a seed as they were without them.
#include <gtest/gtest.h>

#include "quadarm/app/random_teleop.h"

namespace quadarm::app {
namespace {

TimelineEvent randomOperator(bool with_modes) {
  TimelineEvent e;
  e.kind = TimelineEvent::Kind::RandomTeleop;
  e.at_s = 1.0;
  e.for_s = 200.0;
  e.random.seed = 3;
  e.random.base_vx_min_m_s = -0.2;
  e.random.base_vx_max_m_s = 0.3;
  e.random.push_trunk_force_N = 50.0;
  if (with_modes) {
    e.random.mode_every_min_s = 3.0;
    e.random.mode_every_max_s = 12.0;
  }
  return e;
}

TEST(RandomTeleopTest, ModeSwitchesComeEveryFewSecondsNeverRepeatAndCarryAnArmTarget) {
  const std::vector<TimelineEvent> events = expandRandomTeleop(randomOperator(true), 7);
  std::vector<const TimelineEvent*> modes;
  for (const TimelineEvent& e : events) {
    if (e.kind == TimelineEvent::Kind::Mode) modes.push_back(&e);
  }
  ASSERT_GE(modes.size(), 200u / 12u);
  ASSERT_LE(modes.size(), 200u / 3u);
  int loco = 0;
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const double gap_s = modes[i]->at_s - (i == 0 ? 1.0 : modes[i - 1]->at_s);
    EXPECT_GE(gap_s, 3.0 - 1e-9);
    EXPECT_LE(gap_s, 12.0 + 1e-9);
    if (i > 0) {
      EXPECT_NE(modes[i]->mode, modes[i - 1]->mode);
    }
    if (modes[i]->mode != control::Mode::LocoManipulation) continue;
    ++loco;
    const bool has_target = std::any_of(events.begin(), events.end(), [&](const TimelineEvent& e) {
      return e.kind == TimelineEvent::Kind::ArmTarget && e.at_s == modes[i]->at_s;
    });
    EXPECT_TRUE(has_target) << "at " << modes[i]->at_s;
  }
  EXPECT_GT(loco, 0);
}

TEST(RandomTeleopTest, ModeSwitchesLeaveTheSeedsOtherCommandsUnchanged) {
  const auto others = [](const std::vector<TimelineEvent>& events) {
    std::vector<TimelineEvent> out;
    for (const TimelineEvent& e : events) {
      if (e.kind != TimelineEvent::Kind::Mode && e.kind != TimelineEvent::Kind::ArmTarget) {
        out.push_back(e);
      }
    }
    return out;
  };
  const std::vector<TimelineEvent> with = others(expandRandomTeleop(randomOperator(true), 7));
  const std::vector<TimelineEvent> without = others(expandRandomTeleop(randomOperator(false), 7));
  ASSERT_EQ(with.size(), without.size());
  ASSERT_GT(with.size(), 100u);
  for (std::size_t i = 0; i < with.size(); ++i) {
    EXPECT_EQ(with[i].kind, without[i].kind);
    EXPECT_EQ(with[i].at_s, without[i].at_s);
    EXPECT_EQ(with[i].ee_twist, without[i].ee_twist);
    EXPECT_EQ(with[i].base_velocity, without[i].base_velocity);
    EXPECT_EQ(with[i].push.force_N, without[i].push.force_N);
  }
  // And another run seed is another operator.
  const std::vector<TimelineEvent> other_seed = expandRandomTeleop(randomOperator(true), 8);
  EXPECT_NE(other_seed.front().at_s + other_seed.front().for_s,
            expandRandomTeleop(randomOperator(true), 7).front().at_s +
                expandRandomTeleop(randomOperator(true), 7).front().for_s);
}

}  // namespace
}  // namespace quadarm::app
