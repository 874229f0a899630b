#include "random_problems.h"

#include <algorithm>
#include <cmath>

#include <Eigen/QR>

namespace quadarm::qp::test {

Eigen::MatrixXd Rng::gaussian(int rows, int cols) {
  Eigen::MatrixXd M(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) M(i, j) = normal();
  return M;
}

namespace {

Eigen::MatrixXd randomHessian(Rng& rng, int n, Hessian kind) {
  switch (kind) {
    case Hessian::Definite: {
      const Eigen::MatrixXd B = rng.gaussian(n, n);
      return B.transpose() * B / n + 0.1 * Eigen::MatrixXd::Identity(n, n);
    }
    case Hessian::Singular: {
      const int rank = rng.integer(0, n - 1);
      const Eigen::MatrixXd B = rng.gaussian(rank, n);
      return B.transpose() * B;
    }
    case Hessian::Zero:
      return Eigen::MatrixXd::Zero(n, n);
    case Hessian::IllConditioned: {
      const Eigen::MatrixXd Q =
          Eigen::HouseholderQR<Eigen::MatrixXd>(rng.gaussian(n, n)).householderQ();
      Eigen::VectorXd eig(n);
      for (int i = 0; i < n; ++i) eig(i) = std::pow(10.0, -6.0 * i / std::max(n - 1, 1));
      Eigen::MatrixXd H = Q * eig.asDiagonal() * Q.transpose();
      return 0.5 * (H + H.transpose());
    }
  }
  return Eigen::MatrixXd::Identity(n, n);
}

// Rows of M become copies or positive combinations of earlier rows.
void degenerateRows(Rng& rng, Eigen::MatrixXd& M, bool duplicates, bool dependent) {
  const int m = static_cast<int>(M.rows());
  for (int i = 2; i < m; ++i) {
    if (duplicates && rng.chance(0.15)) {
      M.row(i) = M.row(rng.integer(0, i - 1));
    } else if (dependent && rng.chance(0.15)) {
      M.row(i) = rng.uniform(0.1, 2.0) * M.row(rng.integer(0, i - 1)) +
                 rng.uniform(0.1, 2.0) * M.row(rng.integer(0, i - 1));
    }
  }
}

}  // namespace

QpProblem randomFeasibleQp(Rng& rng, const QpOptions& opt) {
  const int n = opt.n;
  QpProblem q;
  q.H = randomHessian(rng, n, opt.hessian);
  if (opt.rank_deficient_eq && opt.me > 0) {
    const int rank = rng.integer(0, opt.me - 1);
    q.A = rng.gaussian(opt.me, rank) * rng.gaussian(rank, n);
  } else {
    q.A = rng.gaussian(opt.me, n);
  }
  degenerateRows(rng, q.A, opt.duplicate_rows, opt.dependent_rows);
  q.C = rng.gaussian(opt.mi, n);
  degenerateRows(rng, q.C, opt.duplicate_rows, opt.dependent_rows);

  q.x_ref = rng.gaussianVector(n);
  q.b = q.A * q.x_ref;
  const Eigen::VectorXd v = q.C * q.x_ref;
  q.d.resize(opt.mi);
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(opt.mi);
  for (int i = 0; i < opt.mi; ++i) {
    const bool active = rng.chance(opt.active_fraction);
    q.d(i) = active ? v(i) : v(i) + rng.uniform(0.05, 2.0);
    if (active && !rng.chance(opt.weak_fraction)) lambda(i) = rng.uniform(0.1, 2.0);
  }
  const Eigen::VectorXd mu = rng.gaussianVector(opt.me);
  q.g = -(q.H * q.x_ref + q.A.transpose() * mu + q.C.transpose() * lambda);
  return q;
}

QpProblem randomInfeasibleQp(Rng& rng, int n, int kind, Hessian hessian) {
  QpOptions opt;
  opt.n = n;
  opt.me = rng.integer(0, std::max(0, n / 3));
  opt.mi = rng.integer(1, 2 * n);
  opt.hessian = hessian;
  QpProblem q = randomFeasibleQp(rng, opt);
  const auto addIneq = [&](const Eigen::RowVectorXd& c, double d) {
    q.C.conservativeResize(q.C.rows() + 1, n);
    q.d.conservativeResize(q.d.size() + 1);
    q.C.row(q.C.rows() - 1) = c;
    q.d(q.d.size() - 1) = d;
  };
  const auto addEq = [&](const Eigen::RowVectorXd& a, double b) {
    q.A.conservativeResize(q.A.rows() + 1, n);
    q.b.conservativeResize(q.b.size() + 1);
    q.A.row(q.A.rows() - 1) = a;
    q.b(q.b.size() - 1) = b;
  };
  const Eigen::RowVectorXd c = rng.gaussian(1, n);
  switch (kind) {
    case 0:  // c x <= -1 and c x >= 1
      addIneq(c, -1.0);
      addIneq(-c, -1.0);
      break;
    case 1:  // c x = 1 and 2 c x = 3
      addEq(c, 1.0);
      addEq(2.0 * c, 3.0);
      break;
    case 2:  // c x = 1 and c x <= 0
      addEq(c, 1.0);
      addIneq(c, 0.0);
      break;
    default: {  // sum_i l_i c_i + c_new = 0 with sum_i l_i d_i + d_new = -1 < 0 (Farkas)
      const int k = rng.integer(1, std::min(n, 6));
      Eigen::RowVectorXd sum_c = Eigen::RowVectorXd::Zero(n);
      double sum_d = 0.0;
      for (int i = 0; i < k; ++i) {
        const Eigen::RowVectorXd ci = rng.gaussian(1, n);
        const double di = rng.normal();
        const double li = rng.uniform(0.2, 2.0);
        addIneq(ci, di);
        sum_c += li * ci;
        sum_d += li * di;
      }
      addIneq(-sum_c, -sum_d - 1.0);
    }
  }
  return q;
}

std::vector<Task> randomHierarchy(Rng& rng, const HierarchyOptions& opt) {
  const int n = opt.n;
  const Eigen::VectorXd y0 = rng.gaussianVector(n);
  std::vector<Task> levels(opt.levels);
  for (int p = 0; p < opt.levels; ++p) {
    Task& t = levels[p];
    t.name = "level " + std::to_string(p);
    const int m = rng.integer(p == 0 ? 1 : 0, opt.max_eq);
    const int l = rng.integer(0, opt.max_ineq);
    t.A = rng.gaussian(m, n);
    t.D = rng.gaussian(l, n);
    if (opt.degenerate) {
      degenerateRows(rng, t.A, true, true);
      degenerateRows(rng, t.D, true, true);
      if (m > 0 && rng.chance(0.1)) t.A.row(rng.integer(0, m - 1)).setZero();
      if (l > 0 && rng.chance(0.1)) t.D.row(rng.integer(0, l - 1)).setZero();
    }
    const bool reachable = p == 0 || !rng.chance(opt.infeasible_task);
    t.b = t.A * y0;
    if (!reachable) t.b += 2.0 * rng.gaussianVector(m);
    t.f = t.D * y0;
    for (int i = 0; i < l; ++i) {
      t.f(i) += reachable ? rng.uniform(0.0, 1.0) : rng.uniform(-1.5, 0.5);
      if (t.D.row(i).isZero()) t.f(i) = std::abs(t.f(i));  // a zero row with a bound >= 0
    }
  }
  return levels;
}

std::vector<Task> robotShapedHierarchy(Rng& rng, bool reachable) {
  constexpr int kDofs = 24, kJoints = 18, kForces = 12, kVars = 36;
  constexpr double kMu = 0.5;
  const bool stance[4] = {true, false, false, true};
  const Eigen::MatrixXd B = rng.gaussian(kDofs, kDofs);
  const Eigen::MatrixXd M = 0.1 * B * B.transpose() + 2.0 * Eigen::MatrixXd::Identity(kDofs, kDofs);
  const Eigen::MatrixXd Jc = rng.gaussian(kForces, kDofs);
  const Eigen::VectorXd h = 20.0 * rng.gaussianVector(kDofs);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(kVars);
  y.head(kDofs) = 0.5 * rng.gaussianVector(kDofs);
  y.segment(kDofs, 3) << kMu * 125.0, 10.0, 125.0;  // on a cone edge
  y.segment(kDofs + 9, 3) << -5.0, 8.0, 125.0;

  Task t1;
  t1.name = "dynamics, contacts, limits";
  t1.A.setZero(12, kVars);
  t1.A.block(0, 0, 6, kDofs) = M.topRows(6);
  t1.A.block(0, kDofs, 6, kForces) = -Jc.leftCols(6).transpose();
  t1.A.block(6, 0, 3, kDofs) = Jc.topRows(3);
  t1.A.block(9, 0, 3, kDofs) = Jc.bottomRows(3);
  t1.b = t1.A * y;
  t1.D.setZero(92, kVars);
  t1.f.setZero(92);
  for (int foot = 0; foot < 4; ++foot) {
    Eigen::MatrixXd P(5, 3);
    P << 0, 0, stance[foot] ? -1 : 1, 1, 0, -kMu, -1, 0, -kMu, 0, 1, -kMu, 0, -1, -kMu;
    t1.D.block(5 * foot, kDofs + 3 * foot, 5, 3) = P;
    t1.f(5 * foot) = stance[foot] ? -5.0 : 0.0;
  }
  Eigen::MatrixXd T(kJoints, kVars);
  T << M.bottomRows(kJoints), -Jc.rightCols(kJoints).transpose();
  const Eigen::VectorXd tau = T * y + h.tail(kJoints);
  Eigen::VectorXd tau_max(kJoints), hi(kJoints), lo(kJoints);
  for (int j = 0; j < kJoints; ++j) {
    tau_max(j) = std::abs(tau(j)) + (j < 3 ? 0.0 : rng.uniform(2.0, 20.0));
    hi(j) = y(6 + j) + (j >= 14 && j % 2 == 0 ? 0.0 : rng.uniform(0.3, 2.0));
    lo(j) = y(6 + j) - (j >= 14 && j % 2 == 1 ? 0.0 : rng.uniform(0.3, 2.0));
  }
  t1.D.middleRows(20, kJoints) = T;
  t1.f.segment(20, kJoints) = tau_max - h.tail(kJoints);
  t1.D.middleRows(38, kJoints) = -T;
  t1.f.segment(38, kJoints) = tau_max + h.tail(kJoints);
  t1.D.block(56, 6, kJoints, kJoints).setIdentity();
  t1.f.segment(56, kJoints) = hi;
  t1.D.block(74, 6, kJoints, kJoints) = -Eigen::MatrixXd::Identity(kJoints, kJoints);
  t1.f.segment(74, kJoints) = -lo;

  const auto motion = [&](const std::string& name, const Eigen::MatrixXd& J, double offset) {
    Task t;
    t.name = name;
    t.A.setZero(J.rows(), kVars);
    t.A.leftCols(kDofs) = J;
    t.b = t.A * y + (reachable ? 0.0 : offset) * rng.gaussianVector(static_cast<int>(J.rows()));
    return t;
  };
  Eigen::MatrixXd Jswing(6, kDofs);
  Jswing << Jc.middleRows(3, 3), Jc.middleRows(6, 3);
  Eigen::MatrixXd Jori = Eigen::MatrixXd::Zero(3, kDofs);
  Jori.block(0, 3, 3, 3).setIdentity();
  return {t1, motion("swing feet", Jswing, 5.0), motion("base orientation", Jori, 5.0),
          motion("centroidal momentum", rng.gaussian(6, kDofs), 20.0)};
}

std::vector<LevelShape> shapesOf(const std::vector<Task>& levels) {
  std::vector<LevelShape> shapes;
  for (const Task& t : levels) shapes.push_back(shapeOf(t));
  return shapes;
}

}  // namespace quadarm::qp::test
