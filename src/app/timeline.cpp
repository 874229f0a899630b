#include "quadarm/app/timeline.h"

namespace quadarm::app {

TimelinePlayer::TimelinePlayer(const std::vector<TimelineEvent>& events, control::Mode initial_mode)
    : events_(events) {
  command_.mode = initial_mode;
}

const control::OperatorCommand& TimelinePlayer::at(double t_s) {
  // Half a microsecond of slack so an event at a tick time is not missed by round-off.
  constexpr double kEpsilon_s = 5e-7;
  while (next_ < events_.size() && events_[next_].at_s <= t_s + kEpsilon_s) {
    const TimelineEvent& e = events_[next_++];
    switch (e.kind) {
      case TimelineEvent::Kind::EeTwist:
        command_.ee_twist = e.ee_twist;
        twist_until_s_ = e.at_s + e.for_s;
        break;
      case TimelineEvent::Kind::BaseVelocity:
        command_.base_velocity = e.base_velocity;
        base_until_s_ = e.at_s + e.for_s;
        break;
      case TimelineEvent::Kind::Mode:
        command_.mode = e.mode;
        break;
      case TimelineEvent::Kind::ArmTarget:
        command_.arm_target = e.arm_target;
        break;
      case TimelineEvent::Kind::Push:
      case TimelineEvent::Kind::RandomTeleop:  // expanded into twists and pushes before a run
        break;
    }
  }
  if (t_s + kEpsilon_s >= twist_until_s_) command_.ee_twist.setZero();
  if (t_s + kEpsilon_s >= base_until_s_) command_.base_velocity.setZero();
  return command_;
}

}  // namespace quadarm::app
