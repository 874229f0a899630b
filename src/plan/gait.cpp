#include "quadarm/plan/gait.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "param_check.h"

namespace quadarm::plan {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// How close period_s / control_period_s must be to a whole number (relative), so that a period
// typed in decimal (0.6 / 0.002) is accepted despite its binary round-off.
constexpr double kWholeTickTolerance = 1e-9;
constexpr std::array<const char*, kNumFeet> kFootNames{"FL", "FR", "HL", "HR"};

int positiveModulo(int value, int modulus) {
  const int r = value % modulus;
  return r < 0 ? r + modulus : r;
}

}  // namespace

GaitSchedule::GaitSchedule(const GaitParams& params) : params_(params) {
  detail::requirePositive("GaitParams.period_s", params.period_s);
  detail::requireOpenInterval("GaitParams.duty_factor", params.duty_factor, 0.0, 1.0);
  for (int i = 0; i < kNumFeet; ++i) {
    detail::requireHalfOpenInterval(std::string("GaitParams.phase_offset[") + kFootNames[i] + "]",
                                    params.phase_offset[i], 0.0, 1.0);
  }
  detail::requirePositive("GaitParams.control_period_s", params.control_period_s);
  if (params.contact_ramp_ticks < 0) {
    detail::failParam("GaitParams.contact_ramp_ticks", "an integer >= 0",
                      params.contact_ramp_ticks);
  }
  const double ticks = params.period_s / params.control_period_s;
  const double whole = std::round(ticks);
  if (std::abs(ticks - whole) > kWholeTickTolerance * whole || whole < 2.0 ||
      whole > std::numeric_limits<int>::max()) {
    detail::failParam("GaitParams.period_s",
                      "a whole number (>= 2) of control periods of " +
                          std::to_string(params.control_period_s) + " s",
                      params.period_s);
  }
  period_ticks_ = static_cast<int>(whole);
  // The duty factor and the offsets are rounded to the nearest tick (documented in planning.md).
  stance_ticks_ = static_cast<int>(std::lround(params.duty_factor * period_ticks_));
  if (stance_ticks_ < 1 || stance_ticks_ > period_ticks_ - 1) {
    detail::failParam("GaitParams.duty_factor",
                      "a stance and a swing of at least one tick each in a period of " +
                          std::to_string(period_ticks_) + " ticks",
                      params.duty_factor);
  }
  if (2 * params.contact_ramp_ticks > stance_ticks_) {
    detail::failParam("GaitParams.contact_ramp_ticks",
                      "at most half the stance phase (" + std::to_string(stance_ticks_) +
                          " ticks), so that the ramp in and the ramp out do not overlap",
                      params.contact_ramp_ticks);
  }
  for (int i = 0; i < kNumFeet; ++i) {
    offset_ticks_[i] = positiveModulo(
        static_cast<int>(std::lround(params.phase_offset[i] * period_ticks_)), period_ticks_);
  }
}

int GaitSchedule::footTick(int foot, int clock_tick) const {
  return positiveModulo(clock_tick + offset_ticks_[foot], period_ticks_);
}

const char* toString(GaitMode mode) {
  switch (mode) {
    case GaitMode::Standing:
      return "Standing";
    case GaitMode::Trotting:
      return "Trotting";
    case GaitMode::Stopping:
      return "Stopping";
  }
  return "Unknown";
}

Gait::Gait(const GaitParams& params) : schedule_(params) {
  reset();
}

void Gait::reset() {
  mode_ = GaitMode::Standing;
  clock_tick_ = 0;
  in_gait_.fill(false);
  ticks_in_stance_.fill(schedule_.params().contact_ramp_ticks);
  for (int i = 0; i < kNumFeet; ++i) {
    feet_[i] = FootGait{};
    refreshFoot(i, true);
  }
}

int Gait::ticksUntil(int from_tick, int to_tick) const {
  return positiveModulo(to_tick - from_tick, schedule_.periodTicks());
}

void Gait::update(bool walk_requested, bool hold) {
  const int ramp = schedule_.params().contact_ramp_ticks;
  const int period = schedule_.periodTicks();
  const int stance = schedule_.stanceTicks();
  std::array<bool, kNumFeet> was_stance{};
  for (int i = 0; i < kNumFeet; ++i) was_stance[i] = feet_[i].stance;

  switch (mode_) {
    case GaitMode::Standing:
      if (walk_requested) {
        mode_ = GaitMode::Trotting;
        // The first pair lifts off after max(ramp, 1) ticks: time to ramp its force bounds down.
        const int lead = std::max(ramp, 1);
        clock_tick_ = positiveModulo(stance - lead - schedule_.offsetTicks(0), period);
        in_gait_.fill(false);
      }
      break;
    case GaitMode::Trotting:
      if (!walk_requested) mode_ = GaitMode::Stopping;
      if (!hold) clock_tick_ = (clock_tick_ + 1) % period;
      break;
    case GaitMode::Stopping:
      if (walk_requested) mode_ = GaitMode::Trotting;
      if (!hold) clock_tick_ = (clock_tick_ + 1) % period;
      break;
  }

  for (int i = 0; i < kNumFeet; ++i) {
    if (mode_ == GaitMode::Standing) {
      in_gait_[i] = false;
      feet_[i].stance = true;
      continue;
    }
    const int foot_tick = schedule_.footTick(i, clock_tick_);
    const bool scheduled_stance = foot_tick < stance;
    // A stance foot at least `ramp` ticks before its lift-off has not begun to ramp down: it may
    // join the schedule (trotting) or leave it (stopping) without a jump of its force bound.
    const bool before_ramp_down = scheduled_stance && stance - foot_tick >= ramp;
    if (mode_ == GaitMode::Trotting && !in_gait_[i] && before_ramp_down) in_gait_[i] = true;
    if (mode_ == GaitMode::Stopping && in_gait_[i] && before_ramp_down) in_gait_[i] = false;
    feet_[i].stance = in_gait_[i] ? scheduled_stance : true;
  }
  if (mode_ == GaitMode::Stopping &&
      std::none_of(in_gait_.begin(), in_gait_.end(), [](bool b) { return b; })) {
    mode_ = GaitMode::Standing;
  }
  for (int i = 0; i < kNumFeet; ++i) refreshFoot(i, was_stance[i]);
}

void Gait::refreshFoot(int i, bool was_stance) {
  const GaitParams& p = schedule_.params();
  const int ramp = p.contact_ramp_ticks;
  const int stance_ticks = schedule_.stanceTicks();
  const double dt = p.control_period_s;
  FootGait& f = feet_[i];
  f.touchdown = f.stance && !was_stance;
  f.liftoff = !f.stance && was_stance;
  if (f.touchdown) {
    ticks_in_stance_[i] = 0;
  } else if (f.stance) {
    ticks_in_stance_[i] = std::min(ticks_in_stance_[i] + 1, ramp);
  }

  f.swing_phase = 0.0;
  f.time_to_liftoff_s = kInfinity;
  f.time_to_touchdown_s = kInfinity;
  int ticks_to_liftoff = std::numeric_limits<int>::max();
  if (mode_ != GaitMode::Standing) {
    const int foot_tick = schedule_.footTick(i, clock_tick_);
    if (!f.stance) {
      f.swing_phase = static_cast<double>(foot_tick - stance_ticks) / schedule_.swingTicks();
      f.time_to_touchdown_s = ticksUntil(foot_tick, 0) * dt;
      if (mode_ == GaitMode::Trotting) {
        f.time_to_liftoff_s = f.time_to_touchdown_s + schedule_.stanceDuration_s();
      }
    } else if (in_gait_[i]) {
      ticks_to_liftoff = stance_ticks - foot_tick;
      f.time_to_liftoff_s = ticks_to_liftoff * dt;
    } else if (mode_ == GaitMode::Trotting) {
      // Waiting: it joins at the start of its next scheduled stance (tick 0 of its cycle).
      f.time_to_liftoff_s = (ticksUntil(foot_tick, 0) + stance_ticks) * dt;
    }
    if (f.stance) f.time_to_touchdown_s = f.time_to_liftoff_s + schedule_.swingDuration_s();
  }

  if (!f.stance) {
    f.contact_ramp = 0.0;
  } else if (ramp <= 1) {
    f.contact_ramp = 1.0;
  } else {
    const double ramp_in = std::min(1.0, static_cast<double>(ticks_in_stance_[i] + 1) / ramp);
    const double ramp_out =
        in_gait_[i] ? std::min(1.0, static_cast<double>(ticks_to_liftoff) / ramp) : 1.0;
    f.contact_ramp = std::min(ramp_in, ramp_out);
  }
}

double Gait::timeToNextTouchdown_s() const {
  double t = kInfinity;
  for (const FootGait& f : feet_) t = std::min(t, f.time_to_touchdown_s);
  return t;
}

}  // namespace quadarm::plan
