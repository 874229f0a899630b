#pragma once
// Markers drawn into a MuJoCo scene on top of the robot, so a video or the viewer shows what the
// controller aims at: the end-effector target (a frame and a line from the hand to it), the base
// reference frame, the feet with their contact forces, and the robot's centre of mass projected
// on the ground next to the base reference's projection (the CoM reference of a standing robot).
#include <mujoco/mujoco.h>

#include "quadarm/control/controller.h"

namespace quadarm::render {

// Scale of the contact-force arrows: a standing 30 kg robot's ~75 N per foot draws 0.15 m.
inline constexpr double kForceArrow_m_per_N = 0.002;

struct MarkerSources {
  const control::TrackingDiagnostics* tracking = nullptr;  // null: the controller tracks nothing
  double ground_z_m = 0.0;  // terrain height below the robot, where projections are drawn (m)
};

// Appends the markers to `scene` (call after mjv_updateScene): the CoM projection always, the
// rest when `sources.tracking` is set. Markers that do not fit in the scene's buffer are dropped.
void addMarkers(const mjModel& model, const mjData& data, const MarkerSources& sources,
                mjvScene& scene);

}  // namespace quadarm::render
