#pragma once
// How fast a blind trot may walk after a slope (issue 11). In a trot step with one fixed ZMP
// the CoM sweeps from v T / 2 behind the ZMP to v T / 2 ahead of it. For half of each step the
// ground force leans back, by up to atan(v T / 2h) from the vertical. Walking down ground of slope
// theta, a cone of mu leaves only atan(mu) - theta of backward lean (4.2 degrees on 20 at mu
// 0.45). So a steady descent brakes only up to
//   v_brake = 2 h tan(atan(mu) - theta) / T,
// and above that the trot gains speed downhill whatever it is asked (docs/wbc.md, "Blind
// terrain"). A blind robot sees a descent only once a foot stands on it, and on the slope it is
// too late to slow down. So after any slope this limit remembers the steepest ground and holds
// the walking speed to allowance x v_brake of it. It forgets once the robot has walked memory_m
// on ground no steeper than level_rad. Fixed-size state: nothing allocates.
#include <limits>

#include <Eigen/Core>

namespace quadarm::plan {

struct SlopeSpeedLimitParams {
  double mu = 0.45;               // the trot's friction coefficient (its cones')
  double com_height_m = 0.45;     // h, the LIP's height
  double step_duration_s = 0.25;  // T, one trot step (half the gait period)
  // The multiple of v_brake that is allowed. The trot's mu is a margin under the ground's (0.45
  // on 0.5), and a step's ZMP may shift within its pair's support line, so the trot still brakes
  // a little faster than v_brake. TrotConfig::slope_speed_allowance has the measurements.
  double allowance = 1.13;
  double speed_min_m_s = 0.1;  // the floor: on ground steeper than atan(mu) the trot still walks
                               // (the terrain plane reads up to 0.5 rad, past atan(0.45) = 0.42)
  double memory_m = 3.0;       // the level walking after which a slope is forgotten (m)
  double level_rad = 0.1;      // ground no steeper than this counts as level
};

class SlopeSpeedLimit {
 public:
  // Throws std::invalid_argument naming a field that is not finite and positive, except
  // level_rad, which may be 0; mu must also be at most 2.
  explicit SlopeSpeedLimit(const SlopeSpeedLimitParams& params);

  // Forgets every slope: no limit.
  void reset();
  // Once a tick: the gradient of the ground under the robot (dz/dx, dz/dy), the robot's
  // horizontal speed (m/s) and the tick (s). A non-finite gradient or speed changes nothing.
  void update(const Eigen::Vector2d& gradient, double speed_m_s, double dt_s);

  // The walking speed allowed (m/s), +infinity while no slope is remembered.
  double limit_m_s() const { return limit_m_s_; }
  // The steepest ground remembered (rad, 0 when none).
  double rememberedSlope_rad() const { return remembered_rad_; }
  // allowance x v_brake on ground of this slope (rad), at least speed_min_m_s.
  double limitOnSlope_m_s(double slope_rad) const;

 private:
  SlopeSpeedLimitParams params_;
  double remembered_rad_ = 0.0;
  double level_walked_m_ = 0.0;
  double limit_m_s_ = std::numeric_limits<double>::infinity();
};

}  // namespace quadarm::plan
