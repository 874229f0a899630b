#include "quadarm/plan/foot_friction_cone.h"

#include <algorithm>
#include <cmath>

#include "quadarm/plan/terrain_estimate.h"

namespace quadarm::plan {

FootFrictionCone footFrictionCone(const Eigen::Vector2d& previous_gradient,
                                  const Eigen::Vector2d& chord, double mu, double narrow_max_rad) {
  const Eigen::Vector2d far = clampedGradient(2.0 * chord - previous_gradient, std::atan(mu));
  return commonFrictionCone(chord, far, narrow_max_rad);
}

FootFrictionCone commonFrictionCone(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                    double narrow_max_rad) {
  const Eigen::Vector3d n_a = normalOfGradient(a);
  const Eigen::Vector3d n_b = normalOfGradient(b);
  // A cone of half-angle atan(mu) about either normal contains the one of half-angle
  // atan(mu) - spread / 2 about their bisector; so do those about the normals in between.
  const double spread = std::acos(std::clamp(n_a.dot(n_b), -1.0, 1.0));
  return FootFrictionCone{(n_a + n_b).normalized(), std::min(narrow_max_rad, 0.5 * spread)};
}

}  // namespace quadarm::plan
