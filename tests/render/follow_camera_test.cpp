// The follow camera's look-at point against the exact solution of its first-order low pass.
#include "quadarm/render/follow_camera.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using quadarm::render::FollowCamera;
using quadarm::render::FollowCameraSettings;

TEST(FollowCameraTest, IsAFreeCameraWithTheSettingsView) {
  FollowCameraSettings s;
  s.distance_m = 3.0;
  s.azimuth_deg = 90.0;
  s.elevation_deg = -20.0;
  const FollowCamera camera(s);
  EXPECT_EQ(camera.camera().type, mjCAMERA_FREE);
  EXPECT_DOUBLE_EQ(camera.camera().distance, 3.0);
  EXPECT_DOUBLE_EQ(camera.camera().azimuth, 90.0);
  EXPECT_DOUBLE_EQ(camera.camera().elevation, -20.0);
}

TEST(FollowCameraTest, ResetLooksAboveTheTrunk) {
  FollowCameraSettings s;
  s.lookat_above_trunk_m = 0.2;
  FollowCamera camera(s);
  camera.reset({1.0, -2.0, 0.4});
  EXPECT_TRUE(camera.lookat_m().isApprox(Eigen::Vector3d(1.0, -2.0, 0.6)));
}

TEST(FollowCameraTest, TrailsAStepOfTheTrunkAsAFirstOrderLag) {
  FollowCameraSettings s;
  s.time_constant_s = 0.5;
  s.lookat_above_trunk_m = 0.0;
  FollowCamera camera(s);
  camera.reset(Eigen::Vector3d::Zero());
  const Eigen::Vector3d moved(1.0, 0.0, 0.0);
  // x(t) = 1 - exp(-t / tau) for a unit step, whether updated at 30 Hz or 500 Hz.
  for (int k = 0; k < 15; ++k) camera.update(moved, 1.0 / 30.0);
  EXPECT_NEAR(camera.lookat_m().x(), 1.0 - std::exp(-0.5 / 0.5), 1e-12);

  FollowCamera fine(s);
  fine.reset(Eigen::Vector3d::Zero());
  for (int k = 0; k < 250; ++k) fine.update(moved, 0.002);
  EXPECT_NEAR(fine.lookat_m().x(), camera.lookat_m().x(), 1e-12);
  EXPECT_NEAR(fine.lookat_m().y(), 0.0, 1e-15);
}

TEST(FollowCameraTest, UpdateKeepsAViewChangedByTheUser) {
  FollowCamera camera;
  camera.camera().azimuth = 10.0;
  camera.camera().distance = 5.0;
  camera.update({1.0, 1.0, 0.4}, 0.1);
  EXPECT_DOUBLE_EQ(camera.camera().azimuth, 10.0);
  EXPECT_DOUBLE_EQ(camera.camera().distance, 5.0);
}

}  // namespace
