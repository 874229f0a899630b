#include "quadarm/render/tracking_markers.h"

#include <algorithm>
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
constexpr Rgba kFootholdColour = {0.1f, 0.8f, 0.9f, 0.8f};
constexpr Rgba kComRefColour = {0.9f, 0.2f, 0.9f, 0.6f};
constexpr Rgba kSupportColour = {1.0f, 1.0f, 1.0f, 0.8f};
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
// The CoM reference is a ball on the ground, narrower than the measured CoM's disc, so that the
// two show together when they coincide (MuJoCo blends overlapping transparent discs into one).
constexpr double kComRefRadius_m = 0.02;
constexpr double kFootholdRadius_m = 0.04;
constexpr double kSupportLineWidth_m = 0.006;

Eigen::Vector3d lifted(const Eigen::Vector3d& p) {
  return p + Eigen::Vector3d(0.0, 0.0, kGroundMarkerLift_m);
}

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

void addDisc(mjvScene& scene, const Eigen::Vector3d& centre, const Rgba& rgba,
             double radius_m = kDiscRadius_m) {
  const mjtNum size[3] = {radius_m, kDiscHalfHeight_m, 0.0};  // a cylinder: radius, half height
  nextGeom(scene, mjGEOM_CYLINDER, size, centre, rgba);
}

// A trotting stack's markers: the footholds of the swing feet, the support polygon of the stance
// feet (lines between their contact points around the convex hull: a quadrilateral on four feet,
// a triangle on three, one line on a diagonal pair), and the CoM reference projected on the
// ground (a ball resting there) with a line to the measured CoM's projection.
void addLocoMarkers(const control::TrackingDiagnostics& tracking, double ground_z_m,
                    mjvScene& scene) {
  std::array<Eigen::Vector3d, control::kNumFeet> stance{};
  int n = 0;
  for (int foot = 0; foot < control::kNumFeet; ++foot) {
    if (tracking.stance[foot]) {
      stance[n++] = lifted(tracking.foot_pos_m[foot]);
    } else {
      addDisc(scene, lifted(tracking.foothold_m[foot]), kFootholdColour, kFootholdRadius_m);
    }
  }
  const SupportPolygon polygon = supportPolygon({stance.data(), static_cast<std::size_t>(n)});
  const int edges = polygon.size >= 3 ? polygon.size : polygon.size - 1;
  for (int e = 0; e < edges; ++e) {
    addConnector(scene, mjGEOM_CAPSULE, kSupportLineWidth_m, polygon.vertices[e],
                 polygon.vertices[(e + 1) % polygon.size], kSupportColour);
  }

  const mjtNum ball[3] = {kComRefRadius_m, kComRefRadius_m, kComRefRadius_m};
  nextGeom(scene, mjGEOM_SPHERE, ball,
           {tracking.com_ref_pos_m.x(), tracking.com_ref_pos_m.y(), ground_z_m + kComRefRadius_m},
           kComRefColour);
  addConnector(scene, mjGEOM_CAPSULE, kLineWidth_m,
               {tracking.com_pos_m.x(), tracking.com_pos_m.y(), ground_z_m},
               {tracking.com_ref_pos_m.x(), tracking.com_ref_pos_m.y(), ground_z_m}, kErrorColour);
}

void addTrackingMarkers(const control::TrackingDiagnostics& tracking, double ground_z_m,
                        mjvScene& scene) {
  // The trotting stack holds the arm at its joint angles and reports no end-effector target
  // (its ee_ fields stay at their defaults), and its base reference is the measured position
  // with the reference orientation: the frame shows the reference yaw, the CoM reference takes
  // the base reference disc's place.
  if (!tracking.loco) {
    const mjtNum sphere[3] = {kTargetRadius_m, kTargetRadius_m, kTargetRadius_m};
    nextGeom(scene, mjGEOM_SPHERE, sphere, tracking.ee_ref_pos_m, kTargetColour);
    addFrame(scene, tracking.ee_ref_pos_m, tracking.ee_ref_R, kEeAxisLength_m);
    addConnector(scene, mjGEOM_CAPSULE, kLineWidth_m, tracking.ee_pos_m, tracking.ee_ref_pos_m,
                 kErrorColour);
  }

  addFrame(scene, tracking.base_ref_pos_m, tracking.base_ref_R, kBaseAxisLength_m);
  if (!tracking.loco) {
    addDisc(scene, {tracking.base_ref_pos_m.x(), tracking.base_ref_pos_m.y(), ground_z_m},
            kBaseRefColour);
  }
  for (int foot = 0; foot < control::kNumFeet; ++foot) {
    const Eigen::Vector3d& p = tracking.foot_pos_m[foot];
    addDisc(scene, lifted(p), kFootColour);
    addConnector(scene, mjGEOM_ARROW, kArrowWidth_m, p,
                 p + kForceArrow_m_per_N * tracking.foot_force_N[foot], kForceColour);
  }
  if (tracking.loco) addLocoMarkers(tracking, ground_z_m, scene);
}

double cross2(const Eigen::Vector3d& o, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

}  // namespace

SupportPolygon supportPolygon(std::span<const Eigen::Vector3d> points) {
  // Andrew's monotone chain on at most four points, in fixed storage: sorted by x then y, the
  // lower hull left to right and the upper hull back, dropping points that do not turn left
  // (collinear ones included).
  std::array<Eigen::Vector3d, control::kNumFeet> sorted{};
  const auto count = std::min<std::size_t>(points.size(), sorted.size());
  std::copy_n(points.begin(), count, sorted.begin());
  const auto end = sorted.begin() + count;
  std::sort(sorted.begin(), end, [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  // Feet at one place in x, y count once.
  const int n = static_cast<int>(
      std::unique(sorted.begin(), end,
                  [](const auto& a, const auto& b) { return a.x() == b.x() && a.y() == b.y(); }) -
      sorted.begin());
  SupportPolygon hull;
  if (n <= 1) {
    hull.size = n;
    hull.vertices[0] = sorted[0];
    return hull;
  }
  std::array<Eigen::Vector3d, 2 * control::kNumFeet> chain{};
  int k = 0;
  for (int i = 0; i < n; ++i) {
    while (k >= 2 && cross2(chain[k - 2], chain[k - 1], sorted[i]) <= 0.0) --k;
    chain[k++] = sorted[i];
  }
  for (int i = n - 2, lower = k + 1; i >= 0; --i) {
    while (k >= lower && cross2(chain[k - 2], chain[k - 1], sorted[i]) <= 0.0) --k;
    chain[k++] = sorted[i];
  }
  hull.size = k - 1;  // the last point is the first again
  std::copy_n(chain.begin(), hull.size, hull.vertices.begin());
  return hull;
}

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
