#pragma once
// The feet's recent footholds, for the ground ahead of a landing foot (issue 11): walking
// forward, the front feet have stood where the hind ones land, so the nearest foothold of another
// foot ahead of a landing point, on its line, tells the ground beyond it (wbc/trot_stack.h uses
// it for the landing foot's friction cone and its next landing height). Each foot keeps its last
// kPerFoot footholds in a ring. Fixed-size storage: nothing allocates.
#include <array>

#include <Eigen/Core>

#include "quadarm/control/robot_state.h"

namespace quadarm::plan {

struct AheadWindow {
  double min_m = 0.1;  // along the line, from the landing point
  double max_m = 0.35;
  double lateral_m = 0.06;  // across the line, either side
};

class FootholdHistory {
 public:
  static constexpr int kNumFeet = control::kNumFeet;
  static constexpr int kPerFoot = 6;

  FootholdHistory();

  // Forgets everything; each foot's one foothold is where it stands.
  void reset(const std::array<Eigen::Vector3d, kNumFeet>& feet_m);
  // A foothold of `foot` (world, m); non-finite points are ignored.
  void add(int foot, const Eigen::Vector3d& p_m);

  // The nearest foothold of another foot than `foot` ahead of p along `along` (unit, horizontal):
  // its distance along the line within [window.min_m, window.max_m], across it at most
  // window.lateral_m. nullptr when there is none.
  const Eigen::Vector3d* nearestAhead(int foot, const Eigen::Vector3d& p_m,
                                      const Eigen::Vector2d& along,
                                      const AheadWindow& window) const;

  int count(int foot) const { return feet_[foot].count; }

 private:
  struct Ring {
    std::array<Eigen::Vector3d, kPerFoot> points;
    int count = 0;
    int next = 0;
  };
  std::array<Ring, kNumFeet> feet_{};
};

}  // namespace quadarm::plan
