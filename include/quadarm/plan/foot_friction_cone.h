#pragma once
// A blind foot's friction cone from its last two footholds (issue 11). The slope between them
// (their chord) is the ground's where both stand on one plane; where the ground's slope changed
// between them (a ramp's foot or top, a foot straddling it), the chord is a blend of the two, and
// the foot may stand on ground steeper than the chord in the direction the slope changed. The
// cone returned holds on every ground from the chord to as far again past it (the edge halfway
// between the footholds), limited to the steepest slope on which a cone of mu still holds a
// vertical load (atan(mu)); it is the circular cone about the middle of those normals, narrowed
// by half their spread.
#include <Eigen/Core>

namespace quadarm::plan {

struct FootFrictionCone {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // its axis (unit, world)
  double narrow_rad = 0.0;                            // its half-angle is atan(mu) less this
};

// previous_gradient: the (dz/dx, dz/dy) the foot's ground had at its last foothold; chord: that
// of its new step. narrow_max_rad bounds the narrowing (a wide spread is a bad chord, and a cone
// narrowed to nothing holds no load).
FootFrictionCone footFrictionCone(const Eigen::Vector2d& previous_gradient,
                                  const Eigen::Vector2d& chord, double mu, double narrow_max_rad);

// The cone common to the grounds of gradients a and b and every one between (a foot between two
// known grounds, on either): the cone about their normals' bisector narrowed by half their
// spread. The narrowing is capped at narrow_max_rad; past the cap (grounds more than twice the
// cap apart) the cone no longer holds on both. Clamp a and b to atan(mu) first, as
// footFrictionCone does, for a cone that still holds a vertical load.
FootFrictionCone commonFrictionCone(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                    double narrow_max_rad);

}  // namespace quadarm::plan
