// Gait: parameter validation; the trot it produces checked against what it announces (the
// predicted times of the next touchdown and lift-off must be when the events happen), the
// diagonal pairs, the start and stop sequences of the state machine, the contact ramps, and no
// allocation per tick.
#include "quadarm/plan/gait.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "alloc_counter.h"

namespace quadarm::plan {
namespace {

constexpr int kFL = 0, kFR = 1, kHL = 2, kHR = 3;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

GaitParams trot() {
  GaitParams p;
  p.period_s = 0.6;
  p.duty_factor = 0.5;
  p.control_period_s = 0.002;
  p.contact_ramp_ticks = 10;
  return p;
}

int ticksOf(double t_s, double dt_s) {
  return static_cast<int>(std::lround(t_s / dt_s));
}

// ---- validation ----

struct BadParam {
  const char* name;
  GaitParams params;
  const char* field;
  const char* actual;  // how the actual value must appear in the message
};

std::vector<BadParam> badParams() {
  std::vector<BadParam> cases;
  auto add = [&](const char* name, auto edit, const char* field, const char* actual) {
    GaitParams p = trot();
    edit(p);
    cases.push_back({name, p, field, actual});
  };
  add(
      "zero period", [](GaitParams& p) { p.period_s = 0.0; }, "GaitParams.period_s", "got 0");
  add(
      "negative period", [](GaitParams& p) { p.period_s = -0.5; }, "GaitParams.period_s",
      "got -0.5");
  add(
      "nan period", [](GaitParams& p) { p.period_s = kNaN; }, "GaitParams.period_s", "got nan");
  add(
      "inf period", [](GaitParams& p) { p.period_s = kInf; }, "GaitParams.period_s", "got inf");
  add(
      "period not whole ticks", [](GaitParams& p) { p.period_s = 0.6011; }, "GaitParams.period_s",
      "got 0.601");
  add(
      "duty zero", [](GaitParams& p) { p.duty_factor = 0.0; }, "GaitParams.duty_factor", "got 0");
  add(
      "duty one", [](GaitParams& p) { p.duty_factor = 1.0; }, "GaitParams.duty_factor", "got 1");
  add(
      "duty above one", [](GaitParams& p) { p.duty_factor = 1.5; }, "GaitParams.duty_factor",
      "got 1.5");
  add(
      "duty nan", [](GaitParams& p) { p.duty_factor = kNaN; }, "GaitParams.duty_factor", "got nan");
  add(
      "offset negative", [](GaitParams& p) { p.phase_offset[kHL] = -0.25; },
      "GaitParams.phase_offset[HL]", "got -0.25");
  add(
      "offset one", [](GaitParams& p) { p.phase_offset[kFR] = 1.0; }, "GaitParams.phase_offset[FR]",
      "got 1");
  add(
      "offset nan", [](GaitParams& p) { p.phase_offset[kHR] = kNaN; },
      "GaitParams.phase_offset[HR]", "got nan");
  add(
      "control period zero", [](GaitParams& p) { p.control_period_s = 0.0; },
      "GaitParams.control_period_s", "got 0");
  add(
      "negative ramp", [](GaitParams& p) { p.contact_ramp_ticks = -1; },
      "GaitParams.contact_ramp_ticks", "got -1");
  add(
      "ramp longer than half a stance", [](GaitParams& p) { p.contact_ramp_ticks = 76; },
      "GaitParams.contact_ramp_ticks", "got 76");
  return cases;
}

TEST(GaitSchedule, RejectsInvalidParametersNamingFieldExpectedAndActual) {
  for (const BadParam& c : badParams()) {
    try {
      GaitSchedule schedule(c.params);
      ADD_FAILURE() << c.name << ": no exception";
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(c.field), std::string::npos) << c.name << ": " << msg;
      EXPECT_NE(msg.find("expected"), std::string::npos) << c.name << ": " << msg;
      EXPECT_NE(msg.find(c.actual), std::string::npos) << c.name << ": " << msg;
    }
  }
}

TEST(GaitSchedule, AcceptsTheTrotRangeAndConvertsToTicks) {
  for (double period : {0.5, 0.55, 0.6, 0.7}) {
    GaitParams p = trot();
    p.period_s = period;
    const GaitSchedule s(p);
    EXPECT_EQ(s.periodTicks(), ticksOf(period, p.control_period_s));
    EXPECT_EQ(s.stanceTicks() + s.swingTicks(), s.periodTicks());
    // The duty factor is rounded to whole ticks: within half a tick of duty x period.
    EXPECT_LE(std::abs(s.stanceDuration_s() - 0.5 * period), 0.5 * p.control_period_s + 1e-12);
  }
  const GaitSchedule s(trot());
  EXPECT_EQ(s.offsetTicks(kFL), 0);
  EXPECT_EQ(s.offsetTicks(kFR), 150);
  EXPECT_EQ(s.offsetTicks(kHL), 150);
  EXPECT_EQ(s.offsetTicks(kHR), 0);
}

// ---- the state machine ----

// Runs the gait and checks, at every tick, that each foot's announced time to its next touchdown
// and lift-off is when that event then happens (an oracle the gait cannot satisfy by construction
// of one number alone), and the invariants of a trot.
class GaitRecorder {
 public:
  explicit GaitRecorder(const GaitParams& p) : gait(p), dt(p.control_period_s) {
    expected_touchdown.fill(-1);
    expected_liftoff.fill(-1);
  }

  void tick(bool walk) {
    gait.update(walk);
    ++now;
    int swinging = 0;
    for (int i = 0; i < kNumFeet; ++i) {
      const FootGait& f = gait.foot(i);
      // An event happens at a tick exactly when the previous tick announced it for this one.
      EXPECT_EQ(f.touchdown, expected_touchdown[i] == now) << "foot " << i << " tick " << now;
      EXPECT_EQ(f.liftoff, expected_liftoff[i] == now) << "foot " << i << " tick " << now;
      touchdowns[i] += f.touchdown ? 1 : 0;
      liftoffs[i] += f.liftoff ? 1 : 0;
      expected_touchdown[i] =
          std::isfinite(f.time_to_touchdown_s) ? now + ticksOf(f.time_to_touchdown_s, dt) : -1;
      expected_liftoff[i] =
          std::isfinite(f.time_to_liftoff_s) ? now + ticksOf(f.time_to_liftoff_s, dt) : -1;
      EXPECT_GE(f.swing_phase, 0.0);
      EXPECT_LE(f.swing_phase, 1.0);
      EXPECT_GE(f.contact_ramp, 0.0);
      EXPECT_LE(f.contact_ramp, 1.0);
      // The force bound is zero exactly in swing.
      EXPECT_EQ(f.contact_ramp > 0.0, f.stance) << "foot " << i << " tick " << now;
      swinging += f.stance ? 0 : 1;
    }
    EXPECT_LE(swinging, 2) << "tick " << now;
    // Diagonal pairs move together.
    EXPECT_EQ(gait.foot(kFL).stance, gait.foot(kHR).stance) << "tick " << now;
    EXPECT_EQ(gait.foot(kFR).stance, gait.foot(kHL).stance) << "tick " << now;
    // One diagonal pair always stands.
    EXPECT_TRUE(gait.foot(kFL).stance || gait.foot(kFR).stance) << "tick " << now;
  }

  Gait gait;
  double dt;
  int now = 0;
  std::array<int, kNumFeet> touchdowns{}, liftoffs{};
  std::array<int, kNumFeet> expected_touchdown{}, expected_liftoff{};
};

TEST(Gait, StandsOnFourFeetUntilAWalkIsRequested) {
  GaitRecorder r(trot());
  for (int k = 0; k < 100; ++k) r.tick(false);
  EXPECT_EQ(r.gait.mode(), GaitMode::Standing);
  for (int i = 0; i < kNumFeet; ++i) {
    EXPECT_TRUE(r.gait.foot(i).stance);
    EXPECT_EQ(r.gait.foot(i).contact_ramp, 1.0);
    EXPECT_EQ(r.gait.foot(i).time_to_liftoff_s, kInf);
    EXPECT_EQ(r.touchdowns[i] + r.liftoffs[i], 0);
  }
  EXPECT_EQ(r.gait.timeToNextTouchdown_s(), kInf);
}

TEST(Gait, StartsWithTheFlPairAfterItsForcesRampDown) {
  const GaitParams p = trot();
  GaitRecorder r(p);
  r.tick(true);
  EXPECT_EQ(r.gait.mode(), GaitMode::Trotting);
  EXPECT_NEAR(r.gait.foot(kFL).time_to_liftoff_s, p.contact_ramp_ticks * p.control_period_s, 1e-12);
  double last_ramp = r.gait.foot(kFL).contact_ramp;
  EXPECT_EQ(last_ramp, 1.0);
  for (int k = 1; k < p.contact_ramp_ticks; ++k) {
    r.tick(true);
    EXPECT_TRUE(r.gait.foot(kFL).stance);
    EXPECT_NEAR(last_ramp - r.gait.foot(kFL).contact_ramp, 1.0 / p.contact_ramp_ticks, 1e-12);
    last_ramp = r.gait.foot(kFL).contact_ramp;
    // The other pair does not ramp: it carries the robot.
    EXPECT_EQ(r.gait.foot(kFR).contact_ramp, 1.0);
  }
  EXPECT_NEAR(last_ramp, 1.0 / p.contact_ramp_ticks, 1e-12);
  r.tick(true);
  EXPECT_TRUE(r.gait.foot(kFL).liftoff);
  EXPECT_TRUE(r.gait.foot(kHR).liftoff);
  EXPECT_TRUE(r.gait.foot(kFR).stance);
  EXPECT_TRUE(r.gait.foot(kHL).stance);
  EXPECT_NEAR(r.gait.timeToNextTouchdown_s(), GaitSchedule(p).swingDuration_s(), 1e-12);
}

TEST(Gait, TrotsWithTheScheduledDurationsAndPhases) {
  const GaitParams p = trot();
  const GaitSchedule s(p);
  GaitRecorder r(p);
  std::array<int, kNumFeet> last_event_tick{};
  last_event_tick.fill(-1);
  std::array<int, kNumFeet> swing_ticks{}, stance_ticks{};
  for (int k = 0; k < 10 * s.periodTicks(); ++k) {
    r.tick(true);
    for (int i = 0; i < kNumFeet; ++i) {
      const FootGait& f = r.gait.foot(i);
      if (f.touchdown) {
        swing_ticks[i] = r.now - last_event_tick[i];
        last_event_tick[i] = r.now;
        EXPECT_EQ(swing_ticks[i], s.swingTicks());
      }
      if (f.liftoff) {
        if (last_event_tick[i] >= 0) {
          stance_ticks[i] = r.now - last_event_tick[i];
          EXPECT_EQ(stance_ticks[i], s.stanceTicks()) << "foot " << i;
        }
        last_event_tick[i] = r.now;
        EXPECT_EQ(f.swing_phase, 0.0);
      }
      if (!f.stance && !f.liftoff) {
        // Swing phase grows linearly: 1 / swing ticks per tick, reaching 1 at touchdown.
        EXPECT_NEAR(f.swing_phase, static_cast<double>(r.now - last_event_tick[i]) / s.swingTicks(),
                    1e-12);
      }
    }
  }
  // FL started first; FR waits for its stance. Over 10 periods: 10 swings each (FR/HL 9 or 10).
  EXPECT_EQ(r.liftoffs[kFL], 10);
  EXPECT_EQ(r.liftoffs[kHR], 10);
  EXPECT_GE(r.liftoffs[kFR], 9);
  EXPECT_EQ(r.liftoffs[kFR], r.liftoffs[kHL]);
  // The pairs alternate: FR lifts off exactly when FL touches down (duty 0.5).
  for (int k = 0; k < s.periodTicks(); ++k) {
    r.tick(true);
    EXPECT_EQ(r.gait.foot(kFL).touchdown, r.gait.foot(kFR).liftoff);
    EXPECT_EQ(r.gait.foot(kFR).touchdown, r.gait.foot(kFL).liftoff);
  }
}

TEST(Gait, ContactRampsInAfterTouchdownAndOutBeforeLiftoff) {
  const GaitParams p = trot();
  const int n = p.contact_ramp_ticks;
  GaitRecorder r(p);
  for (int k = 0; k < 400; ++k) r.tick(true);
  // Follow FL through one stance: touchdown at 1/n, +1/n per tick up to 1, flat, then -1/n per
  // tick down to 1/n at the last stance tick.
  while (!r.gait.foot(kFL).touchdown) r.tick(true);
  std::vector<double> ramp;
  while (r.gait.foot(kFL).stance) {
    ramp.push_back(r.gait.foot(kFL).contact_ramp);
    r.tick(true);
  }
  ASSERT_EQ(static_cast<int>(ramp.size()), GaitSchedule(p).stanceTicks());
  const int m = static_cast<int>(ramp.size());
  for (int k = 0; k < m; ++k) {
    const double in = std::min(1.0, (k + 1.0) / n);
    const double out = std::min(1.0, static_cast<double>(m - k) / n);
    EXPECT_NEAR(ramp[k], std::min(in, out), 1e-12) << "stance tick " << k;
  }
}

// Sum of the force-bound scales of all feet over one trot period after settling.
double smallestRampSum(const GaitParams& p) {
  GaitRecorder r(p);
  for (int k = 0; k < 3 * GaitSchedule(p).periodTicks(); ++k) r.tick(true);
  double smallest = kInf;
  for (int k = 0; k < GaitSchedule(p).periodTicks(); ++k) {
    r.tick(true);
    double sum = 0.0;
    for (int i = 0; i < kNumFeet; ++i) sum += r.gait.foot(i).contact_ramp;
    smallest = std::min(smallest, sum);
  }
  return smallest;
}

TEST(Gait, RampsNeedAFourFootOverlapToKeepTwoFeetOfSupport) {
  // Duty 0.55 at 0.6 s: 15 ticks on four feet at each exchange, more than the 10-tick ramps, so
  // the landing pair has ramped in by the time the lifting pair ramps out: the bounds always add
  // up to more than two full feet.
  GaitParams overlap = trot();
  overlap.duty_factor = 0.55;
  EXPECT_GE(smallestRampSum(overlap), 2.0);
  // Duty 0.5 has no overlap: the lifting pair ramps out while the other pair is still in the
  // air, so just before the exchange only 2 x 1/n of a foot's bound is left (planning.md).
  const GaitParams plain = trot();
  EXPECT_NEAR(smallestRampSum(plain), 2.0 / plain.contact_ramp_ticks, 1e-12);
}

TEST(Gait, StoppingFinishesTheSwingThenStands) {
  const GaitParams p = trot();
  const GaitSchedule s(p);
  GaitRecorder r(p);
  for (int k = 0; k < 400; ++k) r.tick(true);
  // Stop in the middle of a swing of the FR pair.
  while (r.gait.foot(kFR).stance || r.gait.foot(kFR).swing_phase < 0.5) r.tick(true);
  const double remaining_s = r.gait.foot(kFR).time_to_touchdown_s;
  const int touchdown_tick = r.now + ticksOf(remaining_s, p.control_period_s);
  const auto liftoffs_before = r.liftoffs;
  r.tick(false);
  EXPECT_EQ(r.gait.mode(), GaitMode::Stopping);
  EXPECT_FALSE(r.gait.foot(kFR).stance);                // the swing goes on
  EXPECT_EQ(r.gait.foot(kFL).time_to_liftoff_s, kInf);  // the standing pair is held down
  while (r.gait.mode() == GaitMode::Stopping) r.tick(false);
  EXPECT_EQ(r.now, touchdown_tick);  // stands as soon as the swinging pair is down
  EXPECT_EQ(r.gait.mode(), GaitMode::Standing);
  EXPECT_EQ(r.liftoffs, liftoffs_before);  // nothing lifted off after the stop
  for (int k = 0; k < 2 * s.periodTicks(); ++k) r.tick(false);
  for (int i = 0; i < kNumFeet; ++i) {
    EXPECT_TRUE(r.gait.foot(i).stance);
    EXPECT_EQ(r.gait.foot(i).contact_ramp, 1.0);
  }
  EXPECT_EQ(r.liftoffs, liftoffs_before);
}

TEST(Gait, StoppingDuringARampDownLetsThatPairSwing) {
  // A stance foot whose force bound is already ramping down is committed to its swing: keeping it
  // down would make its bound jump back up.
  const GaitParams p = trot();
  GaitRecorder r(p);
  for (int k = 0; k < 400; ++k) r.tick(true);
  while (!(r.gait.foot(kFL).stance && r.gait.foot(kFL).contact_ramp < 0.75 &&
           r.gait.foot(kFL).time_to_liftoff_s < 0.01)) {
    r.tick(true);
  }
  const auto liftoffs_before = r.liftoffs;
  while (r.gait.mode() != GaitMode::Standing) r.tick(false);
  EXPECT_EQ(r.liftoffs[kFL], liftoffs_before[kFL] + 1);
  EXPECT_EQ(r.liftoffs[kHR], liftoffs_before[kHR] + 1);
  EXPECT_EQ(r.liftoffs[kFR], liftoffs_before[kFR]);
}

TEST(Gait, ResumesTrottingWhenAskedAgainWhileStopping) {
  const GaitParams p = trot();
  GaitRecorder r(p);
  for (int k = 0; k < 400; ++k) r.tick(true);
  while (r.gait.foot(kFR).stance) r.tick(true);
  for (int k = 0; k < 5; ++k) r.tick(false);
  ASSERT_EQ(r.gait.mode(), GaitMode::Stopping);
  const auto liftoffs_before = r.liftoffs;
  for (int k = 0; k < 2 * GaitSchedule(p).periodTicks(); ++k) r.tick(true);
  EXPECT_EQ(r.gait.mode(), GaitMode::Trotting);
  for (int i = 0; i < kNumFeet; ++i) EXPECT_GE(r.liftoffs[i], liftoffs_before[i] + 1);
}

TEST(Gait, WithoutRampsContactsSwitchInOneTick) {
  GaitParams p = trot();
  p.contact_ramp_ticks = 0;
  GaitRecorder r(p);
  r.tick(true);
  r.tick(true);
  EXPECT_TRUE(r.gait.foot(kFL).liftoff);  // one tick after the request
  for (int k = 0; k < 600; ++k) {
    r.tick(true);
    for (int i = 0; i < kNumFeet; ++i) {
      EXPECT_EQ(r.gait.foot(i).contact_ramp, r.gait.foot(i).stance ? 1.0 : 0.0);
    }
  }
}

TEST(Gait, UpdateAllocatesNothing) {
  Gait gait(trot());
  test::AllocationScope scope;
  int stance = 0;
  for (int k = 0; k < 2000; ++k) {
    gait.update(k < 1500);
    stance += gait.foot(kFL).stance ? 1 : 0;
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_GT(stance, 0);
}

}  // namespace
}  // namespace quadarm::plan

namespace quadarm::plan {
namespace {

TEST(Gait, AHeldTickFreezesTheScheduleAndNothingLiftsOffOrTouchesDown) {
  // A foot still looking for the ground holds the clock: 100 held ticks in the middle of a trot
  // change no foot's stance, phase or timing, and the trot then resumes where it was.
  Gait gait(trot());
  gait.update(true);
  for (int k = 0; k < 200; ++k) gait.update(true);
  const int clock = gait.clockTick();
  const std::array<FootGait, kNumFeet> before = gait.feet();
  for (int k = 0; k < 100; ++k) {
    gait.update(true, /*hold=*/true);
    ASSERT_EQ(gait.clockTick(), clock) << "tick " << k;
    for (int f = 0; f < kNumFeet; ++f) {
      ASSERT_EQ(gait.foot(f).stance, before[f].stance) << "foot " << f;
      ASSERT_FALSE(gait.foot(f).liftoff || gait.foot(f).touchdown) << "foot " << f;
      ASSERT_DOUBLE_EQ(gait.foot(f).swing_phase, before[f].swing_phase) << "foot " << f;
    }
  }
  gait.update(true);
  EXPECT_EQ(gait.clockTick(), (clock + 1) % gait.schedule().periodTicks());
  // Held or not, a held tick of a standing gait stays standing.
  Gait standing(trot());
  standing.update(false, true);
  EXPECT_EQ(standing.mode(), GaitMode::Standing);
}

}  // namespace
}  // namespace quadarm::plan
