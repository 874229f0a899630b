#pragma once
// Step-to-step linear MPC of the trot on the linear inverted pendulum (LIP), per horizontal axis:
//
//   xdd = omega^2 (x - p),  omega = sqrt(g / h),
//   [x; xd](t) = A(t) [x; xd](0) + B(t) p,  A(t) = [[cosh wt, sinh(wt)/w], [w sinh wt, cosh wt]],
//                                           B(t) = [1 - cosh wt; -w sinh wt],
//
// with one ZMP per stance phase of a diagonal pair (the midpoint of the two stance feet). At a
// replan, p_0 is the midpoint of the feet standing now; the decisions are the ZMPs p_1..p_N of the
// next N = 3 steps. The state is predicted to the end of the current step (the remaining time,
// ZMP p_0), then over one full step per decision. Cost, per axis of the heading frame:
//
//   sum_k Q (xd_k - kappa v_k)^2 + R (p_k - p_{k-1})^2,   s.t. |p_k - p_{k-1}| <= d,
//
// xd_k the velocity at the end of step k, v_k the command rotated by the yaw it will have then.
// kappa = (omega T / 2) coth(omega T / 2) is the ratio of the end-of-step speed to the mean speed
// of the periodic LIP walk, so that the CoM's mean speed (what the operator commands) tracks v,
// not its end-of-step peak. In 1/2 z'Hz + g'z form: H = 2 (Q G'G + R D'D), g = 2 Q G'(h - kappa v)
// - 2 R D' e p_0 (the 2 on both, or the optimum tracks twice the command). Solved with
// qp::DenseQpSolver.
//
// The ZMP may roll within each step (LipMpcInput::zmp_roll > 0): along its pair's support line u,
// at r_k = zmp_roll u u' v_k, through p_k at the step's middle. The LIP in e = x - p(t) is the same
// pendulum (p'' = 0), so over t with the ZMP at p_s + r t the state is A(t) s + B(t) p_s + E(t) r,
// E(t) = [t - sinh(wt)/w; 1 - cosh wt]: the decisions keep their G, and the roll adds a known term
// to the free response. Why roll: with a fixed ZMP a step sweeps the CoM v T past it, and the
// half of the step behind it asks the feet to lean back, which a 20 deg down-ramp's cones at mu
// 0.45 allow by only 4.2 deg (h tan 4.2 deg = 3.3 cm; above about 0.26 m/s no step could hold its
// speed). Rolling at the command's projection onto the diagonal leaves (1 - u_x^2) = 26 % of that
// sweep. (The trot leaves it off: with pushes on the slope it fell more; docs/wbc.md.) The
// end-of-step velocity target becomes kappa v + (1 - kappa) r_mean, r_mean the roll averaged over
// the two pairs (the alternating part of the roll is even about each touchdown and adds no
// end-of-step speed). See docs/planning.md.
#include <array>
#include <limits>

#include <Eigen/Core>

#include "quadarm/plan/gait.h"
#include "quadarm/qp/dense_qp.h"
#include "quadarm/qp/qp_status.h"

namespace quadarm::plan {

inline constexpr int kMpcHorizonSteps = 3;  // N

// Nominal stance feet relative to the CoM, base frame (m), FL, FR, HL, HR: under the hips
// (x = +-0.2407) and the thighs' lateral offset (y = +-(0.051 + 0.0868)), as at the stand pose.
inline constexpr double kNominalFootX_m = 0.2407;
inline constexpr double kNominalFootY_m = 0.051 + 0.0868;

struct LipMpcParams {
  double com_height_m = 0.45;  // h: CoM height at the stand pose, with the arm (m)
  double gravity_m_s2 = 9.81;
  double step_duration_s = 0.3;  // T: between the touchdowns of the two pairs (period / 2) (s)
  double velocity_weight = 1.0;  // Q, per (m/s)^2
  double step_weight = 0.1;      // R, per m^2
  // d: largest change of the ZMP from one step to the next, heading frame x and y (m).
  Eigen::Vector2d max_step_m{0.15, 0.10};
  std::array<Eigen::Vector2d, kNumFeet> nominal_foot_offset_m{
      Eigen::Vector2d{kNominalFootX_m, kNominalFootY_m},
      Eigen::Vector2d{kNominalFootX_m, -kNominalFootY_m},
      Eigen::Vector2d{-kNominalFootX_m, kNominalFootY_m},
      Eigen::Vector2d{-kNominalFootX_m, -kNominalFootY_m}};
  // A foothold is kept within this horizontal distance of the foot's nominal position under its
  // hip at the middle of the stance it lands for (m). See docs/planning.md for the margin.
  double foot_reach_radius_m = 0.15;
  // The roll's reach from the step's middle ZMP, at most (m): well inside the half diagonal
  // (0.28 m at the nominal stance), so the centre of pressure stays between the feet.
  double zmp_roll_max_m = 0.1;
};

// The measured state and the command at a replan (a touchdown).
struct LipMpcInput {
  double t_s = 0.0;
  Eigen::Vector3d com_pos_m = Eigen::Vector3d::Zero();    // world
  Eigen::Vector3d com_vel_m_s = Eigen::Vector3d::Zero();  // world
  std::array<Eigen::Vector3d, kNumFeet> foot_pos_m{};     // world, measured
  std::array<bool, kNumFeet> stance{};      // the feet whose midpoint is the current ZMP p_0
  std::array<bool, kNumFeet> lands_next{};  // the feet that stand in step 1: they get footholds
  double remaining_step_s = 0.0;            // until the end of the current step (s)
  // [vx, vy] in the heading frame (m/s), yaw rate (rad/s): control::OperatorCommand::base_velocity.
  Eigen::Vector3d command = Eigen::Vector3d::Zero();
  // The heading (yaw) the plan starts from (rad); NaN: the MPC's own yaw reference, integrated
  // from the commanded yaw rates of its replans. A caller that shapes the yaw rate between
  // replans passes its own reference, so the footholds turn with the body's.
  double heading_yaw_rad = std::numeric_limits<double>::quiet_NaN();
  // The ZMP's roll along each stance pair's line within its step, as a fraction of the command's
  // projection onto that line, in [0, 1] (0: one fixed ZMP per step, the classic step-to-step LIP).
  double zmp_roll = 0.0;
};

// CoM reference for the WBC's momentum task, world frame.
struct ComReference {
  Eigen::Vector3d pos_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_m_s2 = Eigen::Vector3d::Zero();
};

// Fills the contact part of an MPC input from the gait at this tick: the feet that will swing
// before the next touchdown (in swing now, or lifting off before it) land next; the other stance
// feet carry the current ZMP; remaining_step_s is the gait's time to the next touchdown. Returns
// false (input unchanged) when no touchdown is scheduled (standing). Replan with it at each
// touchdown and at the tick the trot starts. Allocates nothing.
bool fillContactsFromGait(const Gait& gait, LipMpcInput& input);

class LipMpc {
 public:
  // Throws std::invalid_argument (field, expected, actual) on a non-finite or non-positive
  // height, gravity, step duration, Q, step bound or reach radius, a negative R or a non-finite
  // offset. Reserves all memory.
  explicit LipMpc(const LipMpcParams& params);

  // Starts from rest: the yaw reference at yaw_rad, the ZMP and the CoM reference at com_pos_m.
  void reset(double t_s, const Eigen::Vector3d& com_pos_m, double yaw_rad);

  // Solves the MPC from the measured state; allocates nothing. Solved: the plan is new.
  // InvalidInput (non-finite input, a negative remaining time, no stance foot): the previous plan
  // is kept. Any other QP status: the plan holds the current ZMP (p_k = p_0, no stepping on).
  qp::QpStatus replan(const LipMpcInput& input);

  // CoM reference at t_s (>= the last replan), the LIP from the measured state with ZMP p_0 in
  // closed form; height constant (com_height_m above z = 0).
  ComReference comReference(double t_s) const;

  // ZMP of step k (0: current, 1..N: planned) at its middle, world x, y (m).
  Eigen::Vector2d zmp_m(int k) const;
  // The ZMP of the current plan at t_s (>= the last replan), rolling with the step: world x, y (m).
  Eigen::Vector2d zmpAt_m(double t_s) const;
  // The same in the heading frame of the last replan (the QP's variables).
  double plannedZmpHeading_m(int axis, int k) const { return zmp_heading_[axis][k]; }
  // Foothold for step 1 of a foot in lands_next (world, m); other feet: their measured position.
  const Eigen::Vector3d& foothold_m(int foot) const { return foothold_[foot]; }
  // The centre of the reach disk that foothold_m was clamped to (world, m).
  const Eigen::Vector3d& nominalFoothold_m(int foot) const { return nominal_[foot]; }
  // Whether the reach disk moved this foothold at the last replan.
  bool footholdClamped(int foot) const { return clamped_[foot]; }
  // Whether some step bound d was active at the last replan: the command asked for longer steps
  // than allowed, and the plan walks slower than commanded.
  bool stepBoundActive() const { return step_bound_active_; }

  // Yaw reference (rad): integrates the commanded yaw rate from the last replan.
  double yaw_rad(double t_s) const { return yaw_plan_ + yaw_rate_ * (t_s - t_plan_); }
  double yawRate_rad_s() const { return yaw_rate_; }
  double headingYaw_rad() const { return yaw_plan_; }  // the heading frame of the last replan
  double replanTime_s() const { return t_plan_; }
  double omega_1_s() const { return omega_; }
  // kappa: end-of-step speed over mean speed of the periodic LIP walk.
  double endOfStepSpeedRatio() const { return kappa_; }
  const LipMpcParams& params() const { return params_; }

  // The LIP's transition over t seconds with a constant ZMP (A(t), B(t) above).
  Eigen::Matrix2d transitionA(double t_s) const;
  Eigen::Vector2d transitionB(double t_s) const;
  // The state's response to a ZMP moving at 1 m/s from 0 over t seconds (E(t) above).
  Eigen::Vector2d transitionE(double t_s) const;

 private:
  void holdPlan();
  // The roll of a step on the support line u (heading frame, any length) at command v (m/s).
  Eigen::Vector2d rollOnLine(const Eigen::Vector2d& u, const Eigen::Vector2d& v,
                             double fraction) const;
  // The current step's state at tau after the replan, and its ZMP then (heading frame, axis a).
  Eigen::Vector2d currentStepState(int axis, double tau_s, double* zmp_m) const;

  LipMpcParams params_;
  double omega_ = 0.0;
  double kappa_ = 1.0;
  Eigen::Matrix2d A_step_ = Eigen::Matrix2d::Identity();
  Eigen::Vector2d B_step_ = Eigen::Vector2d::Zero();
  // A full step's response to its roll, with the decision at its middle: E(T) - B(T) T / 2.
  Eigen::Vector2d F_step_ = Eigen::Vector2d::Zero();

  // QP data, sized at construction: H (N x N) is the same for both axes and every replan.
  qp::DenseQpSolver solver_;
  Eigen::MatrixXd H_, G_, D_, C_, A_eq_;
  Eigen::VectorXd g_, d_, b_eq_;

  // Plan of the last replan, in its heading frame (axis 0: x, 1: y).
  double t_plan_ = 0.0;
  double yaw_plan_ = 0.0;
  double yaw_rate_ = 0.0;
  std::array<Eigen::Vector2d, 2> state_heading_{};  // measured [x, xd] per axis at t_plan
  std::array<std::array<double, kMpcHorizonSteps + 1>, 2> zmp_heading_{};  // at steps' middles
  // The current step's ZMP: from zmp0_start_ at the replan rolling at roll0_ for roll0_s_, then
  // held (a gait that waits for a late foot keeps its centre of pressure where the roll ended).
  std::array<double, 2> zmp0_start_{}, roll0_{};
  double roll0_s_ = 0.0;
  std::array<Eigen::Vector3d, kNumFeet> foothold_{};
  std::array<Eigen::Vector3d, kNumFeet> nominal_{};
  std::array<bool, kNumFeet> clamped_{};
  bool step_bound_active_ = false;
};

}  // namespace quadarm::plan
