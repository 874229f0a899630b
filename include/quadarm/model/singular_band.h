#pragma once
// The arm's kinematic singularities as joint-angle bands, the one definition shared by the
// whole-body controller (its joint-limit task, wbc/tasks.h) and the planners (the arm IK,
// plan/arm_tracking_ik.h): both keep a banded joint on the side of its singular value it
// starts on.
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "quadarm/control/robot_state.h"

namespace quadarm::model {

// A kinematic singularity of one joint: the arm is singular where the joint is at center (mod
// period, 0 for a single one). Near it an end-effector task asks for unbounded joint rates, and
// crossing it flips the inverse-kinematics branch (the elbow or wrist flips). The joint is kept
// on the side it is on at reset, half_width away.
struct SingularBand {
  int joint = 0;  // 0..17
  double center_rad = 0.0;
  double period_rad = 0.0;  // 0: a single singular value; 2 pi for a continuous joint
  double half_width_rad = 0.25;
};

// The Jaco-2 arm's: elbow stretched (j3 = pi) and wrist axes j4, j6 aligned (j5 = 0 mod 2 pi).
inline constexpr std::array<SingularBand, 2> kArmSingularBands = {
    SingularBand{control::kFirstArmJoint + 2, std::numbers::pi, 0.0, 0.25},
    SingularBand{control::kFirstArmJoint + 4, 0.0, 2.0 * std::numbers::pi, 0.25}};

// The interval (rad) a banded joint at q_rad may move in without reaching the band: between the
// two singular values around q_rad for a periodic band, or on q_rad's side of a single one (the
// other end unbounded). A q_rad inside the band gives an interval that excludes it.
struct JointInterval {
  double min_rad = -std::numeric_limits<double>::infinity();
  double max_rad = std::numeric_limits<double>::infinity();
};
inline JointInterval bandSide(const SingularBand& b, double q_rad) {
  JointInterval side;
  if (b.period_rad > 0.0) {
    const double below =
        b.center_rad + std::floor((q_rad - b.center_rad) / b.period_rad) * b.period_rad;
    side.min_rad = below + b.half_width_rad;
    side.max_rad = below + b.period_rad - b.half_width_rad;
  } else if (q_rad < b.center_rad) {
    side.max_rad = b.center_rad - b.half_width_rad;
  } else {
    side.min_rad = b.center_rad + b.half_width_rad;
  }
  return side;
}

}  // namespace quadarm::model
