// plan::FootholdHistory against a brute-force oracle over every foothold it was given (the last
// kPerFoot of each foot), and on the cases the trot relies on.
#include "quadarm/plan/foothold_history.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace quadarm::plan {
namespace {

using Points = std::array<Eigen::Vector3d, FootholdHistory::kNumFeet>;

Points standing() {
  return {Eigen::Vector3d(0.24, 0.14, 0.0), Eigen::Vector3d(0.24, -0.14, 0.0),
          Eigen::Vector3d(-0.24, 0.14, 0.0), Eigen::Vector3d(-0.24, -0.14, 0.0)};
}

TEST(FootholdHistory, AHindFootFindsTheFrontFootsFootholdAheadOnItsLine) {
  FootholdHistory h;
  h.reset(standing());
  h.add(0, Eigen::Vector3d(0.40, 0.14, 0.05));  // FL steps onto a ramp
  const Eigen::Vector2d forward(1.0, 0.0);
  const Eigen::Vector3d hind(0.20, 0.14, 0.0);  // HL lands behind it
  const Eigen::Vector3d* q = h.nearestAhead(2, hind, forward, AheadWindow{});
  ASSERT_NE(q, nullptr);
  // The nearest in the window: FL's stand foothold is 4 cm ahead (under the 0.1 m minimum).
  EXPECT_EQ(*q, Eigen::Vector3d(0.40, 0.14, 0.05));
  // Not its own footholds, not the other side's (0.28 m across), nothing behind.
  h.add(2, Eigen::Vector3d(0.32, 0.14, 0.03));
  EXPECT_EQ(*h.nearestAhead(2, hind, forward, AheadWindow{}), Eigen::Vector3d(0.40, 0.14, 0.05));
  EXPECT_EQ(h.nearestAhead(2, hind, -forward, AheadWindow{}), nullptr);
  EXPECT_EQ(
      h.nearestAhead(3, Eigen::Vector3d(0.2, -0.14, 0.0), forward, AheadWindow{0.1, 0.35, 0.06}),
      nullptr);
}

TEST(FootholdHistory, EachFootKeepsItsLastFootholdsAndIgnoresNonFinitePoints) {
  FootholdHistory h;
  h.reset(standing());
  EXPECT_EQ(h.count(1), 1);
  h.add(1, Eigen::Vector3d(std::nan(""), 0.0, 0.0));
  h.add(7, Eigen::Vector3d::Zero());  // no such foot
  EXPECT_EQ(h.count(1), 1);
  for (int i = 1; i <= FootholdHistory::kPerFoot + 1; ++i) {
    h.add(1, Eigen::Vector3d(0.24 + 0.15 * i, -0.14, 0.0));
  }
  EXPECT_EQ(h.count(1), FootholdHistory::kPerFoot);
  // The stand foothold and the first step have gone: seen from x = 0.2, the nearest left is the
  // second step at 0.54 (0.34 ahead); the first (0.39) would have been nearer.
  const AheadWindow wide{0.1, 1.5, 0.06};
  const Eigen::Vector3d* q =
      h.nearestAhead(3, Eigen::Vector3d(0.2, -0.14, 0.0), Eigen::Vector2d(1, 0), wide);
  ASSERT_NE(q, nullptr);
  EXPECT_NEAR(q->x(), 0.24 + 0.15 * 2, 1e-12);
}

// The oracle: every point each foot was given, its last kPerFoot kept, searched exhaustively.
TEST(FootholdHistory, MatchesAnExhaustiveSearchOnRandomFootholds) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int found = 0, none = 0;
  for (int trial = 0; trial < 200; ++trial) {
    FootholdHistory h;
    const Points start = standing();
    h.reset(start);
    std::array<std::vector<Eigen::Vector3d>, FootholdHistory::kNumFeet> given;
    for (int f = 0; f < FootholdHistory::kNumFeet; ++f) given[f].push_back(start[f]);
    const int n = 1 + static_cast<int>((u(rng) + 1.0) * 10);
    for (int i = 0; i < n; ++i) {
      const int f = static_cast<int>((u(rng) + 1.0) * 2.0) % FootholdHistory::kNumFeet;
      const Eigen::Vector3d p(0.6 * u(rng), 0.3 * u(rng), 0.1 * u(rng));
      h.add(f, p);
      given[f].push_back(p);
    }
    const int foot = trial % FootholdHistory::kNumFeet;
    const Eigen::Vector3d p(0.3 * u(rng), 0.2 * u(rng), 0.0);
    const double heading = 3.14159 * u(rng);
    const Eigen::Vector2d along(std::cos(heading), std::sin(heading));
    const AheadWindow w{0.05 + 0.05 * (u(rng) + 1.0), 0.35, 0.03 + 0.05 * (u(rng) + 1.0)};
    double best = std::numeric_limits<double>::infinity();
    for (int g = 0; g < FootholdHistory::kNumFeet; ++g) {
      if (g == foot) continue;
      const int first = std::max(0, static_cast<int>(given[g].size()) - FootholdHistory::kPerFoot);
      for (int i = first; i < static_cast<int>(given[g].size()); ++i) {
        const Eigen::Vector2d d = (given[g][i] - p).head<2>();
        const double ahead = d.dot(along);
        const double across = std::abs(along.x() * d.y() - along.y() * d.x());
        if (ahead >= w.min_m && ahead <= w.max_m && across <= w.lateral_m) {
          best = std::min(best, ahead);
        }
      }
    }
    const Eigen::Vector3d* q = h.nearestAhead(foot, p, along, w);
    (std::isinf(best) ? none : found) += 1;
    if (std::isinf(best)) {
      EXPECT_EQ(q, nullptr) << "trial " << trial;
    } else {
      ASSERT_NE(q, nullptr) << "trial " << trial;
      EXPECT_NEAR((*q - p).head<2>().dot(along), best, 1e-12) << "trial " << trial;
    }
  }
  // Both answers were exercised.
  EXPECT_GT(found, 20);
  EXPECT_GT(none, 20);
}

}  // namespace
}  // namespace quadarm::plan
