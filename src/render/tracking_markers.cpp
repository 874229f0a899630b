#include "quadarm/render/tracking_markers.h"

#include <array>

#include <Eigen/Core>

namespace quadarm::render {
namespace {

using Rgba = std::array<float, 4>;
constexpr Rgba kTargetColour = {0.1f, 0.9f, 0.2f, 0.6f};
constexpr Rgba kErrorColour = {1.0f, 0.85f, 0.1f, 0.9f};
constexpr Rgba kFootColour = {1.0f, 0.5f, 0.1f, 0.8f};
constexpr Rgba kForceColour = {1.0f, 0.3f, 0.1f, 0.8f};
constexpr Rgba kComColour = {0.9f, 0.1f, 0.1f, 0.9f};
constexpr Rgba kBaseRefColour = {0.2f, 0.4f, 1.0f, 0.6f};
constexpr std::array<Rgba, 3> kAxisColours = {
    Rgba{0.9f, 0.1f, 0.1f, 0.8f}, Rgba{0.1f, 0.8f, 0.1f, 0.8f}, Rgba{0.1f, 0.3f, 0.9f, 0.8f}};

constexpr double kTargetRadius_m = 0.025;
constexpr double kEeAxisLength_m = 0.10;
constexpr double kBaseAxisLength_m = 0.20;
constexpr double kAxisWidth_m = 0.006;
constexpr double kLineWidth_m = 0.004;
constexpr double kDiscRadius_m = 0.035;
constexpr double kDiscHalfHeight_m = 0.001;
constexpr double kArrowWidth_m = 0.012;

// The next free geom of the scene, initialised as a decoration; nullptr when the buffer is full.
mjvGeom* nextGeom(mjvScene& scene, int type, const mjtNum size[3], const Eigen::Vector3d& pos,
                  const Rgba& rgba) {
  if (scene.ngeom >= scene.maxgeom) return nullptr;
  mjvGeom* g = &scene.geoms[scene.ngeom++];
  const mjtNum p[3] = {pos.x(), pos.y(), pos.z()};
  mjv_initGeom(g, type, size, p, nullptr, rgba.data());
  g->category = mjCAT_DECOR;
  return g;
}

void addConnector(mjvScene& scene, int type, double width, const Eigen::Vector3d& from,
                  const Eigen::Vector3d& to, const Rgba& rgba) {
  if ((to - from).norm() < 1e-6) return;  // MuJoCo cannot orient a connector of zero length
  mjvGeom* g = nextGeom(scene, type, nullptr, from, rgba);
  if (g == nullptr) return;
  mjv_makeConnector(g, type, width, from.x(), from.y(), from.z(), to.x(), to.y(), to.z());
}

void addFrame(mjvScene& scene, const Eigen::Vector3d& pos, const Eigen::Matrix3d& R,
              double length_m) {
  for (int axis = 0; axis < 3; ++axis) {
    addConnector(scene, mjGEOM_CYLINDER, kAxisWidth_m, pos, pos + length_m * R.col(axis),
                 kAxisColours[axis]);
  }
}

void addDisc(mjvScene& scene, const Eigen::Vector3d& centre, const Rgba& rgba) {
  const mjtNum size[3] = {kDiscRadius_m, kDiscHalfHeight_m,
                          0.0};  // a cylinder: radius, half height
  nextGeom(scene, mjGEOM_CYLINDER, size, centre, rgba);
}

void addTrackingMarkers(const control::TrackingDiagnostics& tracking, double ground_z_m,
                        mjvScene& scene) {
  const mjtNum sphere[3] = {kTargetRadius_m, kTargetRadius_m, kTargetRadius_m};
  nextGeom(scene, mjGEOM_SPHERE, sphere, tracking.ee_ref_pos_m, kTargetColour);
  addFrame(scene, tracking.ee_ref_pos_m, tracking.ee_ref_R, kEeAxisLength_m);
  addConnector(scene, mjGEOM_CAPSULE, kLineWidth_m, tracking.ee_pos_m, tracking.ee_ref_pos_m,
               kErrorColour);

  addFrame(scene, tracking.base_ref_pos_m, tracking.base_ref_R, kBaseAxisLength_m);
  addDisc(scene, {tracking.base_ref_pos_m.x(), tracking.base_ref_pos_m.y(), ground_z_m},
          kBaseRefColour);
  for (int foot = 0; foot < control::kNumFeet; ++foot) {
    const Eigen::Vector3d& p = tracking.foot_pos_m[foot];
    addDisc(scene, p, kFootColour);
    addConnector(scene, mjGEOM_ARROW, kArrowWidth_m, p,
                 p + kForceArrow_m_per_N * tracking.foot_force_N[foot], kForceColour);
  }
}

}  // namespace

void addMarkers(const mjModel& model, const mjData& data, const MarkerSources& sources,
                mjvScene& scene) {
  // Body 1 is the robot's root (the trunk): its subtree is the whole robot.
  if (model.nbody >= 2) {
    const mjtNum* com = data.subtree_com + 3;
    addDisc(scene, {com[0], com[1], sources.ground_z_m}, kComColour);
  }
  if (sources.tracking != nullptr) addTrackingMarkers(*sources.tracking, sources.ground_z_m, scene);
}

}  // namespace quadarm::render
