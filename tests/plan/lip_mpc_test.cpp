// LipMpc against oracles that do not share its algebra: the LIP integrated numerically (RK4 with
// a small step) instead of the closed form, the cost evaluated by that simulation and minimised by
// finite differences, and closed-loop walks in which the simulated pendulum stands on the
// footholds the MPC chose.
#include "quadarm/plan/lip_mpc.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "alloc_counter.h"
#include "quadarm/plan/swing_trajectory.h"

namespace quadarm::plan {
namespace {

constexpr int kFL = 0, kFR = 1, kHL = 2, kHR = 3;
constexpr double kRk4Step_s = 1e-4;

// One horizontal axis of the LIP, xdd = w^2 (x - p), integrated with RK4 over t_s at constant p.
Eigen::Vector2d integrateLip(Eigen::Vector2d s, double p, double t_s, double omega) {
  const int steps = std::max(1, static_cast<int>(std::ceil(t_s / kRk4Step_s)));
  const double h = t_s / steps;
  auto f = [&](const Eigen::Vector2d& y) {
    return Eigen::Vector2d{y(1), omega * omega * (y(0) - p)};
  };
  for (int i = 0; i < steps; ++i) {
    const Eigen::Vector2d k1 = f(s), k2 = f(s + 0.5 * h * k1), k3 = f(s + 0.5 * h * k2),
                          k4 = f(s + h * k3);
    s += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return s;
}

// The same with the ZMP rolling, p(t) = p_start + rate t; lead_max_m (if given) gets the largest
// |x - p(t)| met along the way.
Eigen::Vector2d integrateLipRolling(Eigen::Vector2d s, double p_start, double rate, double t_s,
                                    double omega, double* lead_max_m = nullptr) {
  const int steps = std::max(1, static_cast<int>(std::ceil(t_s / kRk4Step_s)));
  const double h = t_s / steps;
  auto f = [&](const Eigen::Vector2d& y, double t) {
    return Eigen::Vector2d{y(1), omega * omega * (y(0) - p_start - rate * t)};
  };
  for (int i = 0; i < steps; ++i) {
    const double t = i * h;
    const Eigen::Vector2d k1 = f(s, t), k2 = f(s + 0.5 * h * k1, t + 0.5 * h),
                          k3 = f(s + 0.5 * h * k2, t + 0.5 * h), k4 = f(s + h * k3, t + h);
    s += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    if (lead_max_m != nullptr) {
      *lead_max_m = std::max(*lead_max_m, std::abs(s(0) - p_start - rate * (t + h)));
    }
  }
  return s;
}

Eigen::Matrix2d rot(double yaw) {
  Eigen::Matrix2d R;
  R << std::cos(yaw), -std::sin(yaw), std::sin(yaw), std::cos(yaw);
  return R;
}

double omegaOf(const LipMpcParams& p) {
  return std::sqrt(p.gravity_m_s2 / p.com_height_m);
}

// The robot's state at a touchdown of the FL/HR pair: CoM at `com`, the FL/HR pair standing at
// their nominal places around `zmp`, the FR/HL pair about to swing.
LipMpcInput touchdownInput(const LipMpcParams& p, const Eigen::Vector2d& com,
                           const Eigen::Vector2d& com_vel, const Eigen::Vector2d& zmp,
                           const Eigen::Vector3d& command, double yaw = 0.0) {
  LipMpcInput in;
  in.com_pos_m << com, p.com_height_m;
  in.com_vel_m_s << com_vel, 0.0;
  for (int i = 0; i < kNumFeet; ++i) {
    in.foot_pos_m[i] << zmp + rot(yaw) * p.nominal_foot_offset_m[i], 0.0;
  }
  in.stance = {true, false, false, true};
  in.lands_next = {false, true, true, false};
  in.remaining_step_s = p.step_duration_s;
  in.command = command;
  return in;
}

// The MPC's cost for ZMPs z (heading frame = world, yaw 0, no turning), from the LIP simulated by
// RK4: the end-of-step velocity target is kappa v, with kappa the end-of-step over mean speed of
// the periodic walk (checked on its own in PeriodicWalkHasTheEndOfStepSpeedRatioKappa).
double simulatedCost(const LipMpcParams& p, const Eigen::Vector2d& s0, double p0, double t_rem,
                     const Eigen::Vector3d& z, double v) {
  const double w = omegaOf(p);
  const double half = 0.5 * w * p.step_duration_s;
  const double kappa = half / std::tanh(half);
  Eigen::Vector2d s = integrateLip(s0, p0, t_rem, w);
  double cost = 0.0, previous = p0;
  for (int k = 0; k < kMpcHorizonSteps; ++k) {
    s = integrateLip(s, z(k), p.step_duration_s, w);
    cost += p.velocity_weight * std::pow(s(1) - kappa * v, 2) +
            p.step_weight * std::pow(z(k) - previous, 2);
    previous = z(k);
  }
  return cost;
}

TEST(LipMpc, ClosedFormTransitionMatchesNumericalIntegration) {
  const LipMpc mpc(LipMpcParams{});
  const double w = mpc.omega_1_s();
  EXPECT_NEAR(w, std::sqrt(9.81 / 0.45), 1e-12);
  const Eigen::Vector2d s0{0.03, -0.2};
  for (double t : {0.0, 0.05, 0.3, 0.6}) {
    for (double p : {0.0, 0.1, -0.07}) {
      const Eigen::Vector2d closed = mpc.transitionA(t) * s0 + mpc.transitionB(t) * p;
      EXPECT_LT((closed - integrateLip(s0, p, t, w)).norm(), 1e-10) << "t " << t << " p " << p;
    }
  }
}

TEST(LipMpc, PeriodicWalkHasTheEndOfStepSpeedRatioKappa) {
  // A symmetric step about a ZMP at 0, from -a to +a in T: the end speed is kappa times the mean.
  const LipMpcParams p;
  const LipMpc mpc(p);
  const double a = 0.04, T = p.step_duration_s;
  const double mean = 2.0 * a / T;
  const Eigen::Vector2d end =
      integrateLip(Eigen::Vector2d{-a, mpc.endOfStepSpeedRatio() * mean}, 0.0, T, omegaOf(p));
  EXPECT_NEAR(end(0), a, 1e-9);
  EXPECT_NEAR(end(1), mpc.endOfStepSpeedRatio() * mean, 1e-9);
}

TEST(LipMpc, ComReferenceIntegratesTheLipFromTheMeasuredState) {
  const LipMpcParams p;
  LipMpc mpc(p);
  const double yaw = 0.4;
  mpc.reset(0.0, Eigen::Vector3d::Zero(), yaw);
  LipMpcInput in = touchdownInput(p, {0.02, -0.01}, {0.25, 0.05}, {0.0, 0.0},
                                  Eigen::Vector3d{0.2, 0.0, 0.0}, yaw);
  in.t_s = 1.0;
  ASSERT_EQ(mpc.replan(in), qp::QpStatus::Solved);
  const Eigen::Vector2d p0 = mpc.zmp_m(0);
  EXPECT_LT((p0 - Eigen::Vector2d::Zero()).norm(), 1e-12);  // the stance midpoint
  const double w = omegaOf(p);
  for (double tau : {0.0, 0.1, 0.25}) {
    const ComReference ref = mpc.comReference(in.t_s + tau);
    for (int a = 0; a < 2; ++a) {
      const Eigen::Vector2d s =
          integrateLip(Eigen::Vector2d{in.com_pos_m[a], in.com_vel_m_s[a]}, p0[a], tau, w);
      EXPECT_NEAR(ref.pos_m[a], s(0), 1e-10);
      EXPECT_NEAR(ref.vel_m_s[a], s(1), 1e-10);
      EXPECT_NEAR(ref.acc_m_s2[a], w * w * (s(0) - p0[a]), 1e-9);
    }
    EXPECT_EQ(ref.pos_m.z(), p.com_height_m);
    EXPECT_EQ(ref.vel_m_s.z(), 0.0);
  }
  // Velocity and acceleration are the time derivatives of the reference.
  const double h = 1e-6, t = in.t_s + 0.12;
  const Eigen::Vector3d fd_vel =
      (mpc.comReference(t + h).pos_m - mpc.comReference(t - h).pos_m) / (2 * h);
  const Eigen::Vector3d fd_acc =
      (mpc.comReference(t + h).vel_m_s - mpc.comReference(t - h).vel_m_s) / (2 * h);
  EXPECT_LT((fd_vel - mpc.comReference(t).vel_m_s).norm(), 1e-7);
  EXPECT_LT((fd_acc - mpc.comReference(t).acc_m_s2).norm(), 1e-6);
}

TEST(LipMpc, UnconstrainedOptimumMinimisesTheSimulatedCost) {
  // Small states and command: no step bound is active, so the optimum is the stationary point of
  // the (quadratic) cost. The oracle: the cost evaluated by RK4 simulation, its gradient and
  // Hessian by central differences, and the Newton step from the MPC's answer (exact on a
  // quadratic) must be ~zero.
  const LipMpcParams p;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    LipMpc mpc(p);
    const Eigen::Vector2d com{0.01 * u(rng), 0.01 * u(rng)};
    const Eigen::Vector2d vel{0.1 * u(rng), 0.05 * u(rng)};
    const Eigen::Vector3d cmd{0.15 * u(rng), 0.08 * u(rng), 0.0};
    LipMpcInput in = touchdownInput(p, com, vel, Eigen::Vector2d::Zero(), cmd);
    in.remaining_step_s = 0.1 + 0.2 * std::abs(u(rng));  // replans need not be at touchdown
    ASSERT_EQ(mpc.replan(in), qp::QpStatus::Solved);
    ASSERT_FALSE(mpc.stepBoundActive()) << "trial " << trial;
    for (int a = 0; a < 2; ++a) {
      Eigen::Vector3d z;
      for (int k = 0; k < 3; ++k) z(k) = mpc.plannedZmpHeading_m(a, k + 1);
      const Eigen::Vector2d s0{com[a], vel[a]};
      auto J = [&](const Eigen::Vector3d& x) {
        return simulatedCost(p, s0, 0.0, in.remaining_step_s, x, cmd[a]);
      };
      const double h = 1e-3;  // exact for a quadratic up to round-off
      Eigen::Vector3d grad;
      Eigen::Matrix3d hess;
      for (int i = 0; i < 3; ++i) {
        const Eigen::Vector3d ei = h * Eigen::Vector3d::Unit(i);
        grad(i) = (J(z + ei) - J(z - ei)) / (2 * h);
        for (int j = 0; j < 3; ++j) {
          const Eigen::Vector3d ej = h * Eigen::Vector3d::Unit(j);
          hess(i, j) =
              (J(z + ei + ej) - J(z + ei - ej) - J(z - ei + ej) + J(z - ei - ej)) / (4 * h * h);
        }
      }
      const Eigen::Vector3d newton = hess.ldlt().solve(grad);
      EXPECT_LT(newton.norm(), 1e-7) << "trial " << trial << " axis " << a;
    }
  }
}

TEST(LipMpc, ConstrainedOptimumIsNotImprovedByAnyFeasiblePerturbation) {
  // A command far beyond d / T: the bounds are active. The cost is convex, so the QP's answer is
  // the optimum iff no feasible point nearby is better (brute force over random perturbations
  // projected onto the bounds).
  const LipMpcParams p;
  LipMpc mpc(p);
  const Eigen::Vector3d cmd{1.5, -0.8, 0.0};
  LipMpcInput in = touchdownInput(p, {0.0, 0.0}, {0.3, 0.0}, {0.0, 0.0}, cmd);
  ASSERT_EQ(mpc.replan(in), qp::QpStatus::Solved);
  EXPECT_TRUE(mpc.stepBoundActive());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int a = 0; a < 2; ++a) {
    const double d = p.max_step_m[a];
    Eigen::Vector3d z;
    for (int k = 0; k < 3; ++k) z(k) = mpc.plannedZmpHeading_m(a, k + 1);
    // Feasible: |z_k - z_{k-1}| <= d.
    double previous = 0.0;
    for (int k = 0; k < 3; ++k) {
      EXPECT_LE(std::abs(z(k) - previous), d + 1e-12);
      previous = z(k);
    }
    const Eigen::Vector2d s0{in.com_pos_m[a], in.com_vel_m_s[a]};
    const double best = simulatedCost(p, s0, 0.0, in.remaining_step_s, z, cmd[a]);
    for (int trial = 0; trial < 200; ++trial) {
      Eigen::Vector3d steps;  // perturb the step lengths, keep them within the bound
      double prev = 0.0;
      for (int k = 0; k < 3; ++k) {
        steps(k) = std::clamp(z(k) - prev + 0.02 * u(rng), -d, d);
        prev = z(k);
      }
      Eigen::Vector3d candidate;
      prev = 0.0;
      for (int k = 0; k < 3; ++k) candidate(k) = prev = prev + steps(k);
      EXPECT_GE(simulatedCost(p, s0, 0.0, in.remaining_step_s, candidate, cmd[a]),
                best - 1e-9 * (1.0 + best));
    }
  }
}

// A closed-loop walk: at each touchdown the MPC replans from the simulated state; the swing pair
// then lands on the footholds it chose, whose midpoint is the next step's ZMP; the LIP is
// integrated numerically through the step. Returns the mean velocity of each step.
struct Walk {
  std::vector<Eigen::Vector2d> step_mean_vel;
  std::vector<Eigen::Vector2d> com_at_touchdown;
  double max_foothold_reach_excess_m = 0.0;
  double max_step_bound_excess_m = 0.0;
  double max_lead_x_late_m = 0.0;    // |x - p(t)| along x, over the second half of the walk
  double max_zmp_path_err_m = 0.0;   // zmpAt_m against the rolling ZMP the test derives
  double max_reference_err_m = 0.0;  // comReference against the simulated CoM, mid-step
};

// With roll > 0 the ZMP rolls (LipMpcInput::zmp_roll) as the test derives it on its own: along
// the stance feet's line, at roll (u . v) u, through their midpoint at mid-step.
Walk walk(const LipMpcParams& p, const Eigen::Vector3d& command, int steps, double roll = 0.0) {
  LipMpc mpc(p);
  const double w = omegaOf(p), T = p.step_duration_s;
  mpc.reset(0.0, Eigen::Vector3d::Zero(), 0.0);
  Eigen::Vector2d x{0.0, 0.0}, v{0.0, 0.0};
  std::array<Eigen::Vector3d, kNumFeet> feet;
  for (int i = 0; i < kNumFeet; ++i) feet[i] << p.nominal_foot_offset_m[i], 0.0;
  std::array<bool, kNumFeet> stance{true, false, false, true};
  Walk out;
  double t = 0.0;
  for (int step = 0; step < steps; ++step) {
    LipMpcInput in;
    in.t_s = t;
    in.com_pos_m << x, p.com_height_m;
    in.com_vel_m_s << v, 0.0;
    in.foot_pos_m = feet;
    in.stance = stance;
    for (int i = 0; i < kNumFeet; ++i) in.lands_next[i] = !stance[i];
    in.remaining_step_s = T;
    in.command = command;
    in.zmp_roll = roll;
    EXPECT_EQ(mpc.replan(in), qp::QpStatus::Solved);
    const Eigen::Vector2d p0 = mpc.zmp_m(0);
    Eigen::Vector2d line = Eigen::Vector2d::Zero();
    for (int i = 0; i < kNumFeet; ++i) {
      if (stance[i])
        line = line.isZero() ? feet[i].head<2>() : Eigen::Vector2d(line - feet[i].head<2>());
    }
    const Eigen::Vector2d u = line.normalized();
    const Eigen::Vector2d rate = roll * u.dot(command.head<2>()) * u;
    const Eigen::Vector2d p_start = p0 - 0.5 * T * rate;
    for (double tau : {0.0, 0.1, T}) {
      out.max_zmp_path_err_m =
          std::max(out.max_zmp_path_err_m, (mpc.zmpAt_m(t + tau) - (p_start + rate * tau)).norm());
    }
    for (int i = 0; i < kNumFeet; ++i) {
      if (!in.lands_next[i]) continue;
      const double excess =
          (mpc.foothold_m(i) - mpc.nominalFoothold_m(i)).head<2>().norm() - p.foot_reach_radius_m;
      out.max_foothold_reach_excess_m = std::max(out.max_foothold_reach_excess_m, excess);
    }
    const Eigen::Vector2d step_vec = mpc.zmp_m(1) - p0;
    const Eigen::Vector2d step_heading = rot(-mpc.headingYaw_rad()) * step_vec;
    for (int a = 0; a < 2; ++a) {
      out.max_step_bound_excess_m =
          std::max(out.max_step_bound_excess_m, std::abs(step_heading[a]) - p.max_step_m[a]);
    }
    // Through the step on the current stance pair.
    const Eigen::Vector2d start = x;
    const ComReference mid_ref = mpc.comReference(t + 0.5 * T);
    for (int a = 0; a < 2; ++a) {
      double lead_m = 0.0;
      const Eigen::Vector2d half = integrateLipRolling(Eigen::Vector2d{x[a], v[a]}, p_start[a],
                                                       rate[a], 0.5 * T, w, &lead_m);
      out.max_reference_err_m =
          std::max(out.max_reference_err_m, std::abs(mid_ref.pos_m[a] - half(0)));
      const Eigen::Vector2d s =
          integrateLipRolling(Eigen::Vector2d{x[a], v[a]}, p_start[a], rate[a], T, w, &lead_m);
      if (a == 0 && step >= steps / 2) {
        out.max_lead_x_late_m = std::max(out.max_lead_x_late_m, lead_m);
      }
      x[a] = s(0);
      v[a] = s(1);
    }
    out.step_mean_vel.push_back((x - start) / T);
    t += T;
    // Touchdown: the swing pair lands on its footholds.
    for (int i = 0; i < kNumFeet; ++i) {
      if (in.lands_next[i]) feet[i] = mpc.foothold_m(i);
      stance[i] = in.lands_next[i];
    }
    out.com_at_touchdown.push_back(x);
  }
  return out;
}

TEST(LipMpc, ClosedLoopMeanVelocityConvergesToTheCommandNotTwiceIt) {
  const LipMpcParams p;
  for (const Eigen::Vector3d& cmd :
       {Eigen::Vector3d{0.3, 0.0, 0.0}, Eigen::Vector3d{-0.2, 0.15, 0.0},
        Eigen::Vector3d{0.0, -0.2, 0.0}}) {
    const Walk result = walk(p, cmd, 40);
    // Average over the last 10 steps (a full settle takes a few steps).
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (int k = 30; k < 40; ++k) mean += result.step_mean_vel[k] / 10.0;
    for (int a = 0; a < 2; ++a) {
      EXPECT_NEAR(mean[a], cmd[a], 0.03 * cmd.head<2>().norm()) << "cmd " << cmd.transpose();
    }
    // And every late step, not just their mean, is close (no oscillation).
    for (int k = 30; k < 40; ++k) {
      EXPECT_LT((result.step_mean_vel[k] - cmd.head<2>()).norm(), 0.05 * cmd.head<2>().norm());
    }
    EXPECT_LE(result.max_foothold_reach_excess_m, 1e-12);
  }
}

TEST(LipMpc, ARollingZmpFollowsTheLipAndTheMeanVelocityStillConvergesToTheCommand) {
  const LipMpcParams p;
  for (double roll : {0.5, 1.0}) {
    for (const Eigen::Vector3d& cmd :
         {Eigen::Vector3d{0.3, 0.0, 0.0}, Eigen::Vector3d{-0.2, 0.15, 0.0},
          Eigen::Vector3d{0.0, -0.2, 0.0}}) {
      const Walk result = walk(p, cmd, 40, roll);
      // The plan's ZMP path and CoM reference are the pendulum on the rolling ZMP.
      EXPECT_LT(result.max_zmp_path_err_m, 1e-12) << "roll " << roll;
      EXPECT_LT(result.max_reference_err_m, 1e-9) << "roll " << roll;
      // The end-of-step targets kappa v + (1 - kappa) r_mean: each stride's (two steps') mean
      // speed is the command's. Single steps alternate about it across the roll's line: the
      // diagonals roll opposite ways across the heading, and the CoM sways with them.
      for (int k = 30; k < 40; k += 2) {
        const Eigen::Vector2d stride =
            0.5 * (result.step_mean_vel[k] + result.step_mean_vel[k + 1]);
        EXPECT_LT((stride - cmd.head<2>()).norm(), 0.03 * cmd.head<2>().norm())
            << "roll " << roll << " cmd " << cmd.transpose() << " steps " << k << ", " << k + 1;
      }
      EXPECT_LE(result.max_foothold_reach_excess_m, 1e-12);
    }
  }
}

TEST(LipMpc, AReplanMidStepRollsTheRestOfTheStepAndThenHoldsTheZmp) {
  // A replan 0.1 s before the step's end picks the roll up where a full step's would be, and a
  // step that runs long (a gait waiting for a late foot) keeps the ZMP where its roll ended.
  const LipMpcParams p;
  LipMpc mpc(p);
  LipMpcInput in =
      touchdownInput(p, {0.01, 0.0}, {0.3, 0.0}, {0.0, 0.0}, Eigen::Vector3d{0.3, 0.0, 0.0});
  in.t_s = 2.0;
  in.remaining_step_s = 0.1;
  in.zmp_roll = 1.0;
  ASSERT_EQ(mpc.replan(in), qp::QpStatus::Solved);
  const double T = p.step_duration_s;
  const Eigen::Vector2d u =
      (p.nominal_foot_offset_m[kFL] - p.nominal_foot_offset_m[kHR]).normalized();
  const Eigen::Vector2d rate = u.dot(Eigen::Vector2d{0.3, 0.0}) * u;
  EXPECT_LT((mpc.zmpAt_m(2.0) - rate * (0.5 * T - 0.1)).norm(), 1e-12);
  EXPECT_LT((mpc.zmpAt_m(2.05) - rate * (0.5 * T - 0.05)).norm(), 1e-12);
  EXPECT_LT((mpc.zmpAt_m(2.1) - rate * (0.5 * T)).norm(), 1e-12);
  EXPECT_LT((mpc.zmpAt_m(2.3) - rate * (0.5 * T)).norm(), 1e-12);
  // Past the roll the reference is the pendulum on the held ZMP, continuous through the end.
  const double w = omegaOf(p);
  const ComReference at_end = mpc.comReference(2.1), later = mpc.comReference(2.2);
  const double held = rate.x() * 0.5 * T;
  const Eigen::Vector2d s =
      integrateLip(Eigen::Vector2d{at_end.pos_m.x(), at_end.vel_m_s.x()}, held, 0.1, w);
  EXPECT_NEAR(later.pos_m.x(), s(0), 1e-10);
  EXPECT_NEAR(later.vel_m_s.x(), s(1), 1e-10);
  EXPECT_NEAR(later.acc_m_s2.x(), w * w * (s(0) - held), 1e-9);
}

TEST(LipMpc, ARollingZmpShrinksTheCoMsLeadOverItByTheLinesShare) {
  // Walking forward, a fixed ZMP has the CoM sweep from v T / 2 behind it to v T / 2 ahead; a
  // ZMP rolling at roll u_x^2 v along the diagonal leaves (1 - roll u_x^2) of that sweep.
  const LipMpcParams p;
  const double v = 0.4, T = p.step_duration_s;
  const Eigen::Vector2d diagonal = p.nominal_foot_offset_m[kFL] - p.nominal_foot_offset_m[kHR];
  const double ux2 = std::pow(diagonal.normalized().x(), 2);
  const double fixed_lead_m = walk(p, Eigen::Vector3d{v, 0.0, 0.0}, 40).max_lead_x_late_m;
  EXPECT_NEAR(fixed_lead_m, 0.5 * v * T, 0.1 * 0.5 * v * T);
  for (double roll : {0.5, 1.0}) {
    const double lead_m = walk(p, Eigen::Vector3d{v, 0.0, 0.0}, 40, roll).max_lead_x_late_m;
    EXPECT_NEAR(lead_m, (1.0 - roll * ux2) * fixed_lead_m, 0.1 * fixed_lead_m) << "roll " << roll;
  }
}

TEST(LipMpc, HugeCommandsKeepStepsAndFootholdsInsideTheirBounds) {
  const LipMpcParams p;
  for (const Eigen::Vector3d& cmd :
       {Eigen::Vector3d{20.0, 0.0, 0.0}, Eigen::Vector3d{-15.0, 30.0, 0.0},
        Eigen::Vector3d{10.0, -10.0, 2.0}}) {
    const Walk result = walk(p, cmd, 20);
    EXPECT_LE(result.max_step_bound_excess_m, 1e-9) << cmd.transpose();
    EXPECT_LE(result.max_foothold_reach_excess_m, 1e-12) << cmd.transpose();
  }
  // The reach disk's centre is the nominal foot under the hip at mid-stance: recompute it from an
  // RK4 simulation of the plan (remaining step on p_0, half a step on p_1).
  LipMpc mpc(p);
  const Eigen::Vector3d cmd{20.0, -20.0, 0.0};
  const LipMpcInput in = touchdownInput(p, {0.03, 0.0}, {0.6, -0.4}, {0.0, 0.0}, cmd);
  ASSERT_EQ(mpc.replan(in), qp::QpStatus::Solved);
  EXPECT_TRUE(mpc.stepBoundActive());
  const double w = omegaOf(p);
  for (int i : {kFR, kHL}) {
    Eigen::Vector2d mid;
    for (int a = 0; a < 2; ++a) {
      Eigen::Vector2d s = integrateLip(Eigen::Vector2d{in.com_pos_m[a], in.com_vel_m_s[a]},
                                       mpc.zmp_m(0)[a], in.remaining_step_s, w);
      s = integrateLip(s, mpc.zmp_m(1)[a], 0.5 * p.step_duration_s, w);
      mid[a] = s(0);
    }
    const Eigen::Vector2d nominal = mid + p.nominal_foot_offset_m[i];
    EXPECT_LT((mpc.nominalFoothold_m(i).head<2>() - nominal).norm(), 1e-9);
    EXPECT_LE((mpc.foothold_m(i).head<2>() - nominal).norm(), p.foot_reach_radius_m + 1e-9);
  }
}

TEST(LipMpc, TurningInPlacePutsTheFootholdsOnTheCircle) {
  const LipMpcParams p;
  const double yaw_rate = 0.6;  // rad/s
  LipMpc mpc(p);
  mpc.reset(0.0, Eigen::Vector3d::Zero(), 0.0);
  std::array<bool, kNumFeet> stance{true, false, false, true};
  std::array<Eigen::Vector3d, kNumFeet> feet;
  for (int i = 0; i < kNumFeet; ++i) feet[i] << p.nominal_foot_offset_m[i], 0.0;
  const double radius = p.nominal_foot_offset_m[0].norm();
  const double T = p.step_duration_s;
  for (int step = 0; step < 12; ++step) {
    LipMpcInput in;
    in.t_s = step * T;
    in.com_pos_m << 0.0, 0.0, p.com_height_m;
    in.foot_pos_m = feet;
    in.stance = stance;
    for (int i = 0; i < kNumFeet; ++i) in.lands_next[i] = !stance[i];
    in.remaining_step_s = T;
    in.command << 0.0, 0.0, yaw_rate;
    ASSERT_EQ(mpc.replan(in), qp::QpStatus::Solved);
    EXPECT_NEAR(mpc.yaw_rad(in.t_s), yaw_rate * in.t_s, 1e-12);  // integrates the rate
    EXPECT_LT(mpc.zmp_m(1).norm(), 1e-12);                       // the ZMP stays at the centre
    const double yaw_mid = yaw_rate * (in.t_s + 1.5 * T);        // middle of the step it lands for
    for (int i = 0; i < kNumFeet; ++i) {
      if (!in.lands_next[i]) continue;
      const Eigen::Vector2d f = mpc.foothold_m(i).head<2>();
      EXPECT_NEAR(f.norm(), radius, 1e-9) << "step " << step << " foot " << i;
      const Eigen::Vector2d expected = rot(yaw_mid) * p.nominal_foot_offset_m[i];
      EXPECT_LT((f - expected).norm(), 1e-9) << "step " << step << " foot " << i;
      EXPECT_FALSE(mpc.footholdClamped(i));
      feet[i] = mpc.foothold_m(i);
    }
    for (int i = 0; i < kNumFeet; ++i) stance[i] = in.lands_next[i];
  }
}

TEST(LipMpc, ZeroCommandKeepsTheZmpCentred) {
  const LipMpcParams p;
  LipMpc mpc(p);
  const Eigen::Vector2d centre{0.4, -0.3};
  const LipMpcInput in =
      touchdownInput(p, centre, Eigen::Vector2d::Zero(), centre, Eigen::Vector3d::Zero());
  ASSERT_EQ(mpc.replan(in), qp::QpStatus::Solved);
  for (int k = 0; k <= kMpcHorizonSteps; ++k) {
    EXPECT_LT((mpc.zmp_m(k) - centre).norm(), 1e-12) << "step " << k;
  }
  for (int i : {kFR, kHL}) {
    EXPECT_LT((mpc.foothold_m(i).head<2>() - (centre + p.nominal_foot_offset_m[i])).norm(), 1e-12);
  }
  const ComReference ref = mpc.comReference(in.t_s + 0.2);
  EXPECT_LT((ref.pos_m.head<2>() - centre).norm(), 1e-12);
  EXPECT_LT(ref.vel_m_s.norm() + ref.acc_m_s2.norm(), 1e-12);
  // And the full walk from rest does not drift.
  const Walk result = walk(p, Eigen::Vector3d::Zero(), 10);
  EXPECT_LT(result.com_at_touchdown.back().norm(), 1e-12);
}

TEST(LipMpc, FootholdsAreSymmetricAboutTheZmpOfTheirStep) {
  const LipMpcParams p;
  LipMpc mpc(p);
  const LipMpcInput in =
      touchdownInput(p, {0.0, 0.0}, {0.2, 0.05}, {0.0, 0.0}, Eigen::Vector3d{0.3, 0.1, 0.2});
  ASSERT_EQ(mpc.replan(in), qp::QpStatus::Solved);
  ASSERT_FALSE(mpc.footholdClamped(kFR));
  ASSERT_FALSE(mpc.footholdClamped(kHL));
  const Eigen::Vector2d mid = 0.5 * (mpc.foothold_m(kFR) + mpc.foothold_m(kHL)).head<2>();
  EXPECT_LT((mid - mpc.zmp_m(1)).norm(), 1e-12);
  // The stance feet keep their places.
  EXPECT_EQ(mpc.foothold_m(kFL), in.foot_pos_m[kFL]);
  EXPECT_EQ(mpc.foothold_m(kHR), in.foot_pos_m[kHR]);
}

TEST(LipMpc, RejectsInvalidInputAndKeepsThePlan) {
  const LipMpcParams p;
  LipMpc mpc(p);
  LipMpcInput in =
      touchdownInput(p, {0.0, 0.0}, {0.2, 0.0}, {0.0, 0.0}, Eigen::Vector3d{0.3, 0.0, 0.0});
  ASSERT_EQ(mpc.replan(in), qp::QpStatus::Solved);
  const Eigen::Vector2d planned = mpc.zmp_m(1);
  LipMpcInput bad = in;
  bad.command.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(mpc.replan(bad), qp::QpStatus::InvalidInput);
  bad = in;
  bad.stance.fill(false);
  EXPECT_EQ(mpc.replan(bad), qp::QpStatus::InvalidInput);
  bad = in;
  bad.remaining_step_s = -0.1;
  EXPECT_EQ(mpc.replan(bad), qp::QpStatus::InvalidInput);
  for (double roll : {-0.1, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
    bad = in;
    bad.zmp_roll = roll;
    EXPECT_EQ(mpc.replan(bad), qp::QpStatus::InvalidInput) << "zmp_roll " << roll;
  }
  EXPECT_LT((mpc.zmp_m(1) - planned).norm(), 1e-15);
}

TEST(LipMpc, RejectsInvalidParametersWithTheFieldName) {
  auto message = [](LipMpcParams p) -> std::string {
    try {
      LipMpc mpc(p);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no exception";
  };
  LipMpcParams p;
  p.com_height_m = -0.45;
  EXPECT_NE(message(p).find("LipMpcParams.com_height_m"), std::string::npos) << message(p);
  EXPECT_NE(message(p).find("got -0.45"), std::string::npos) << message(p);
  p = LipMpcParams{};
  p.max_step_m.y() = 0.0;
  EXPECT_NE(message(p).find("LipMpcParams.max_step_m.y"), std::string::npos) << message(p);
  p = LipMpcParams{};
  p.step_weight = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(p).find("LipMpcParams.step_weight"), std::string::npos) << message(p);
  p = LipMpcParams{};
  p.nominal_foot_offset_m[kHL].x() = std::numeric_limits<double>::infinity();
  EXPECT_NE(message(p).find("nominal_foot_offset_m[HL].x"), std::string::npos) << message(p);
}

TEST(LipMpc, ContactsFromTheGaitNameTheCarryingAndTheLandingPairs) {
  GaitParams gp;
  Gait gait(gp);
  LipMpcInput in;
  EXPECT_FALSE(fillContactsFromGait(gait, in));  // standing: no step to plan
  gait.update(true);
  // The trot starts: FL/HR will lift off after the ramp and land at the end of this first step.
  ASSERT_TRUE(fillContactsFromGait(gait, in));
  EXPECT_EQ(in.lands_next, (std::array<bool, kNumFeet>{true, false, false, true}));
  EXPECT_EQ(in.stance, (std::array<bool, kNumFeet>{false, true, true, false}));
  const GaitSchedule& s = gait.schedule();
  EXPECT_NEAR(in.remaining_step_s,
              gp.contact_ramp_ticks * gp.control_period_s + s.swingDuration_s(), 1e-12);
  // At the next touchdown (FL/HR land, FR/HL lift off): the roles swap, a full step remains.
  while (!gait.foot(kFL).touchdown) gait.update(true);
  ASSERT_TRUE(fillContactsFromGait(gait, in));
  EXPECT_EQ(in.lands_next, (std::array<bool, kNumFeet>{false, true, true, false}));
  EXPECT_EQ(in.stance, (std::array<bool, kNumFeet>{true, false, false, true}));
  EXPECT_NEAR(in.remaining_step_s, s.swingDuration_s(), 1e-12);
}

// The three planners together at the control rate, on the LIP simulated tick by tick (RK4):
// the gait's contacts, a replan at the trot's start and at each touchdown, swing feet that follow
// their trajectories and land on the planned footholds, the ZMP at the midpoint of the carrying
// feet. Standing on four feet, the WBC can put the ZMP anywhere in the support polygon: the test
// puts it at the capture point x + xd / omega, which brings the CoM to rest. The caller's stop
// policy (documented in planning.md): keep requesting steps while the command is non-zero or the
// CoM still moves, so that the last steps brake.
TEST(LipMpc, TrotsFromStandingAtTheCommandAndStopsBackToStanding) {
  GaitParams gp;
  LipMpcParams mp;
  mp.step_duration_s = 0.5 * gp.period_s;
  Gait gait(gp);
  LipMpc mpc(mp);
  std::array<SwingTrajectory, kNumFeet> swing{SwingTrajectory{}, SwingTrajectory{},
                                              SwingTrajectory{}, SwingTrajectory{}};
  const double dt = gp.control_period_s, w = omegaOf(mp);
  const Eigen::Vector3d cmd{0.3, 0.1, 0.0};
  constexpr double kStillSpeed_m_s = 0.05;

  Eigen::Vector2d x = Eigen::Vector2d::Zero(), v = Eigen::Vector2d::Zero();
  std::array<Eigen::Vector3d, kNumFeet> feet;
  for (int i = 0; i < kNumFeet; ++i) feet[i] << mp.nominal_foot_offset_m[i], 0.0;
  mpc.reset(0.0, Eigen::Vector3d::Zero(), 0.0);
  double t = 0.0, worst_landing_m = 0.0, worst_reference_m = 0.0;
  Eigen::Vector2d x_at_4s = x;
  int replans = 0, starts = 0;
  const int walk_ticks = static_cast<int>(6.0 / dt), total_ticks = static_cast<int>(9.0 / dt);
  GaitMode previous_mode = gait.mode();
  for (int tick = 0; tick < total_ticks; ++tick) {
    const bool commanded = tick < walk_ticks;
    const Eigen::Vector3d command = commanded ? cmd : Eigen::Vector3d::Zero();
    gait.update(commanded || v.norm() > kStillSpeed_m_s);
    bool touchdown = false;
    for (int i = 0; i < kNumFeet; ++i) {
      if (!gait.foot(i).touchdown) continue;
      touchdown = true;
      feet[i] = swing[i].sample(1.0).pos_m;
      worst_landing_m = std::max(worst_landing_m, (feet[i] - mpc.foothold_m(i)).norm());
    }
    const bool started = previous_mode == GaitMode::Standing && gait.mode() != GaitMode::Standing;
    starts += started ? 1 : 0;
    previous_mode = gait.mode();
    LipMpcInput in;
    const bool stepping = fillContactsFromGait(gait, in);
    if ((touchdown || started) && stepping) {
      in.t_s = t;
      in.com_pos_m << x, mp.com_height_m;
      in.com_vel_m_s << v, 0.0;
      in.foot_pos_m = feet;
      in.command = command;
      ASSERT_EQ(mpc.replan(in), qp::QpStatus::Solved);
      ++replans;
    }
    for (int i = 0; i < kNumFeet; ++i) {
      if (gait.foot(i).liftoff) {
        ASSERT_TRUE(swing[i].start(feet[i], mpc.foothold_m(i), gait.schedule().swingDuration_s()));
      }
      if (!gait.foot(i).stance) feet[i] = swing[i].sample(gait.foot(i).swing_phase).pos_m;
    }
    // The pendulum over this tick.
    Eigen::Vector2d zmp = x + v / w;  // standing: the capture point
    if (stepping) {
      // While stepping, the reference is the simulated pendulum itself.
      worst_reference_m =
          std::max(worst_reference_m, (mpc.comReference(t).pos_m.head<2>() - x).norm());
      zmp.setZero();
      int n = 0;
      for (int i = 0; i < kNumFeet; ++i) {
        if (!in.stance[i]) continue;
        zmp += feet[i].head<2>();
        ++n;
      }
      zmp /= n;
    }
    for (int a = 0; a < 2; ++a) {
      const Eigen::Vector2d s = integrateLip(Eigen::Vector2d{x[a], v[a]}, zmp[a], dt, w);
      x[a] = s(0);
      v[a] = s(1);
    }
    t += dt;
    if (tick == static_cast<int>(4.0 / dt)) x_at_4s = x;
    if (tick == walk_ticks - 1) {
      // Mean velocity over the last 2 s of walking: the command (3 %).
      const Eigen::Vector2d mean = (x - x_at_4s) / 2.0;
      EXPECT_LT((mean - cmd.head<2>()).norm(), 0.03 * cmd.head<2>().norm()) << mean.transpose();
    }
  }
  EXPECT_EQ(starts, 1);  // no stop-and-go
  EXPECT_GT(replans, 20);
  EXPECT_EQ(gait.mode(), GaitMode::Standing);
  EXPECT_LT(v.norm(), 1e-3);
  // At rest over its four feet: the CoM inside the support rectangle, well away from its edges.
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const Eigen::Vector3d& f : feet) centre += 0.25 * f.head<2>();
  EXPECT_LT(std::abs(x.x() - centre.x()), 0.5 * kNominalFootX_m) << x.transpose();
  EXPECT_LT(std::abs(x.y() - centre.y()), 0.5 * kNominalFootY_m) << x.transpose();
  // Swing feet land exactly on the footholds planned before their lift-off.
  EXPECT_LT(worst_landing_m, 1e-12);
  EXPECT_LT(worst_reference_m, 1e-9);
}

TEST(LipMpc, ReplanAndReferencesAllocateNothing) {
  const LipMpcParams p;
  LipMpc mpc(p);
  LipMpcInput in =
      touchdownInput(p, {0.0, 0.0}, {0.2, 0.0}, {0.0, 0.0}, Eigen::Vector3d{0.3, 0.1, 0.3});
  ASSERT_EQ(mpc.replan(in), qp::QpStatus::Solved);
  test::AllocationScope scope;
  double sum = 0.0;
  for (int k = 0; k < 50; ++k) {
    in.t_s += 0.3;
    in.command.x() = 0.05 * k;  // reaches the step bound
    mpc.replan(in);
    sum += mpc.comReference(in.t_s + 0.1).pos_m.x() + mpc.foothold_m(kFR).x();
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace quadarm::plan
