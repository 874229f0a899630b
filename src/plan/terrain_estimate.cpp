#include "quadarm/plan/terrain_estimate.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "param_check.h"

namespace quadarm::plan {

Eigen::Vector2d clampedGradient(const Eigen::Vector2d& gradient, double max_rad) {
  const double max_norm = std::tan(max_rad);
  return gradient.norm() > max_norm ? Eigen::Vector2d(gradient * (max_norm / gradient.norm()))
                                    : gradient;
}

TerrainEstimate::TerrainEstimate(const TerrainParams& params) : params_(params) {
  if (params.footholds < 3 || params.footholds > kMaxFootholds) {
    detail::failParam("TerrainParams.footholds", "an integer in [3, 16]", params.footholds);
  }
  detail::requireNonNegative("TerrainParams.fit_tolerance_m", params.fit_tolerance_m);
  detail::requireOpenInterval("TerrainParams.slope_max_rad", params.slope_max_rad, 0.0, M_PI / 2);
}

void TerrainEstimate::reset(const std::array<Eigen::Vector3d, kNumFeet>& feet_m) {
  count_ = 0;
  next_ = 0;
  a_ = 0.0;
  gradient_.setZero();
  max_residual_m_ = 0.0;
  for (const Eigen::Vector3d& p : feet_m) addFoothold(p);
}

void TerrainEstimate::addFoothold(const Eigen::Vector3d& p_m) {
  if (!p_m.allFinite()) return;
  points_[next_] = p_m;
  next_ = (next_ + 1) % params_.footholds;
  count_ = std::min(count_ + 1, params_.footholds);
  refit();
}

void TerrainEstimate::refit() {
  // Least squares over [1 x y] [a b c]^T = z, centred on the footholds' mean so that the normal
  // equations stay well conditioned far from the origin. A small ridge on the gradient keeps
  // collinear footholds (two feet) from tilting the plane about their line: it stays level
  // across it.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i = 0; i < count_; ++i) mean += points_[i];
  mean /= count_;
  Eigen::Matrix2d AtA = 1e-4 * Eigen::Matrix2d::Identity();  // ridge, m^2
  Eigen::Vector2d Atz = Eigen::Vector2d::Zero();
  for (int i = 0; i < count_; ++i) {
    const Eigen::Vector3d d = points_[i] - mean;
    AtA += d.head<2>() * d.head<2>().transpose();
    Atz += d.head<2>() * d.z();
  }
  gradient_ = clampedGradient(AtA.ldlt().solve(Atz), params_.slope_max_rad);
  a_ = mean.z() - gradient_.dot(mean.head<2>());
  max_residual_m_ = 0.0;
  for (int i = 0; i < count_; ++i) {
    const double r = std::abs(points_[i].z() - heightAt(points_[i].head<2>()));
    max_residual_m_ = std::max(max_residual_m_, r);
  }
}

}  // namespace quadarm::plan
