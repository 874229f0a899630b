#include "quadarm/app/random_teleop.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace quadarm::app {
namespace {

constexpr double kLetGoProbability = 0.2;      // share of twists that are zero
constexpr unsigned kSeedMix = 1000003u;        // a prime: run seeds spread the event seeds apart
constexpr unsigned kBaseSeedOffset = 7919u;    // the base velocities' own stream
constexpr unsigned kModeSeedOffset = 104729u;  // the mode switches' own stream
constexpr double kStopProbability = 0.25;      // share of base velocity commands that stop

Eigen::Vector3d randomDirection(std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Vector3d d(normal(rng), normal(rng), normal(rng));
  return d.norm() > 1e-9 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::UnitX();
}

// Commands of one kind over [at_s, at_s + for_s), back to back, each held for a time drawn from
// rng within hold_s; `fill` sets each command's value (left at zero: a stop or a let-go).
template <class Fill>
void appendHeldCommands(const TimelineEvent& event, TimelineEvent::Kind kind, std::mt19937& rng,
                        std::vector<TimelineEvent>& out, Fill fill) {
  const RandomTeleop& r = event.random;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double end_s = event.at_s + event.for_s;
  for (double t = event.at_s; t < end_s;) {
    TimelineEvent command;
    command.kind = kind;
    command.at_s = t;
    command.for_s = std::min(r.hold_min_s + (r.hold_max_s - r.hold_min_s) * unit(rng), end_s - t);
    fill(command);
    out.push_back(command);
    t += command.for_s;
  }
}

}  // namespace

std::vector<TimelineEvent> expandRandomTeleop(const TimelineEvent& event, unsigned run_seed) {
  const RandomTeleop& r = event.random;
  std::mt19937 rng(r.seed + kSeedMix * run_seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto between = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  const double end_s = event.at_s + event.for_s;
  std::vector<TimelineEvent> out;

  // The twists, held for random intervals; a fifth of them zero (the operator lets go).
  appendHeldCommands(event, TimelineEvent::Kind::EeTwist, rng, out, [&](TimelineEvent& twist) {
    if (unit(rng) < kLetGoProbability) return;
    // Linear only, angular only, or both, each of random size up to its maximum.
    const double kind = unit(rng);
    if (kind < 0.75) twist.ee_twist.head<3>() = r.max_linear_m_s * unit(rng) * randomDirection(rng);
    if (kind >= 0.5)
      twist.ee_twist.tail<3>() = r.max_angular_rad_s * unit(rng) * randomDirection(rng);
  });

  // Base velocities: a sequence of its own, so that adding it leaves the twists and pushes of a
  // seed unchanged. A quarter of the commands are stops; the others move along one, two or
  // all three of vx, vy and the yaw rate.
  const bool base = r.base_vx_min_m_s != 0.0 || r.base_vx_max_m_s != 0.0 ||
                    r.base_vy_max_m_s > 0.0 || r.base_yaw_rate_max_rad_s > 0.0;
  if (base) {
    std::mt19937 base_rng(r.seed + kSeedMix * run_seed + kBaseSeedOffset);
    const auto in = [&](double lo, double hi) { return lo + (hi - lo) * unit(base_rng); };
    appendHeldCommands(event, TimelineEvent::Kind::BaseVelocity, base_rng, out,
                       [&](TimelineEvent& velocity) {
                         if (unit(base_rng) < kStopProbability) return;
                         if (unit(base_rng) < 0.7)
                           velocity.base_velocity.x() = in(r.base_vx_min_m_s, r.base_vx_max_m_s);
                         if (unit(base_rng) < 0.5)
                           velocity.base_velocity.y() = in(-1.0, 1.0) * r.base_vy_max_m_s;
                         if (unit(base_rng) < 0.5) {
                           velocity.base_velocity.z() = in(-1.0, 1.0) * r.base_yaw_rate_max_rad_s;
                         }
                       });
  }

  // Mode switches, on a stream of their own (the other sequences of a seed stay as they were).
  if (r.mode_every_max_s > 0.0) {
    std::mt19937 mode_rng(r.seed + kSeedMix * run_seed + kModeSeedOffset);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const auto every = [&] {
      return r.mode_every_min_s + (r.mode_every_max_s - r.mode_every_min_s) * u(mode_rng);
    };
    int mode = -1;
    for (double t = event.at_s + every(); t < end_s; t += every()) {
      mode = (mode + 1 + std::uniform_int_distribution<int>(0, 1)(mode_rng)) % 3;  // another one
      TimelineEvent switch_to;
      switch_to.kind = TimelineEvent::Kind::Mode;
      switch_to.at_s = t;
      switch_to.mode = static_cast<control::Mode>(mode);
      out.push_back(switch_to);
      if (switch_to.mode == control::Mode::LocoManipulation) {
        TimelineEvent target;
        target.kind = TimelineEvent::Kind::ArmTarget;
        target.at_s = t;
        target.arm_target =
            static_cast<control::ArmTarget>(std::uniform_int_distribution<int>(0, 2)(mode_rng));
        out.push_back(target);
      }
    }
  }

  const bool hand = r.push_force_N > 0.0, trunk = r.push_trunk_force_N > 0.0;
  if (hand || trunk) {
    for (double t = event.at_s + between(r.push_every_min_s, r.push_every_max_s);
         t + r.push_s < end_s; t += between(r.push_every_min_s, r.push_every_max_s)) {
      TimelineEvent push;
      push.kind = TimelineEvent::Kind::Push;
      push.at_s = t;
      push.for_s = r.push_s;
      const bool on_hand = hand && (!trunk || unit(rng) < 0.5);
      if (on_hand) {
        push.push.body = "arm_hand";
        push.push.force_N = r.push_force_N * randomDirection(rng);
      } else {
        const double heading = between(-M_PI, M_PI);
        push.push.body = "trunk";
        push.push.force_N =
            r.push_trunk_force_N * Eigen::Vector3d(std::cos(heading), std::sin(heading), 0.0);
      }
      push.push.start_s = push.at_s;
      push.push.duration_s = push.for_s;
      out.push_back(push);
    }
  }
  return out;
}

std::vector<TimelineEvent> expandTimeline(const std::vector<TimelineEvent>& timeline,
                                          unsigned run_seed) {
  std::vector<TimelineEvent> out;
  for (const TimelineEvent& e : timeline) {
    if (e.kind != TimelineEvent::Kind::RandomTeleop) {
      out.push_back(e);
      continue;
    }
    const std::vector<TimelineEvent> expanded = expandRandomTeleop(e, run_seed);
    out.insert(out.end(), expanded.begin(), expanded.end());
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const TimelineEvent& a, const TimelineEvent& b) { return a.at_s < b.at_s; });
  return out;
}

}  // namespace quadarm::app
