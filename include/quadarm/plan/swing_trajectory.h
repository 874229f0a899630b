#pragma once
// The reference of one swing foot from lift-off to its foothold, world frame.
//
// Horizontally (x, y): p = p_lo + (p_fh - p_lo) s(phi / e), with the quintic blend
// s(u) = u^3 (10 - 15 u + 6 u^2), phi = t / T in [0, 1], e the horizontal end phase (u clamped to
// [0, 1]): zero velocity and acceleration at lift-off and from phase e on, so that the foot comes
// down its last part vertically. Vertically: the same blend on each part, rising from the lift-off
// height to the apex max(z_lo, z_fh) + swing height over phases [0, a] and descending to z_fh -
// touchdown_depth over [a, 1], so the vertical velocity and acceleration are zero at lift-off, at
// the apex and at touchdown (C2). The apex phase a is mid-swing (1/2) unless the shape lets it
// come earlier (below). Velocity and acceleration carry the chain-rule factors 1/(a T) and
// 1/(a T)^2 on the rise, 1/((1 - a) T) and its square on the descent.
//
// A swing that comes down further than it rose (down a ramp: the foothold below the lift-off, or
// a touchdown depth) may peak earlier, at a = rise / (rise + descent) but not before the shape's
// apex_phase_min, so that both parts reach the same peak vertical speed (a quintic over height H in
// time tau peaks at 1.875 H / tau). With the apex at mid-swing, a 20 deg descent's front foot came
// down the swing height and the drop to its foothold in the swing's last 0.1 s; its calf extended
// at the bound of the joint-speed rows, and the QP took the rest of the foot's acceleration from
// the trunk: the planned support fell under 0.3 of the weight on most descending steps
// (docs/wbc.md).
//
// A swing may also be given its own shape (SwingShape): its apex height and earliest apex phase,
// and a retreat: over phases [0, retreat_phase] the foot first moves horizontally back to
// liftoff + retreat, then from there to the foothold over [retreat_phase, e], each leg the same
// quintic blend, so that the path stays C2. A riser hit (wbc/trot_stack.h) restarts the swing
// this way from where the foot hit: back off the riser's face, up over its edge, and on.
#include <Eigen/Core>

namespace quadarm::plan {

struct SwingParams {
  double swing_height_m =
      0.08;  // apex above the higher of lift-off and foothold (m); flat: 0.08-0.10
  // The descent aims this far below the foothold (m), so that a foot that lands late keeps
  // pressing towards the ground instead of hovering; 0 lands exactly on it.
  double touchdown_depth_m = 0.0;
  // The phase in (0, 1] at which the horizontal move ends. Before 1, a foot that lands early (a
  // contact sensed late in its swing ends it) lands at rest horizontally: ending at touchdown, a
  // 0.58 m recovery step landed at phase 0.87 still moving at 0.9 m/s and slid 1.4 cm.
  double horizontal_end_phase = 1.0;
};

// The shape of one swing, overriding the parameters' apex height, with its earliest apex phase
// (see the header comment).
struct SwingShape {
  double swing_height_m = 0.08;  // apex above the higher of lift-off and foothold (m)
  Eigen::Vector2d retreat_m = Eigen::Vector2d::Zero();  // the horizontal back-off (world, m)
  double retreat_phase = 0.0;  // the phase by which it is done: 0 (none) or in (0, e)
  // The earliest apex phase, in [0.1, 0.5]: 0.5 keeps the apex at mid-swing whatever the heights.
  // (Under 0.1 a rise would take under a tenth of the swing.)
  double apex_phase_min = 0.5;
};

// Position (m), velocity (m/s), acceleration (m/s^2) of the foot, world frame.
struct SwingSample {
  Eigen::Vector3d pos_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_m_s2 = Eigen::Vector3d::Zero();
};

// The quintic blend and its first two derivatives with respect to phi (clamped to [0, 1]).
struct Blend {
  double s = 0.0, ds = 0.0, dds = 0.0;
};
Blend quinticBlend(double phi);

class SwingTrajectory {
 public:
  // Throws std::invalid_argument (field, expected, actual) for a non-finite or negative
  // swing_height_m or touchdown_depth_m, or a horizontal_end_phase outside (0, 1].
  explicit SwingTrajectory(const SwingParams& params = {});

  // A new swing at lift-off. duration_s: the swing time (the gait's swing duration); must be
  // finite and > 0 and the points finite, else the call is refused (returns false, the
  // trajectory keeps its previous swing). Allocates nothing.
  bool start(const Eigen::Vector3d& liftoff_m, const Eigen::Vector3d& foothold_m,
             double duration_s);
  // The same with its own shape. Also refused: a non-finite or negative height, a non-finite
  // retreat, a retreat phase outside [0, horizontal_end_phase) (0 only without a retreat), or an
  // apex_phase_min outside [0.1, 0.5].
  bool start(const Eigen::Vector3d& liftoff_m, const Eigen::Vector3d& foothold_m, double duration_s,
             const SwingShape& shape);

  // The reference at swing phase phi (0 lift-off, 1 touchdown), clamped to [0, 1]: before the
  // start it holds the lift-off point, after the end the touchdown target, both at rest.
  SwingSample sample(double phi) const;
  // The same at time t_s since lift-off.
  SwingSample sampleAt(double t_s) const { return sample(t_s / duration_s_); }

  const Eigen::Vector3d& liftoff_m() const { return liftoff_; }
  const Eigen::Vector3d& foothold_m() const { return foothold_; }
  double duration_s() const { return duration_s_; }
  double apexHeight_m() const { return apex_z_; }      // world z at the apex
  double apexPhase() const { return apex_phase_; }     // in [0.1, 0.5]
  double touchdownHeight_m() const { return end_z_; }  // world z aimed at touchdown
  const SwingParams& params() const { return params_; }

 private:
  SwingParams params_;
  Eigen::Vector3d liftoff_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d foothold_ = Eigen::Vector3d::Zero();
  Eigen::Vector2d via_ = Eigen::Vector2d::Zero();  // where the retreat ends (lift-off without)
  double retreat_phase_ = 0.0;
  double duration_s_ = 1.0;
  double apex_z_ = 0.0;
  double apex_phase_ = 0.5;
  double end_z_ = 0.0;
};

}  // namespace quadarm::plan
