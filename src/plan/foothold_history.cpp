#include "quadarm/plan/foothold_history.h"

#include <cmath>

namespace quadarm::plan {

FootholdHistory::FootholdHistory() {
  for (Ring& r : feet_) r.points.fill(Eigen::Vector3d::Zero());
}

void FootholdHistory::reset(const std::array<Eigen::Vector3d, kNumFeet>& feet_m) {
  for (int f = 0; f < kNumFeet; ++f) {
    feet_[f].points.fill(feet_m[f]);  // initialised; only the first counts
    feet_[f].count = 1;
    feet_[f].next = 1 % kPerFoot;
  }
}

void FootholdHistory::add(int foot, const Eigen::Vector3d& p_m) {
  if (foot < 0 || foot >= kNumFeet || !p_m.allFinite()) return;
  Ring& r = feet_[foot];
  r.points[r.next] = p_m;
  r.next = (r.next + 1) % kPerFoot;
  if (r.count < kPerFoot) ++r.count;
}

const Eigen::Vector3d* FootholdHistory::nearestAhead(int foot, const Eigen::Vector3d& p_m,
                                                     const Eigen::Vector2d& along,
                                                     const AheadWindow& window) const {
  const Eigen::Vector3d* best = nullptr;
  double best_m = window.max_m;
  for (int g = 0; g < kNumFeet; ++g) {
    if (g == foot) continue;
    const Ring& r = feet_[g];
    // The ring's valid entries: its first `count` slots (it fills them in order before wrapping).
    for (int i = 0; i < r.count; ++i) {
      const Eigen::Vector2d d = (r.points[i] - p_m).head<2>();
      const double ahead_m = d.dot(along);
      const double across_m = std::abs(d.x() * along.y() - d.y() * along.x());
      if (ahead_m >= window.min_m && ahead_m <= best_m && across_m <= window.lateral_m) {
        best = &r.points[i];
        best_m = ahead_m;
      }
    }
  }
  return best;
}

}  // namespace quadarm::plan
