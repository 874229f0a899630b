#pragma once
// The trotting stack (paper section 3.2, Table 2), on the whole-body core's levels:
//   safe_set:        the trunk in a height band and within a tilt limit, and the capture point
//                    within the next step's reach (on two feet the CoM cannot stay over a
//                    support polygon; standing still on four it must, as in manipulation mode);
//   swing_feet_arm:  swing feet on their trajectories (22), and the arm's joints on their
//                    reference by joint PD as accelerations: held at their angles, or the IK of
//                    a world-fixed or heading-frame hand target (eq. 27, wbc/arm_target.h);
//   base_orientation (23): roll and pitch level, yaw integrated from the command;
//   momentum (24-26): the CoM follows the LIP MPC's reference, angular momentum damped.
// The gait (plan/gait.h) gives the contact schedule; its ramps scale each foot's normal-force
// bound around touchdown and lift-off. The LIP MPC (plan/lip_mpc.h) replans at the start of the
// trot and at every touchdown from the measured CoM, and gives the footholds of the next swing
// pair; between replans its CoM reference is the LIP from the measured state, so the momentum
// task's gains act on the error between the plan and the measured CoM. Standing (four feet, the
// gait stopped) is the same stack with the CoM reference settling over the support polygon's
// centre. See docs/wbc.md, "Trotting".
#include <array>
#include <limits>
#include <vector>

#include "quadarm/plan/foot_friction_cone.h"
#include "quadarm/plan/foothold_history.h"
#include "quadarm/plan/gait.h"
#include "quadarm/plan/lip_mpc.h"
#include "quadarm/plan/slope_speed_limit.h"
#include "quadarm/plan/swing_trajectory.h"
#include "quadarm/plan/terrain_estimate.h"
#include "quadarm/wbc/arm_target.h"
#include "quadarm/wbc/loco_tasks.h"
#include "quadarm/wbc/whole_body_core.h"

namespace quadarm::wbc {

struct TrotConfig : CoreConfig {
  // The regularisation's force_continuity at 0.98 (RegularisationWeights); the contact rows'
  // velocity gain at 50/s (CoreConfig): a foot landing early still moves (a hind foot meeting
  // a ramp mid-swing came down at 0.6 m/s), and a recovery step's foot slides; without the gain
  // the rows keep that velocity and the stance legs chase it (trot_soak seed 4's worst stance
  // slip was 6.3 cm at 0 and 2.2 cm at 50/s; 0 in manipulation, where it raised the soak's joint
  // limit counters). Its friction polygon has eight facets (FrictionParams), and its friction
  // coefficient is 0.45 (manipulation's 0.4; both under every scene's terrain, checked when a
  // scenario runs): trotting up 20 deg at 0.4, no stance foot's
  // cone left room for the forward push of the steps' second halves (0.4 is 21.8 deg about a
  // normal 20 deg off the vertical), and the climb stopped at the ramp's foot.
  TrotConfig();
  // Period 0.5 s: on a 20 deg ramp at mu 0.45 a stance foot behind the CoM can push forward at
  // most 4.2 deg past the vertical (the cone's half-angle 24.2 deg less the ramp's 20), so the CoM
  // may lead the ZMP by only h tan(4.2 deg) = 3.3 cm, and a foot ahead of it brake as little. At
  // 0.3 m/s each 0.3 s step of a 0.6 s period carried the CoM 9 cm, from 4.5 cm behind the ZMP to
  // 4.5 cm ahead: two of five slope20 variants stalled on the way up. With 0.25 s steps four of
  // five cross the course. On flat ground it tracks better too (trot_flat's velocity error 0.022
  // against 0.034 m/s at 0.6 s).
  // Duty 0.6 so that the two pairs overlap by 25 ticks, longer than the 20-tick contact ramps
  // (at duty 0.5 one pair would ramp down while the other is still in the air). 20 ticks: the
  // force bound rises by 15 N a tick; with 10 ticks a landing foot's force, which follows its
  // bound, stepped the leg's torques by up to 15 % of their limits each tick.
  plan::GaitParams gait{0.5, 0.6, {0.0, 0.5, 0.5, 0.0}, 0.002, 20};
  // step_duration_s is set to half the gait period. Steps of up to 0.25 m along x and 0.2 across,
  // footholds within 0.2 m of the nominal: METHOD.md's 0.15 / 0.10 and 0.15 leave no margin at
  // 0.5 m/s forward (0.15 m a step), none to correct with at 0.3 m/s sideways (the lateral trot
  // diverged and fell), and too little for a 100 N x 0.1 s side push (0.33 m/s; it fell with
  // 0.15 m, recovers in two steps with 0.2 m); 0.25 along x lets the MPC brake from the
  // overshoot of a fast start while turning (0.2: the speed ran away to 1 m/s in trot_soak seed 1).
  // The ZMP's step bound is wider, 0.4 and 0.35 m: the reach disks, which move with the CoM
  // predicted at mid-stance, are the legs' real limit. With 0.25 / 0.2 a 100 N push along the
  // direction of travel needed a ZMP step of 0.22 m, above 0.2, while each foothold was still
  // inside its disk, and the trot ran away (trot_soak seeds 2, 3, 5 fell at 245, 194 and 88 s;
  // with the wider bound they stand the 600 s, and trot_flat's figures are unchanged).
  plan::LipMpcParams mpc = [] {
    plan::LipMpcParams p;
    p.max_step_m = {0.4, 0.35};
    p.foot_reach_radius_m = 0.2;
    return p;
  }();
  // The ZMP's roll along each stance diagonal within its step (plan/lip_mpc.h), as a fraction
  // of the command's projection onto it: off. At 0.5 (walking forward the CoM then sweeps 63 % of
  // a fixed ZMP's +-v T / 2 about it) the random operator on the slope fell as often as without
  // (19 of 160 seeds against 18; 5 of 160 at 0.1-0.3 m/s both) and got further (progress
  // quartiles 3.09 / 4.44 / 5.24 m on seeds 0-79 against 2.07 / 4.16 / 5.04), with less torque
  // chatter (slope20 119 ticks against 195, trot_flat 51 against 83); but with 80 N pushes every
  // 4-10 s added it fell in 40 of 180 seeds against 24. Scaled down as the CoM's velocity leaves
  // the command (to 0 at 0.2 m/s off): 22 of 160 and 20 of 180. At 1.0: 17 of seeds 0-79 fell
  // (8 at 0.5). docs/wbc.md, "Blind terrain".
  double zmp_roll = 0.0;
  bool com_height_from_stand = true;  // h = the CoM height above the feet at the model's stand pose
  // Lands exactly at the foothold (the stance feet's contact height): aiming below it pressed a
  // foot into the ground before its scheduled touchdown, with a force the controller did not
  // know, which it then took over in one tick.
  // The horizontal move ends at phase 0.85: the feet land at rest even when they land early.
  plan::SwingParams swing{0.08, 0.0, 0.85};
  // Flat and ramp swings that come down further than they rose peak earlier, down to this phase
  // (plan/swing_trajectory.h): with the apex at mid-swing, slope20's descending front feet came
  // down at their calves' speed bound, and the QP took the rest of their acceleration from the
  // trunk's support: 81 planned-fall ticks in slope20, 11 at 0.4, the same at 0.3. Stepped
  // swings keep mid-swing (below): at 0.4 there too, 2 of the 18 other stairs variants fell
  // against none at 0.5. As it is, 1 of those 18 falls (the 12 cm risers at 0.25 m/s, which fail
  // most often anyway), and 55 of the wider 60 stairs variants pass against 54 (docs/wbc.md).
  double swing_apex_phase_min = 0.4;
  PointGains swing_gains{350.0, 37.0};
  PoseGains orientation_gains{0.0, 0.0, 400.0, 40.0};
  MomentumGains momentum_gains;
  PointGains arm_gains{400.0, 40.0};
  // The arm's reference: hold, chicken head, heading frame. The hand's position counts more than
  // its orientation (0.1 m/rad): walking back from a forward hand brought j5 to its band, and
  // with equal weights the IK gave up 3 cm of position to keep the orientation.
  ArmTargetParams arm = [] {
    ArmTargetParams p;
    p.ik.orientation_weight_m_rad = 0.1;
    return p;
  }();
  // The heading frame's origin follows the shaped command and is pulled toward the measured base
  // at this rate (1/s), so that a heading-frame hand target moves smoothly with the walk, not
  // with the trunk's sway, and does not drift away from the robot.
  double heading_frame_pull_1_s = 2.0;
  SafeSetParams safe_set{0.30, 0.47, 0.35, 0.05, 0.10};
  // The capture point's rows in the safe set (SafeSetParams::capture_max_m: the MPC's step
  // bound). On two feet a capture point past them cannot be brought back (the ZMP cannot pass
  // it); their slack then asks for the strongest braking the feet allow. They are a last resort:
  // in trot_soak and trot_push they never act.
  bool capture_point_bound = true;
  // Blind terrain following (issue 11): a plane through the last footholds (plan/
  // terrain_estimate.h). The CoM's height reference is com height above it, measured along its
  // normal; the trunk's pitch and roll references, and the safe set's tilt band, follow its
  // slope; the swing feet land at its height under the foothold; the friction polygons take its
  // normal while it fits the footholds. The references follow a plane that moves toward each new
  // fit with this time constant (s), so that a touchdown does not step them.
  // The plane is fitted through each foot's latest foothold: through two of each, at the top of
  // the ramp the front feet's footholds on the ramp kept the trunk pitched for the ramp while the
  // front feet stood on the flat, and the front knees straightened to their stops.
  plan::TerrainParams terrain = [] {
    plan::TerrainParams p;
    p.footholds_per_foot = 1;
    return p;
  }();
  // 0.02 s (10 ticks, half the contact ramp): at 0.3 s the references lagged 9 cm of travel at
  // 0.3 m/s behind the plane, and at a ramp's top the CoM's height target still climbed the ramp
  // while the feet stood on the flat (knees at their stops, hind feet sliding 12-15 cm). Over
  // eight slope20 variants (0.25-0.4 m/s, two start times) 5 fell at 0.3 s, 2-4 at any constant
  // from 0.002 to 0.05 s. On flat ground the plane moves only with the footholds' height noise
  // (millimetres), and the flat trots' figures stay within 1e-3 of theirs.
  double terrain_filter_s = 0.02;
  // Each foot's own ground, for its friction normal and its landing height: the slope of its
  // chord, from the foothold where its last chord ended to its new one, along the heading,
  // forward or back as it stepped (TrotStack::runDirection; chords of
  // at least foot_slope_min_step_m, so short steps add up to one; slopes under
  // foot_slope_deadband count as level), the plane's slope across the heading explaining the
  // step's sideways part (a diagonal step's run is its part along the heading, so a step 5 cm
  // forward and 20 cm sideways divides its height noise by 5 cm: on flat ground, turning in place
  // in trot_flat, one foot read 0.03 rad once). The plane alone is a blend
  // at a ramp's foot or top (the hind feet on the flat, the front ones on the ramp): it tilted
  // 4-9 deg while the front feet stood on 20 deg and pushed outside their true cones (slid
  // 0.15 m), and it put the hind feet's landings 1-4 cm above the floor. A foot's friction cone
  // holds on every ground from its chord to as far again past it (plan/foot_friction_cone.h),
  // narrowed at most foot_narrow_max_rad: a foot whose two footholds straddle the ramp's edge
  // reads 9 deg on 20. (The cone about the chord narrowed by the whole turn of its normal, before,
  // left no vertical load on the second step up the ramp, and the climb braked to a stop.)
  // Where another foot has stood ahead of a landing foot, on its line (the front feet have been
  // where the hind ones land, walking forward), the ground there is known: the foot's cone is
  // the one common to its chord and the ground from it to that foothold (the nearest from
  // foot_ahead_min_m to foot_ahead_max_m along that line and within foot_ahead_lateral_max_m
  // across; the height it differs by across the line is taken off with the plane's side slope),
  // and that ground gives its next landing height. From its own chord alone, a hind foot stepping
  // from the flat onto a ramp just past its foot (the edge 80 % of the way along its step) read
  // 6 deg for 20, and its cone let it push forward 10 deg past the vertical where the ramp allows
  // 4: it slid 3.5 cm. 0.1 m at the least: over 5 cm, 1.5 mm of touchdown height error passed the
  // deadband. Only footholds of sensed contacts count for the other feet: a search that gave up
  // in the air is not ground.
  double foot_ahead_min_m = 0.1;
  double foot_ahead_max_m = 0.35;
  double foot_ahead_lateral_max_m = 0.06;
  // A chord's run counts along the heading (forward or back), not across: stepping in place at
  // the ramp's foot after a stop, a hind foot's chord that had wandered sideways tilted its cone
  // 14 deg to the side on flat floor, where it held only its 5 N floor (the HQP planned 60 N of
  // support), and the trot slid down the ramp. The random operator on the slope (tools/
  // seed_sweep sweeps/slope20_random.yaml, 160 seeds) met its expectations in 137 runs against
  // 128; at 0.1-0.3 m/s in 151 against 138. A walk straight sideways updates no chord: its feet
  // keep the ground of their last forward or backward step.
  double foot_slope_min_step_m = 0.05;
  double foot_slope_deadband = 0.03;
  double foot_narrow_max_rad = 0.2;
  // Touchdown events from the foot contact sensors (RobotState::foot_contact), when the state has
  // them. A contact sensed in a swing's second half (phase >= early_touchdown_min_phase) ends the
  // swing: the foot is a stance foot from then on, its force bound ramping in from that tick, and
  // its position is the foothold the terrain estimate gets. A foot not in contact within
  // late_touchdown_grace_ticks of its scheduled touchdown (a swing lands at zero speed, and the
  // sensor, one tick late, needs its threshold's force: on flat ground most feet are seen 2-4
  // ticks after the schedule) is late: the ground is lower than expected. Its reference goes on
  // straight down from the swing's planned landing (not from the foot, which may lag it),
  // accelerating at late_touchdown_acc_m_s2 up to late_touchdown_speed_m_s, for at most
  // late_touchdown_depth_m; then it is a stance foot whatever the sensor says. Starting from a
  // foot held 3 cm up by its calf on a tread's nose instead: 29 of 30 stairs variants passed
  // (today 30 of 30), with a fifth fewer 300 N catches (docs/wbc.md, "The way down, measured").
  // A landed foot, for the late test, reads more than late_touchdown_force_N: less than the
  // switch's threshold, because a foot that lands on time is loaded slowly by its ramp; a
  // false reading there only keeps the schedule. The early test uses the switch: in a swing,
  // noise above a lower threshold would end swings in the air.
  double early_touchdown_min_phase = 0.5;
  // Late as soon as the controller has asked the foot for late_touchdown_asked_N and the sensor
  // reads nothing; at the latest after the grace. On flat ground a foot that landed on time but
  // was not loaded yet read under 8 N for 8 ticks and more after a push (12 of 72 swings in
  // trot_push), and extending those pressed it into the ground.
  int late_touchdown_grace_ticks = 25;
  double late_touchdown_force_N = 8.0;
  double late_touchdown_asked_N = 30.0;
  // While a foot searches, the schedule waits and the robot stands on three feet with its CoM
  // running on: the search must be quick. At 0.4 m/s a foot aiming 9 cm above the slope20
  // plateau (its own ground extrapolated the ramp across the edge) searched for 0.23 s, the CoM
  // ran from 0.3 to 0.76 m/s and the trot fell; at 1.2 m/s it takes about 0.1 s. The depth: a step
  // of 0.3 m over the edge of a 20 deg ramp lands 11 cm below the plateau's extrapolation (0.08
  // m left the foot a stance foot in the air). And blind, the first step down off a landing or a
  // ledge is searched for from the landing's height, with the foot 4-5 cm behind its reference:
  // 0.12 m ended the search at a 12 cm tread's height, and 0.12 or 0.17 m left a foot 2-5 cm
  // above the floor below a 15 cm ledge. With 0.2 m, 62 of 80 random operators crossed 12 cm
  // stairs against 51; on the 10 cm stairs and the slope the same seeds fell (docs/wbc.md).
  double late_touchdown_acc_m_s2 = 20.0;
  double late_touchdown_speed_m_s = 1.2;
  double late_touchdown_depth_m = 0.2;
  // Steps (issue 11). A contact sensed in a swing's first half (from riser_hit_min_phase, past
  // the lift-off's own contact, to early_touchdown_min_phase) is a riser hit, not a touchdown:
  // the swing restarts from where the foot is (plan::SwingShape), backing riser_retreat_m off
  // along its step, rising riser_retry_height_m above the hit (or the landing, the higher), and
  // landing at least riser_landing_past_hit_m beyond the hit, over riser_retry_duration_s; the
  // schedule waits for it, as for a late foot. At most riser_retries_max per swing: a foot still
  // blocked then goes on as planned.
  double riser_hit_min_phase = 0.1;
  double riser_retreat_m = 0.03;
  double riser_retreat_phase = 0.25;  // the retreat is done by this phase of the retry
  double riser_retry_height_m = 0.12;
  double riser_landing_past_hit_m = 0.08;
  double riser_retry_duration_s = 0.2;
  int riser_retries_max = 2;
  // A hit this far above the foot's last foothold (m) is a riser going up: stepped ground, and
  // not a descent. A lower one (a toe grazing the edge it steps off) changes neither.
  double riser_rise_min_m = 0.02;
  // Stepped ground: after a riser hit, or a foot's step whose height change is at least
  // step_rise_min_m and steeper than step_slope_min_rad (no ramp the feet could climb at mu: a
  // tread-to-tread step), for stepped_memory_s of commanded motion: the memory does not run
  // while the operator asks for none (standing or stepping in place on the stairs for 3 s let it
  // lapse, and the next start swung the flat 0.08 m into the risers: a random operator that
  // stopped mid-flight ran up at 0.85 m/s and fell). There every swing rises stepped_swing_height_m
  // (a 10 cm riser with room; on the flat, 0.14 m in a 0.2 s swing chattered), and each foot's
  // ground is level where it stands (a tread): a vertical friction cone, and landing at its
  // last foothold's height (the chord from one tread to the next tilted the cones 20 deg, and the
  // feet could not push the trunk up the steps); and a foot not sensed at its scheduled
  // touchdown searches at once, without late_touchdown_grace_ticks (a step down is likely).
  // 0.45 rad (tan 0.48): steeper than atan(mu) = 0.42 for mu 0.45, and than the 20 deg ramp
  // (tan 0.36), whose steps never read steeper than the ramp; at 0.6 rad a 10 cm step down in a
  // 0.3 m/s step (15 cm, tan 0.67 < tan 0.6 = 0.68) was not seen as one, the descent was
  // searched for, and all three 0.3 m/s descents ran away (all 12 variants pass at 0.45).
  double step_rise_min_m = 0.05;
  double step_slope_min_rad = 0.45;
  double stepped_memory_s = 3.0;
  double stepped_swing_height_m = 0.14;
  // A swing that starts on stepped ground tracks its reference relative to the trunk's planned
  // motion until its scheduled touchdown (wbc/loco_tasks.h, updateSwingFootTask with
  // trunk_relative). Its calf runs near its speed limit (a 0.14 m swing in 0.2 s, or a descent's
  // 0.1 m aimed below the tread), and where the speed row stopped it the full rows of (22) threw
  // the trunk: in stairs10_up_down 45 % of the torque chatter. Relative to the trunk, that run's
  // chatter fell from 749 to 273 ticks, and 54 of 60 stairs variants (6 scenes x 5 starts
  // x 2 speeds) passed against 50. A search for a late tread keeps the paper's rows: it must find
  // the ground where it is (relative to the trunk, 4 of 10 six-step descents ran away). Flat and
  // ramp swings keep them too: relative to the trunk, a 20 deg ramp's feet landed with the
  // trunk's unplanned motion in their velocity and slid (slope20's slip 0.01 -> 0.04-0.19 m).
  bool stepped_swings_trunk_relative = true;
  // Going down (the last tread step went down), the swings keep the flat height and aim this
  // much below the foot's last tread, so that a foot finds the next tread in its swing: searching
  // for it after the schedule's touchdown, the CoM ran on over the stance feet behind and the
  // trot ran away down the steps (4-6 of 12 descents at 0.15-0.3 m/s fell; 9 of 9 at 0.15-0.25
  // pass aiming 0.1 m lower). On a tread at the expected height the foot lands early (phase
  // about 0.7), which the contact sensor ends the swing at.
  double stepped_descent_aim_m = 0.1;
  // A base velocity command below these norms counts as zero (m/s, rad/s).
  double walk_threshold_m_s = 1e-3;
  double walk_threshold_rad_s = 1e-3;
  // After the command ends the gait keeps stepping while the CoM moves faster than this (m/s):
  // stopping on four feet with the CoM still moving is what tips a trot over (docs/planning.md).
  double stop_speed_m_s = 0.05;
  double stop_yaw_rate_rad_s = 0.1;  // and while the base turns faster than this
  // Standing, the CoM reference settles over the support polygon's centre, critically damped.
  double stand_settle_rad_s = 4.0;
  // Velocity feedback around the MPC: at each replan the mean CoM velocity of the step just
  // ended (its displacement over its duration) is compared with the command that step had, and
  // this fraction of the error is added to a bias on the command the MPC receives. It removes
  // the steady offset the model's errors leave (measured: about -0.03 m/s along x, whatever the
  // direction, from the arm's mass ahead of the hips). The bias is clamped, only acts while a
  // velocity is commanded, and is kept across commands (the offset is the robot's, not the
  // command's).
  // Not across (0 m/s): a lateral bias learned while accelerating made the sideways trot
  // overshoot to 0.6 m/s and fall; without it the lateral error is about 0.035 m/s.
  // Push recovery: when the measured CoM velocity leaves the plan's by more than this (m/s),
  // the MPC replans at once from the measured state instead of waiting for the next touchdown,
  // and each swing foot early enough in its swing (phase below retarget_max_phase) is steered to
  // its new foothold: a quintic correction from the current phase to the swing's horizontal end
  // phase (below; retarget_max_phase must end 0.1 before it), so the foot's
  // reference stays continuous in position, velocity and acceleration. A push that lasts longer
  // than the detection (a 100 N push is seen after about 45 ms of its 100) leaves the plan again:
  // each further replan adds a correction on top (up to kMaxSwingCorrections per swing), from the
  // landing the earlier ones aimed at to the new foothold; with one correction a swing landed
  // where the push's first half sent it.
  // A correction's horizontal move ends with the swing's, at swing.horizontal_end_phase: ending
  // at touchdown, a correction begun at phase 0.7 moved the foot at 2.5 m/s 1 cm above the
  // ground; it landed early, still moving, and slid 1.7 cm before its contact rows stopped it
  // (trot_soak seed 5).
  double replan_velocity_error_m_s = 0.15;
  double retarget_max_phase = 0.7;
  double velocity_feedback_gain = 0.3;
  double velocity_feedback_max_error_m_s = 0.1;  // steps off by more teach the bias nothing
  // The operator's base velocity reaches the MPC through an acceleration limit: from rest to
  // 0.5 m/s in 0.5 s. A step to 0.43 m/s while turning at 0.57 rad/s overshot to 0.65 m/s, where
  // the step bound saturated and the trot ran away.
  double command_acc_max_m_s2 = 1.0;
  double command_yaw_acc_max_rad_s2 = 2.0;
  // After a slope, the walking speed its steepest ground lets a fixed-ZMP trot brake at
  // (plan/slope_speed_limit.h), on the command and on the command plus velocity bias that the MPC
  // follows. It holds until the robot has walked slope_memory_m on ground no steeper than
  // slope_level_rad, and not while the ground rises along the walk by more than that: climbing,
  // the trot brakes by leaning onto the slope, and the bias learned there carries a slow climb.
  // Why: blind, a trot that climbed a ramp at 0.4 m/s reached the far ramp's edge at 0.45-0.48
  // m/s, and there it could not brake. A 0.2 m/s command given as soon as the plane showed the
  // descent still left the plan's CoM reference accelerating from 0.43 to 0.68 m/s. The bound is
  // 0.266 m/s on 20 degrees at this trot's mu, h and T. The allowance walks at 1.13 times that,
  // 0.30 m/s, the speed slope20's must-show asks for. A limit of 0.27, 0.30 or 0.33 m/s met 75-79
  // of 80 random operators where main met 70-72. At 1.15 (0.31 m/s), slope20's planned falls
  // went from 14 to 38, against its guard of 25. Stepped ground does not count: its treads are
  // level (stepped_memory_s).
  double slope_speed_allowance = 1.13;
  double slope_speed_min_m_s = 0.1;
  double slope_memory_m = 3.0;
  double slope_level_rad = 0.1;
  Eigen::Vector3d velocity_bias_max{0.08, 0.0, 0.2};  // m/s, m/s, rad/s
};

class TrotStack final : public TaskStack {
 public:
  TrotStack(const model::RobotModel& model, const TrotConfig& config);
  std::vector<qp::Task> makeLevels() const override;
  void reset(const model::RobotDynamics& dyn, const model::VectorQ& q) override;
  void updateContacts(const model::RobotDynamics& dyn, const control::RobotState& state,
                      const control::OperatorCommand& op, const VectorY* last,
                      Contacts& contacts) override;
  void updateLevels(const TickContext& tick, std::span<qp::Task> levels) override;
  void writeTracking(control::TrackingDiagnostics& tracking) const override;

  const plan::Gait& gait() const { return gait_; }
  const plan::LipMpc& mpc() const { return mpc_; }
  const PointReference& comReference() const { return com_ref_; }
  const ArmTarget& arm() const { return arm_; }
  const plan::TerrainEstimate& terrain() const { return terrain_; }
  // The friction cone a foot (0-3) stands in, from its own ground (TrotConfig::foot_*).
  const plan::FootFrictionCone& footCone(int foot) const { return foot_ground_[foot].cone; }
  // Replans between touchdowns, triggered by a CoM velocity off its plan (a push).
  long midStepReplans() const { return mid_step_replans_; }

 private:
  void replan(const model::RobotDynamics& dyn);
  // Replans mid-step after a push and steers the swing feet to the new footholds.
  void replanAfterDisturbance(const model::RobotDynamics& dyn);
  PointReference swingReference(int foot) const;
  void updateVelocityBias(const model::RobotDynamics& dyn);
  void updateComReference(const model::RobotDynamics& dyn);
  void updateHeadingFrame(const model::RobotDynamics& dyn);
  double forceBoundScale(double ramp) const;

  TrotConfig config_;
  plan::Gait gait_;
  plan::LipMpc mpc_;
  plan::SlopeSpeedLimit slope_speed_;  // after mpc_: built from its height and step
  // The limit on this tick's command (m/s; +infinity: none, or climbing).
  double speed_limit_m_s_ = std::numeric_limits<double>::infinity();
  plan::LipMpcInput mpc_in_;
  std::array<plan::SwingTrajectory, control::kNumFeet> swing_;
  std::array<PointReference, control::kNumFeet> foot_ref_{};
  // A swing foot's steering toward a foothold replanned in flight: added to its trajectory.
  struct SwingCorrection {
    Eigen::Vector3d delta_m = Eigen::Vector3d::Zero();  // at touchdown, along the foot's ground
    double phase0 = 0.0;                                // the swing phase it started at
  };
  static constexpr int kMaxSwingCorrections = 3;
  struct SwingCorrections {
    std::array<SwingCorrection, kMaxSwingCorrections> items{};
    int count = 0;
    Eigen::Vector3d total_m() const;  // the sum of the deltas: where the landing moved to
  };
  std::array<SwingCorrections, control::kNumFeet> correction_{};
  int ticks_since_plan_ = 0;
  long mid_step_replans_ = 0;
  std::array<bool, control::kNumFeet> scheduled_touchdown_{};
  double t_s_ = 0.0;
  Eigen::Vector3d shaped_command_ = Eigen::Vector3d::Zero();  // the acceleration-limited one
  double yaw_ref_rad_ = 0.0, yaw_rate_ref_rad_s_ = 0.0;       // the base's yaw reference
  Eigen::Vector3d command_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_bias_ = Eigen::Vector3d::Zero();  // added to the MPC's command
  // The last replan: time, CoM, base yaw and the command it planned for.
  bool have_plan_ = false;
  double plan_t_s_ = 0.0, plan_yaw_rad_ = 0.0;
  Eigen::Vector3d plan_com_m_ = Eigen::Vector3d::Zero(), plan_command_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d previous_plan_command_ = Eigen::Vector3d::Zero();
  PointReference com_ref_;
  PoseReference orientation_ref_;
  double com_height_m_ = 0.45;  // above the ground plane, along its normal
  // The ground: the estimate, and the plane the references follow (z = a + g.xy), filtered.
  plan::TerrainEstimate terrain_;
  double ground_a_m_ = 0.0;
  Eigen::Vector2d ground_gradient_ = Eigen::Vector2d::Zero();
  double groundAt(const Eigen::Vector2d& xy_m) const {
    return ground_a_m_ + ground_gradient_.dot(xy_m);
  }
  Eigen::Vector3d groundNormal() const;
  void updateGround();
  // The ground's rise along the heading yaw_rad (rad, > 0 uphill ahead): the trunk's nose-up
  // pitch reference.
  double groundRise_rad(double yaw_rad) const;
  // The speed limit for walking at this heading-frame velocity: the slopes' limit, or none while
  // the ground rises along it (TrotConfig::slope_speed_allowance).
  double speedLimit_m_s(const Eigen::Vector2d& heading_velocity_m_s) const;
  // The trunk's orientation reference: the yaw reference, pitched and rolled with the ground.
  Eigen::Matrix3d terrainOrientation(double yaw_rad) const;
  SafeSetParams safe_set_;  // config_.safe_set with its tilt band centred on the ground's slope
  // Standing, the CoM rows come on only once the CoM is over the feet (inside the margin): a
  // trot that stops with its CoM still outside would otherwise be pulled in within 0.1 s.
  bool com_rows_on_ = false;
  struct FootGround {
    Eigen::Vector3d foothold_m = Eigen::Vector3d::Zero();    // its last
    Eigen::Vector3d chord_base_m = Eigen::Vector3d::Zero();  // where its last chord ended
    Eigen::Vector2d gradient = Eigen::Vector2d::Zero();      // (dz/dx, dz/dy) from it on
    plan::FootFrictionCone cone;                             // its friction cone
  };
  std::array<FootGround, control::kNumFeet> foot_ground_{};
  // The feet's recent sensed footholds, for the ground ahead of a landing foot.
  plan::FootholdHistory history_;
  // The ground's gradient along `along` (unit) from a step of `step` (m), with the plane's across
  // it; along.dot(step) must be positive and not small.
  Eigen::Vector2d stepGradient(const Eigen::Vector3d& step, const Eigen::Vector2d& along) const;
  // A touchdown of `foot` at p: the terrain plane's and the foot's own ground. sensed: its
  // contact was felt (not a search that gave up); only those are ground for the other feet.
  void addFoothold(int foot, const Eigen::Vector3d& p_m, bool sensed = true);
  // What each foot really does, from the contact sensors, against the gait's schedule.
  struct TouchdownState {
    int early_ticks = 0;        // > 0: landed this many ticks before its scheduled touchdown
    bool early_ramp = false;    // its force bound still ramps from the early landing
    int late_ticks = 0;         // > 0: extending its swing down past the scheduled touchdown
    double late_depth_m = 0.0;  // how far below the planned landing the extension is
    double late_speed_m_s = 0.0;
    int late_ramp_ticks = 0;  // > 0: landed late this many ticks ago, its bound ramping in
    int unsensed_ticks = 0;   // > 0: in the schedule's stance this many ticks, not yet sensed
  };
  std::array<TouchdownState, control::kNumFeet> touchdown_{};
  // A swing restarted after a riser hit: its own clock, while > 0, instead of the schedule's.
  struct RiserRetry {
    int ticks = 0;              // > 0: its clock (1 on the restart's tick)
    int count = 0;              // restarts in this swing
    bool left_contact = false;  // the foot has been off the riser since the restart
  };
  std::array<RiserRetry, control::kNumFeet> retry_{};
  // This foot's swing started on stepped ground: it tracks relative to the trunk's planned motion
  // until its scheduled touchdown (set at the swing's start, so that a swing keeps one kind of
  // rows from lift-off to its scheduled touchdown).
  std::array<bool, control::kNumFeet> swing_trunk_relative_{};
  double stepped_s_ = 0.0;     // > 0: on stepped ground for this much longer (s)
  bool stepped_down_ = false;  // its last tread step went down, the way the trot walks
  // The swing phase the foot's reference runs on: the retry's, or the schedule's.
  double swingPhase(int foot) const;
  // False (nothing changed) if the restarted swing is refused.
  bool startRiserRetry(int foot, const Eigen::Vector3d& hit_m);
  // The heading's unit direction (world, horizontal): the yaw reference's.
  Eigen::Vector2d headingDirection() const;
  // A horizontal vector in the heading frame (the yaw reference's), in the world.
  Eigen::Vector2d worldFromHeading(const Eigen::Vector2d& v) const;
  // The unit direction of a horizontal step (m), or the heading's for a step in place.
  Eigen::Vector2d stepDirection(const Eigen::Vector2d& step_m) const;
  // The heading's direction, reversed for a step (m) that went back along it by more than a
  // step in place: the line a foot's ground is read along.
  Eigen::Vector2d runDirection(const Eigen::Vector2d& step_m) const;
  // A step from a foot's last foothold to p: a tread-to-tread one (stepped ground).
  bool isTreadStep(const Eigen::Vector3d& from_m, const Eigen::Vector3d& to_m) const;
  std::array<int, control::kNumFeet> touchdown_event_{};  // this tick's (TrackingDiagnostics)
  std::array<std::array<double, control::kNumFeet>, 2>
      asked_fz_N_{};  // last tick's, the one before
  // Applies the sensed touchdown events to the schedule's contacts (updateContacts).
  void applyTouchdownEvents(const model::RobotDynamics& dyn, const control::RobotState& state,
                            Contacts& contacts);
  // A swing extended past its scheduled touchdown: straight down from where it was to land.
  PointReference lateSwingReference(int foot) const;
  // The base acceleration the trunk's own levels ask for (v's base part: world linear, base-frame
  // angular): the CoM's momentum command and the orientation's, as the trunk-relative swings'
  // feed-forward.
  Eigen::Matrix<double, 6, 1> plannedTrunkAcceleration(const model::RobotDynamics& dyn,
                                                       const model::VectorV& v) const;
  ArmTarget arm_;
  HeadingFrame heading_;
  Eigen::VectorXd arm_q_ref_, arm_qd_ref_;  // arm_'s, sized for updateJointPdTask
  Eigen::Vector3d ee_pos_m_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d ee_R_ = Eigen::Matrix3d::Identity();
  qp::Task swing_task_, arm_task_;  // the parts of swing_feet_arm
  Eigen::Vector3d com_pos_m_ = Eigen::Vector3d::Zero(), com_vel_m_s_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d base_pos_m_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d base_R_ = Eigen::Matrix3d::Identity();
};

}  // namespace quadarm::wbc
