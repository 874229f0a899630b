#include "quadarm/render/follow_camera.h"

#include <cmath>

namespace quadarm::render {

FollowCamera::FollowCamera(const FollowCameraSettings& settings) : settings_(settings) {
  mjv_defaultCamera(&camera_);
  camera_.type = mjCAMERA_FREE;
  camera_.distance = settings_.distance_m;
  camera_.azimuth = settings_.azimuth_deg;
  camera_.elevation = settings_.elevation_deg;
}

void FollowCamera::reset(const Eigen::Vector3d& trunk_pos_m) {
  camera_.lookat[0] = trunk_pos_m.x();
  camera_.lookat[1] = trunk_pos_m.y();
  camera_.lookat[2] = trunk_pos_m.z() + settings_.lookat_above_trunk_m;
}

void FollowCamera::update(const Eigen::Vector3d& trunk_pos_m, double dt_s) {
  // The exact discrete step of dx/dt = (target - x) / tau, so the lag does not depend on how
  // often the camera is updated.
  const double alpha = 1.0 - std::exp(-dt_s / settings_.time_constant_s);
  const Eigen::Vector3d target =
      trunk_pos_m + Eigen::Vector3d(0.0, 0.0, settings_.lookat_above_trunk_m);
  for (int i = 0; i < 3; ++i) camera_.lookat[i] += alpha * (target[i] - camera_.lookat[i]);
}

Eigen::Vector3d FollowCamera::lookat_m() const {
  return {camera_.lookat[0], camera_.lookat[1], camera_.lookat[2]};
}

}  // namespace quadarm::render
