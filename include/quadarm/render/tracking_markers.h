#pragma once
// Markers drawn into a MuJoCo scene on top of the robot, so a video or the viewer shows what the
// controller aims at: the end-effector target (a frame and a line from the hand to it), the base
// reference frame, the feet with their contact forces, and the robot's centre of mass projected
// on the ground next to the base reference's projection (the CoM reference of a standing robot).
// A trotting stack (TrackingDiagnostics::loco) shows instead of the end-effector target and the
// base reference's disc: the swing feet's footholds, the stance feet's support polygon, and the
// MPC's CoM reference as a ball on the ground below it, with a line to the measured CoM's disc.
#include <array>
#include <span>

#include <mujoco/mujoco.h>

#include "quadarm/control/controller.h"

namespace quadarm::render {

// Scale of the contact-force arrows: a standing 30 kg robot's ~75 N per foot draws 0.15 m.
inline constexpr double kForceArrow_m_per_N = 0.002;
// The feet's discs, the footholds and the support polygon are drawn this far above the points
// they mark (m): MuJoCo's soft contacts let a standing foot's contact point sink about 5 mm into
// the ground, which hid them under the floor.
inline constexpr double kGroundMarkerLift_m = 0.01;

struct MarkerSources {
  const control::TrackingDiagnostics* tracking = nullptr;  // null: the controller tracks nothing
  double ground_z_m = 0.0;  // terrain height below the robot, where projections are drawn (m)
};

// The convex hull of up to four points in the horizontal plane, counter-clockwise seen from
// above, each vertex with its own height: `size` vertices (0 to 4; 2 for a diagonal pair of
// feet, whose polygon is the line between them).
struct SupportPolygon {
  std::array<Eigen::Vector3d, control::kNumFeet> vertices{};
  int size = 0;
};
SupportPolygon supportPolygon(std::span<const Eigen::Vector3d> points);

// Appends the markers to `scene` (call after mjv_updateScene): the CoM projection always, the
// rest when `sources.tracking` is set. Markers that do not fit in the scene's buffer are dropped.
void addMarkers(const mjModel& model, const mjData& data, const MarkerSources& sources,
                mjvScene& scene);

}  // namespace quadarm::render
