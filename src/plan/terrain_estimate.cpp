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
  if (params.footholds_per_foot < 1 || params.footholds_per_foot > kMaxPerFoot) {
    detail::failParam("TerrainParams.footholds_per_foot", "an integer in [1, 4]",
                      params.footholds_per_foot);
  }
  detail::requireNonNegative("TerrainParams.fit_tolerance_m", params.fit_tolerance_m);
  detail::requireOpenInterval("TerrainParams.slope_max_rad", params.slope_max_rad, 0.0, M_PI / 2);
}

void TerrainEstimate::reset(const std::array<Eigen::Vector3d, kNumFeet>& feet_m) {
  feet_.fill(Ring{});
  a_ = 0.0;
  gradient_.setZero();
  max_residual_m_ = 0.0;
  for (int f = 0; f < kNumFeet; ++f) addFoothold(f, feet_m[f]);
}

void TerrainEstimate::addFoothold(int foot, const Eigen::Vector3d& p_m) {
  if (foot < 0 || foot >= kNumFeet || !p_m.allFinite()) return;
  Ring& r = feet_[foot];
  r.points[r.next] = p_m;
  r.next = (r.next + 1) % params_.footholds_per_foot;
  r.count = std::min(r.count + 1, params_.footholds_per_foot);
  refit();
}

int TerrainEstimate::count() const {
  int n = 0;
  for (const Ring& r : feet_) n += r.count;
  return n;
}

void TerrainEstimate::refit() {
  // Least squares over [1 x y] [a b c]^T = z, centred on the footholds' mean so that the normal
  // equations stay well conditioned far from the origin. A small ridge on the gradient keeps
  // collinear footholds (two feet) from tilting the plane about their line: it stays level
  // across it.
  const int n = count();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Ring& r : feet_) {
    for (int i = 0; i < r.count; ++i) mean += r.points[i];
  }
  mean /= n;
  Eigen::Matrix2d AtA = 1e-4 * Eigen::Matrix2d::Identity();  // ridge, m^2
  Eigen::Vector2d Atz = Eigen::Vector2d::Zero();
  for (const Ring& r : feet_) {
    for (int i = 0; i < r.count; ++i) {
      const Eigen::Vector3d d = r.points[i] - mean;
      AtA += d.head<2>() * d.head<2>().transpose();
      Atz += d.head<2>() * d.z();
    }
  }
  gradient_ = clampedGradient(AtA.ldlt().solve(Atz), params_.slope_max_rad);
  a_ = mean.z() - gradient_.dot(mean.head<2>());
  max_residual_m_ = 0.0;
  for (const Ring& r : feet_) {
    for (int i = 0; i < r.count; ++i) {
      const double residual = std::abs(r.points[i].z() - heightAt(r.points[i].head<2>()));
      max_residual_m_ = std::max(max_residual_m_, residual);
    }
  }
}

}  // namespace quadarm::plan
