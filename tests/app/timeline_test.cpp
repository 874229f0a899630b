#include <gtest/gtest.h>

#include "quadarm/app/timeline.h"

namespace quadarm::app {
namespace {

TEST(TimelineTest, TwistHoldsForItsDurationThenStops) {
  std::vector<TimelineEvent> events(2);
  events[0].kind = TimelineEvent::Kind::EeTwist;
  events[0].at_s = 1.0;
  events[0].for_s = 0.5;
  events[0].ee_twist[2] = -0.1;
  events[1].kind = TimelineEvent::Kind::Mode;
  events[1].at_s = 2.0;
  events[1].mode = control::Mode::LocoManipulation;
  TimelinePlayer player(events, control::Mode::Manipulation);
  EXPECT_EQ(player.at(0.0).ee_twist.norm(), 0.0);
  EXPECT_EQ(player.at(0.0).mode, control::Mode::Manipulation);
  EXPECT_DOUBLE_EQ(player.at(1.0).ee_twist[2], -0.1);
  EXPECT_DOUBLE_EQ(player.at(1.498).ee_twist[2], -0.1);
  EXPECT_EQ(player.at(1.5).ee_twist.norm(), 0.0);
  EXPECT_EQ(player.at(2.0).mode, control::Mode::LocoManipulation);
}

}  // namespace
}  // namespace quadarm::app
