#pragma once
// A camera that follows the robot: MuJoCo's free camera at a fixed distance, azimuth and
// elevation (world frame), looking at a point that trails the trunk through a first-order low
// pass, so the picture follows the robot as it walks without shaking with every step of the gait.
#include <mujoco/mujoco.h>
#include <Eigen/Core>

namespace quadarm::render {

struct FollowCameraSettings {
  double distance_m = 2.2;       // from the look-at point
  double azimuth_deg = 130.0;    // MuJoCo's convention: the camera looks along this heading
  double elevation_deg = -15.0;  // negative: looking down
  double time_constant_s = 0.5;  // of the low pass on the look-at point
  // The look-at point is this far above the trunk origin, between the trunk and the hand.
  double lookat_above_trunk_m = 0.2;
};

class FollowCamera {
 public:
  explicit FollowCamera(const FollowCameraSettings& settings = {});

  // Looks at the trunk at once (the first frame, after a reset).
  void reset(const Eigen::Vector3d& trunk_pos_m);
  // Moves the look-at point toward the trunk over dt_s seconds of simulated time.
  void update(const Eigen::Vector3d& trunk_pos_m, double dt_s);

  // The MuJoCo camera to render with; its distance, azimuth and elevation may be changed (a
  // mouse drag in the viewer): update() moves only the look-at point.
  mjvCamera& camera() { return camera_; }
  const mjvCamera& camera() const { return camera_; }
  Eigen::Vector3d lookat_m() const;

 private:
  FollowCameraSettings settings_;
  mjvCamera camera_;
};

}  // namespace quadarm::render
