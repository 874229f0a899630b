#include "quadarm/plan/lip_mpc.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "param_check.h"

namespace quadarm::plan {
namespace {

constexpr int kN = kMpcHorizonSteps;
constexpr int kAxes = 2;
constexpr std::array<const char*, kNumFeet> kFootNames{"FL", "FR", "HL", "HR"};

Eigen::Matrix2d yawRotation(double yaw_rad) {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  Eigen::Matrix2d R;
  R << c, -s, s, c;
  return R;
}

// The two feet set in in_pair, if exactly two are.
bool pairFeet(const std::array<bool, kNumFeet>& in_pair, std::array<int, 2>& feet) {
  int count = 0;
  for (int i = 0; i < kNumFeet; ++i) {
    if (!in_pair[i]) continue;
    if (count < 2) feet[count] = i;
    ++count;
  }
  return count == 2;
}

// The line through a pair's two nominal feet (base frame, m); zero unless exactly two are set.
Eigen::Vector2d pairLine(const std::array<Eigen::Vector2d, kNumFeet>& offsets_m,
                         const std::array<bool, kNumFeet>& in_pair) {
  std::array<int, 2> feet{};
  if (!pairFeet(in_pair, feet)) return Eigen::Vector2d::Zero();
  return offsets_m[feet[0]] - offsets_m[feet[1]];
}

}  // namespace

bool fillContactsFromGait(const Gait& gait, LipMpcInput& input) {
  const double remaining_s = gait.timeToNextTouchdown_s();
  if (!std::isfinite(remaining_s)) return false;
  // Events fall on ticks; half a tick of margin keeps round-off in the sums of durations from
  // deciding (a lift-off at the very tick of the next touchdown belongs to the next step).
  const double margin_s = 0.5 * gait.schedule().params().control_period_s;
  for (int i = 0; i < kNumFeet; ++i) {
    const FootGait& f = gait.foot(i);
    input.lands_next[i] = !f.stance || f.time_to_liftoff_s < remaining_s - margin_s;
    input.stance[i] = !input.lands_next[i];
  }
  input.remaining_step_s = remaining_s;
  return true;
}

LipMpc::LipMpc(const LipMpcParams& params) : params_(params) {
  detail::requirePositive("LipMpcParams.com_height_m", params.com_height_m);
  detail::requirePositive("LipMpcParams.gravity_m_s2", params.gravity_m_s2);
  detail::requirePositive("LipMpcParams.step_duration_s", params.step_duration_s);
  detail::requirePositive("LipMpcParams.velocity_weight", params.velocity_weight);
  detail::requireNonNegative("LipMpcParams.step_weight", params.step_weight);
  detail::requirePositive("LipMpcParams.max_step_m.x", params.max_step_m.x());
  detail::requirePositive("LipMpcParams.max_step_m.y", params.max_step_m.y());
  for (int i = 0; i < kNumFeet; ++i) {
    const std::string field = std::string("LipMpcParams.nominal_foot_offset_m[") + kFootNames[i];
    detail::requireFinite(field + "].x", params.nominal_foot_offset_m[i].x());
    detail::requireFinite(field + "].y", params.nominal_foot_offset_m[i].y());
  }
  detail::requirePositive("LipMpcParams.foot_reach_radius_m", params.foot_reach_radius_m);
  detail::requireNonNegative("LipMpcParams.zmp_roll_max_m", params.zmp_roll_max_m);

  omega_ = std::sqrt(params.gravity_m_s2 / params.com_height_m);
  const double half = 0.5 * omega_ * params.step_duration_s;
  kappa_ = half / std::tanh(half);
  A_step_ = transitionA(params.step_duration_s);
  B_step_ = transitionB(params.step_duration_s);
  F_step_ = transitionE(params.step_duration_s) - 0.5 * params.step_duration_s * B_step_;

  // Velocity at the end of step k (0-based: after decision k) from decision j <= k:
  // G(k, j) = e2' A^(k-j) B. D: the step differences z_k - z_{k-1} (z_{-1} = p_0 enters g, d).
  G_ = Eigen::MatrixXd::Zero(kN, kN);
  for (int k = 0; k < kN; ++k) {
    Eigen::Vector2d column = B_step_;
    for (int j = k; j >= 0; --j) {
      G_(k, j) = column(1);
      column = A_step_ * column;
    }
  }
  D_ = Eigen::MatrixXd::Identity(kN, kN);
  for (int k = 1; k < kN; ++k) D_(k, k - 1) = -1.0;
  H_ = 2.0 *
       (params.velocity_weight * G_.transpose() * G_ + params.step_weight * D_.transpose() * D_);
  C_.resize(2 * kN, kN);
  C_ << D_, -D_;
  g_ = Eigen::VectorXd::Zero(kN);
  d_ = Eigen::VectorXd::Zero(2 * kN);
  A_eq_.resize(0, kN);
  b_eq_.resize(0);
  solver_.setup(kN, 0, 2 * kN);
  reset(0.0, Eigen::Vector3d::Zero(), 0.0);
}

Eigen::Matrix2d LipMpc::transitionA(double t_s) const {
  const double c = std::cosh(omega_ * t_s), s = std::sinh(omega_ * t_s);
  Eigen::Matrix2d A;
  A << c, s / omega_, omega_ * s, c;
  return A;
}

Eigen::Vector2d LipMpc::transitionB(double t_s) const {
  const double c = std::cosh(omega_ * t_s), s = std::sinh(omega_ * t_s);
  return Eigen::Vector2d{1.0 - c, -omega_ * s};
}

Eigen::Vector2d LipMpc::transitionE(double t_s) const {
  const double c = std::cosh(omega_ * t_s), s = std::sinh(omega_ * t_s);
  return Eigen::Vector2d{t_s - s / omega_, 1.0 - c};
}

Eigen::Vector2d LipMpc::rollOnLine(const Eigen::Vector2d& u, const Eigen::Vector2d& v,
                                   double fraction) const {
  const double length = u.norm();
  if (fraction == 0.0 || length < 1e-6) return Eigen::Vector2d::Zero();
  const Eigen::Vector2d unit = u / length;
  Eigen::Vector2d roll = fraction * unit.dot(v) * unit;
  // Its reach from the step's middle, half a step either way.
  const double reach_m = 0.5 * params_.step_duration_s * roll.norm();
  if (reach_m > params_.zmp_roll_max_m) roll *= params_.zmp_roll_max_m / reach_m;
  return roll;
}

Eigen::Vector2d LipMpc::currentStepState(int axis, double tau_s, double* zmp_m) const {
  const double rolling_s = std::min(tau_s, roll0_s_);
  const double p_start = zmp0_start_[axis], rate = roll0_[axis];
  Eigen::Vector2d s = transitionA(rolling_s) * state_heading_[axis] +
                      transitionB(rolling_s) * p_start + transitionE(rolling_s) * rate;
  const double p = p_start + rate * rolling_s;
  if (tau_s > rolling_s)
    s = transitionA(tau_s - rolling_s) * s + transitionB(tau_s - rolling_s) * p;
  *zmp_m = p;
  return s;
}

void LipMpc::reset(double t_s, const Eigen::Vector3d& com_pos_m, double yaw_rad) {
  t_plan_ = t_s;
  yaw_plan_ = yaw_rad;
  yaw_rate_ = 0.0;
  const Eigen::Vector2d com_heading = yawRotation(yaw_rad).transpose() * com_pos_m.head<2>();
  for (int a = 0; a < kAxes; ++a) {
    state_heading_[a] = Eigen::Vector2d{com_heading[a], 0.0};
    zmp_heading_[a].fill(com_heading[a]);
    zmp0_start_[a] = com_heading[a];
    roll0_[a] = 0.0;
  }
  roll0_s_ = 0.0;
  const Eigen::Matrix2d R = yawRotation(yaw_rad);
  for (int i = 0; i < kNumFeet; ++i) {
    nominal_[i].head<2>() = com_pos_m.head<2>() + R * params_.nominal_foot_offset_m[i];
    nominal_[i].z() = 0.0;
    foothold_[i] = nominal_[i];
  }
  clamped_.fill(false);
  step_bound_active_ = false;
}

void LipMpc::holdPlan() {
  for (int a = 0; a < kAxes; ++a) {
    for (int k = 1; k <= kN; ++k) zmp_heading_[a][k] = zmp_heading_[a][0];
    zmp0_start_[a] = zmp_heading_[a][0];
    roll0_[a] = 0.0;
  }
  step_bound_active_ = false;
}

qp::QpStatus LipMpc::replan(const LipMpcInput& in) {
  int stance_count = 0;
  Eigen::Vector3d stance_sum = Eigen::Vector3d::Zero();
  bool finite = std::isfinite(in.t_s) && in.com_pos_m.allFinite() && in.com_vel_m_s.allFinite() &&
                std::isfinite(in.remaining_step_s) && in.command.allFinite() &&
                in.zmp_roll >= 0.0 && in.zmp_roll <= 1.0;  // false for NaN too
  for (int i = 0; i < kNumFeet; ++i) {
    finite = finite && in.foot_pos_m[i].allFinite();
    if (in.stance[i]) {
      ++stance_count;
      stance_sum += in.foot_pos_m[i];
    }
  }
  if (!finite || stance_count == 0 || in.remaining_step_s < 0.0) return qp::QpStatus::InvalidInput;

  // The heading frame: the yaw reference carried on from the last plan.
  yaw_plan_ = std::isfinite(in.heading_yaw_rad) ? in.heading_yaw_rad : yaw_rad(in.t_s);
  yaw_rate_ = in.command.z();
  t_plan_ = in.t_s;
  const Eigen::Matrix2d R0 = yawRotation(yaw_plan_);
  const Eigen::Vector3d stance_mid = stance_sum / stance_count;
  const Eigen::Vector2d p0 = R0.transpose() * stance_mid.head<2>();
  const Eigen::Vector2d com = R0.transpose() * in.com_pos_m.head<2>();
  const Eigen::Vector2d com_vel = R0.transpose() * in.com_vel_m_s.head<2>();
  const double tau_r = in.remaining_step_s;
  const Eigen::Matrix2d A_rem = transitionA(tau_r);
  const Eigen::Vector2d B_rem = transitionB(tau_r);
  const Eigen::Vector2d E_rem = transitionE(tau_r);
  const double T = params_.step_duration_s;

  // The ZMP's roll (LipMpcInput::zmp_roll): the current step's along its measured stance
  // feet, the next steps' along the nominal lines of the landing pair (odd steps) and the
  // carrying one (even), turned with the yaw at each step's middle.
  Eigen::Vector2d line0 = Eigen::Vector2d::Zero();
  std::array<int, 2> stance_pair{};
  if (pairFeet(in.stance, stance_pair)) {
    line0 =
        R0.transpose() * (in.foot_pos_m[stance_pair[0]] - in.foot_pos_m[stance_pair[1]]).head<2>();
  }
  const Eigen::Vector2d cmd = in.command.head<2>();
  // The current step's roll ends at the step's end, half a step past its middle ZMP p_0; from
  // the replan on it covers what is left of it (a step longer than T starts its roll later).
  const Eigen::Vector2d roll_nominal0 =
      rollOnLine(line0, yawRotation(yaw_rate_ * 0.5 * tau_r) * cmd, in.zmp_roll);
  const double before_mid_s = std::max(-0.5 * T, 0.5 * T - tau_r);
  roll0_s_ = tau_r;
  for (int a = 0; a < kAxes; ++a) {
    zmp0_start_[a] = p0[a] + roll_nominal0[a] * before_mid_s;
    roll0_[a] = tau_r > 1e-9 ? roll_nominal0[a] * (0.5 * T - before_mid_s) / tau_r : 0.0;
  }
  // The next steps' rolls before any turn (the nominal lines against the command, both in the
  // heading frame of the replan): a roll turns with its line and its command, so each step's is
  // these turned by the yaw it has turned through.
  const Eigen::Vector2d roll_next =
      rollOnLine(pairLine(params_.nominal_foot_offset_m, in.lands_next), cmd, in.zmp_roll);
  const Eigen::Vector2d roll_stay =
      rollOnLine(pairLine(params_.nominal_foot_offset_m, in.stance), cmd, in.zmp_roll);
  const Eigen::Vector2d roll_mean = 0.5 * (roll_next + roll_stay);
  std::array<Eigen::Vector2d, kN> roll{}, target{};
  for (int k = 0; k < kN; ++k) {
    roll[k] =
        yawRotation(yaw_rate_ * (tau_r + (k + 0.5) * T)) * (k % 2 == 0 ? roll_next : roll_stay);
    // The command in the heading frame at the end of step k+1 (it turns with the yaw rate).
    const Eigen::Matrix2d R_end = yawRotation(yaw_rate_ * (tau_r + (k + 1) * T));
    target[k] = R_end * (kappa_ * cmd + (1.0 - kappa_) * roll_mean);
  }

  qp::QpStatus status = qp::QpStatus::Solved;
  step_bound_active_ = false;
  for (int a = 0; a < kAxes; ++a) {
    state_heading_[a] = Eigen::Vector2d{com[a], com_vel[a]};
    zmp_heading_[a][0] = p0[a];
  }
  for (int a = 0; a < kAxes && status == qp::QpStatus::Solved; ++a) {
    // Free response: the state at the end of the current step, then A^(k+1) of it, with each
    // step's roll.
    Eigen::Vector2d free = A_rem * state_heading_[a] + B_rem * zmp0_start_[a] + E_rem * roll0_[a];
    g_.setZero();
    for (int k = 0; k < kN; ++k) {
      free = A_step_ * free + F_step_ * roll[k][a];
      const double residual = free(1) - target[k][a];
      // g = 2 Q G' (h - kappa v) - 2 R D' e p0, accumulated row by row of G.
      for (int j = 0; j <= k; ++j) g_(j) += 2.0 * params_.velocity_weight * G_(k, j) * residual;
    }
    g_(0) -= 2.0 * params_.step_weight * p0[a];
    const double d_max = params_.max_step_m[a];
    d_.head(kN).setConstant(d_max);
    d_.tail(kN).setConstant(d_max);
    d_(0) += p0[a];
    d_(kN) -= p0[a];
    status = solver_.solve(H_, g_, A_eq_, b_eq_, C_, d_);
    if (status != qp::QpStatus::Solved) break;
    for (int k = 0; k < kN; ++k) zmp_heading_[a][k + 1] = solver_.x()(k);
    step_bound_active_ = step_bound_active_ || !solver_.activeSet().empty();
  }
  if (status != qp::QpStatus::Solved) holdPlan();

  // Footholds of the pair that stands in step 1, symmetric about its ZMP, rotated by the yaw at
  // the middle of that step; each kept in its reach disk around the nominal foot position under
  // its hip at that time (the predicted CoM plus the rotated nominal offset).
  const double t_mid = in.remaining_step_s + 0.5 * T;
  const Eigen::Matrix2d R1 = yawRotation(yaw_plan_ + yaw_rate_ * t_mid);
  Eigen::Vector2d zmp1_heading, com_mid_heading;
  const Eigen::Matrix2d A_half = transitionA(0.5 * T);
  const Eigen::Vector2d B_half = transitionB(0.5 * T);
  const Eigen::Vector2d E_half = transitionE(0.5 * T);
  for (int a = 0; a < kAxes; ++a) {
    const Eigen::Vector2d end_of_current =
        A_rem * state_heading_[a] + B_rem * zmp0_start_[a] + E_rem * roll0_[a];
    const Eigen::Vector2d mid = A_half * end_of_current +
                                B_half * (zmp_heading_[a][1] - 0.5 * T * roll[0][a]) +
                                E_half * roll[0][a];
    com_mid_heading[a] = mid(0);
    zmp1_heading[a] = zmp_heading_[a][1];
  }
  const Eigen::Vector2d zmp1 = R0 * zmp1_heading;
  const Eigen::Vector2d com_mid = R0 * com_mid_heading;
  Eigen::Vector2d pair_mean = Eigen::Vector2d::Zero();
  int pair_count = 0;
  for (int i = 0; i < kNumFeet; ++i) {
    if (in.lands_next[i]) {
      pair_mean += params_.nominal_foot_offset_m[i];
      ++pair_count;
    }
  }
  if (pair_count > 0) pair_mean /= pair_count;
  for (int i = 0; i < kNumFeet; ++i) {
    clamped_[i] = false;
    if (!in.lands_next[i]) {
      foothold_[i] = in.foot_pos_m[i];
      nominal_[i] = in.foot_pos_m[i];
      continue;
    }
    const Eigen::Vector2d& offset = params_.nominal_foot_offset_m[i];
    const Eigen::Vector2d nominal = com_mid + R1 * offset;
    Eigen::Vector2d target = zmp1 + R1 * (offset - pair_mean);
    const Eigen::Vector2d from_nominal = target - nominal;
    const double distance = from_nominal.norm();
    if (distance > params_.foot_reach_radius_m) {
      target = nominal + from_nominal * (params_.foot_reach_radius_m / distance);
      clamped_[i] = true;
    }
    // The ground under the stance feet: flat steps keep the current level.
    foothold_[i] = Eigen::Vector3d{target.x(), target.y(), stance_mid.z()};
    nominal_[i] = Eigen::Vector3d{nominal.x(), nominal.y(), stance_mid.z()};
  }
  return status;
}

ComReference LipMpc::comReference(double t_s) const {
  const double tau = std::max(0.0, t_s - t_plan_);
  Eigen::Vector2d pos, vel, acc;
  for (int a = 0; a < kAxes; ++a) {
    double zmp = 0.0;
    const Eigen::Vector2d s = currentStepState(a, tau, &zmp);
    pos[a] = s(0);
    vel[a] = s(1);
    acc[a] = omega_ * omega_ * (s(0) - zmp);
  }
  const Eigen::Matrix2d R0 = yawRotation(yaw_plan_);
  ComReference out;
  out.pos_m.head<2>() = R0 * pos;
  out.pos_m.z() = params_.com_height_m;
  out.vel_m_s.head<2>() = R0 * vel;
  out.acc_m_s2.head<2>() = R0 * acc;
  return out;
}

Eigen::Vector2d LipMpc::zmpAt_m(double t_s) const {
  const double rolling_s = std::min(std::max(0.0, t_s - t_plan_), roll0_s_);
  return yawRotation(yaw_plan_) * Eigen::Vector2d{zmp0_start_[0] + roll0_[0] * rolling_s,
                                                  zmp0_start_[1] + roll0_[1] * rolling_s};
}

Eigen::Vector2d LipMpc::zmp_m(int k) const {
  return yawRotation(yaw_plan_) * Eigen::Vector2d{zmp_heading_[0][k], zmp_heading_[1][k]};
}

}  // namespace quadarm::plan
