#pragma once
// The trot schedule and its start/stop state machine: which foot is in stance at each control
// tick, how far through its swing a swing foot is, when the next touchdown and lift-off come, and
// a contact ramp per foot that the WBC uses to scale the normal-force upper bound around contact
// changes (as TSID's contact ramps do), so that torques stay smooth.
//
// Time is counted in control ticks: the period, the stance time and the phase offsets are whole
// numbers of ticks, so every event falls on a tick and the ramps are exact. Foot order: FL, FR,
// HL, HR (control/robot_state.h).
#include <array>

#include "quadarm/control/robot_state.h"

namespace quadarm::plan {

inline constexpr int kNumFeet = control::kNumFeet;

struct GaitParams {
  double period_s = 0.6;  // one full gait cycle (s); the trot starting range is 0.5-0.7 s
  // Fraction of the period each foot is in stance. 0.5 for a trot: one diagonal pair always stands.
  double duty_factor = 0.5;
  // Phase of each foot's cycle start (touchdown) in units of the period, in [0, 1). FL and HR in
  // phase, FR and HL half a period later: the two diagonal pairs of a trot.
  std::array<double, kNumFeet> phase_offset{0.0, 0.5, 0.5, 0.0};
  double control_period_s = 0.002;  // the controller tick (500 Hz)
  // Ticks over which a foot's force bound ramps from 1/n to 1 after touchdown and from 1 down to
  // 1/n before lift-off (0 or 1: no ramp). 10 ticks = 20 ms at 500 Hz.
  int contact_ramp_ticks = 10;
};

// The schedule as a validated value: the parameters converted to ticks. Throws
// std::invalid_argument naming the field, the expected and the actual value when a parameter is
// non-finite, period_s <= 0, duty_factor outside (0, 1), an offset outside [0, 1), the period not
// a whole number of control periods, or the ramps not fitting in a stance phase.
class GaitSchedule {
 public:
  explicit GaitSchedule(const GaitParams& params);

  const GaitParams& params() const { return params_; }
  int periodTicks() const { return period_ticks_; }
  int stanceTicks() const { return stance_ticks_; }
  int swingTicks() const { return period_ticks_ - stance_ticks_; }
  int offsetTicks(int foot) const { return offset_ticks_[foot]; }
  double stanceDuration_s() const { return stance_ticks_ * params_.control_period_s; }
  double swingDuration_s() const { return swingTicks() * params_.control_period_s; }

  // Tick of the foot's own cycle at gait clock tick `clock_tick`, in [0, periodTicks()):
  // 0 at touchdown, stanceTicks() at lift-off.
  int footTick(int foot, int clock_tick) const;
  bool scheduledStance(int foot, int clock_tick) const {
    return footTick(foot, clock_tick) < stance_ticks_;
  }

 private:
  GaitParams params_;
  int period_ticks_ = 0;
  int stance_ticks_ = 0;
  std::array<int, kNumFeet> offset_ticks_{};
};

enum class GaitMode {
  Standing,  // four feet down, the clock stopped
  Trotting,  // feet follow the schedule
  Stopping,  // the feet already committed to a swing finish it; the others stay down
};

// "Standing", "Trotting" or "Stopping"; static storage.
const char* toString(GaitMode mode);

// What one foot does at the current tick.
struct FootGait {
  bool stance = true;
  // 0 at lift-off, rising linearly to 1 at touchdown; 0 for a stance foot.
  double swing_phase = 0.0;
  // Until the next lift-off / touchdown (s); +infinity when none is scheduled (standing, stopping,
  // or a foot waiting to join the trot).
  double time_to_liftoff_s = 0.0;
  double time_to_touchdown_s = 0.0;
  // Scale of the normal-force upper bound in [0, 1]: 0 in swing, 1 in settled stance.
  double contact_ramp = 1.0;
  bool touchdown = false;  // the foot touched down at this tick (it is in stance now)
  bool liftoff = false;    // the foot lifted off at this tick (it is in swing now)
};

// The state machine. Standing -> Trotting when a walk is requested: the clock is placed so that
// the first pair (the pair of FL) lifts off after contact_ramp_ticks ticks, time for its force
// bound to ramp down; every other foot stays down until the schedule has it in stance at least
// contact_ramp_ticks ticks before its lift-off (so its bound never jumps), then follows it.
// Trotting -> Stopping when the request ends: feet in swing, and stance feet whose force ramp-down
// has begun, finish their swing; every other foot stays down. Stopping -> Standing once all feet
// are down and out of the schedule; Stopping -> Trotting if a walk is requested again. update()
// allocates nothing.
class Gait {
 public:
  explicit Gait(const GaitParams& params);

  // Standing, every foot in stance with a settled ramp.
  void reset();
  // One control tick. walk_requested: the operator commands a non-zero base velocity.
  // hold: the schedule's clock stays where it is this tick (a foot that should have landed is
  // still looking for the ground, or a swing restarted over a riser is not done: the other pair
  // must not lift off before it has landed). Nothing lifts off or touches down in a held tick.
  void update(bool walk_requested, bool hold = false);

  GaitMode mode() const { return mode_; }
  const GaitSchedule& schedule() const { return schedule_; }
  const FootGait& foot(int i) const { return feet_[i]; }
  const std::array<FootGait, kNumFeet>& feet() const { return feet_; }
  // Whether the foot currently follows the schedule (false: held down).
  bool inGait(int i) const { return in_gait_[i]; }
  int clockTick() const { return clock_tick_; }
  // The earliest scheduled touchdown of any foot (s); +infinity when none. This is the
  // remaining time of the current step for the LIP MPC.
  double timeToNextTouchdown_s() const;

 private:
  void refreshFoot(int i, bool was_stance);
  int ticksUntil(int from_tick, int to_tick) const;

  GaitSchedule schedule_;
  GaitMode mode_ = GaitMode::Standing;
  int clock_tick_ = 0;
  std::array<FootGait, kNumFeet> feet_{};
  std::array<bool, kNumFeet> in_gait_{};
  std::array<int, kNumFeet> ticks_in_stance_{};  // since touchdown, saturated at the ramp length
};

}  // namespace quadarm::plan
