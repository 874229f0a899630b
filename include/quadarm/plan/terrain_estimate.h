#pragma once
// The ground under a blind robot, from where its feet have touched down (issue 11): a plane
//   z = a + b x + c y   (world, m)
// fitted by least squares through each foot's most recent footholds (the feet's measured
// positions at touchdown), started from the four stance feet. It gives
//   - the ground height under any point, for the CoM's height reference;
//   - the ground's gradient, for the trunk's pitch and roll references, and across the heading
//     for each foot's own ground (wbc/trot_stack.h);
//   - whether it fits every foothold within fit_tolerance_m (planar()): a plane through the
//     treads of a staircase tilts about 18 deg while every tread is flat.
// The heights are those of the feet's reference points (the same point dyn.foot_pos_m gives), so
// a foot's landing height needs no radius correction. Fixed-size storage: nothing allocates after
// construction.
#include <array>

#include <Eigen/Core>

namespace quadarm::plan {

// The unit upward normal of a surface z(x, y) with gradient (dz/dx, dz/dy).
inline Eigen::Vector3d normalOfGradient(const Eigen::Vector2d& gradient) {
  return Eigen::Vector3d(-gradient.x(), -gradient.y(), 1.0).normalized();
}

// A gradient scaled back, if it is steeper, to the inclination max_rad.
Eigen::Vector2d clampedGradient(const Eigen::Vector2d& gradient, double max_rad);

struct TerrainParams {
  // Fitted over each foot's last this many footholds. Kept per foot, not as the last 4n
  // touchdowns of any feet: a trot that stops and restarts with the pair that landed last (or a
  // foot that lands twice while another searches) would fill a shared window with two diagonal
  // feet, whose footholds lie on one line, and the plane would tilt about it. On the 20 deg ramp
  // such a restart read 13 deg along the heading and 12 deg across it, and the trot collapsed.
  int footholds_per_foot = 2;
  double fit_tolerance_m = 0.02;  // planar() while every foothold is within this of the plane
  double slope_max_rad = 0.5;     // the gradient is clamped to this inclination (about 29 deg)
};

class TerrainEstimate {
 public:
  static constexpr int kMaxPerFoot = 4;
  static constexpr int kNumFeet = 4;

  // Throws std::invalid_argument for footholds_per_foot outside [1, kMaxPerFoot] or a negative
  // tolerance or slope.
  explicit TerrainEstimate(const TerrainParams& params = {});

  // Forgets every foothold and starts from the feet where they stand.
  void reset(const std::array<Eigen::Vector3d, kNumFeet>& feet_m);
  // A touchdown of foot (0-3) at p (world, m): that foot's oldest foothold beyond
  // footholds_per_foot is dropped, and the plane is refitted. Non-finite points and feet outside
  // 0-3 are ignored.
  void addFoothold(int foot, const Eigen::Vector3d& p_m);

  double heightAt(const Eigen::Vector2d& xy_m) const { return a_ + gradient_.dot(xy_m); }
  // (dz/dx, dz/dy) of the plane.
  const Eigen::Vector2d& gradient() const { return gradient_; }
  // The plane's unit normal, pointing up.
  Eigen::Vector3d normal() const { return normalOfGradient(gradient_); }
  // The largest distance (vertical, m) of a fitted foothold from the plane.
  double maxResidual_m() const { return max_residual_m_; }
  bool planar() const { return max_residual_m_ <= params_.fit_tolerance_m; }
  // The footholds the plane is fitted through, over all feet.
  int count() const;

 private:
  // One foot's last footholds, oldest overwritten first.
  struct Ring {
    std::array<Eigen::Vector3d, kMaxPerFoot> points = [] {
      std::array<Eigen::Vector3d, kMaxPerFoot> zeros;
      zeros.fill(Eigen::Vector3d::Zero());  // only the first `count` are read
      return zeros;
    }();
    int count = 0;
    int next = 0;  // where the next foothold goes
  };

  void refit();

  TerrainParams params_;
  std::array<Ring, kNumFeet> feet_{};
  double a_ = 0.0;
  Eigen::Vector2d gradient_ = Eigen::Vector2d::Zero();
  double max_residual_m_ = 0.0;
};

}  // namespace quadarm::plan
