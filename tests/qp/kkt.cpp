#include "kkt.h"

#include <algorithm>
#include <cmath>

namespace quadarm::qp::test {

double KktResiduals::worst() const {
  return std::max({stationarity, primal_eq, primal_ineq, dual, complementarity});
}

KktResiduals kktResiduals(const QpProblem& q, const Eigen::VectorXd& x, const Eigen::VectorXd& mu,
                          const Eigen::VectorXd& lambda) {
  KktResiduals r;
  const Eigen::VectorXd hx = q.H * x;
  const Eigen::VectorXd atmu = q.A.transpose() * mu;
  const Eigen::VectorXd ctl = q.C.transpose() * lambda;
  // Relative to the largest term; with a floor at round-off of the data's size, for problems
  // whose terms all vanish (a zero objective: any feasible point, multipliers ~ 0).
  const double x_inf = x.lpNorm<Eigen::Infinity>();
  const auto inf = [](const Eigen::MatrixXd& M) {
    return M.size() > 0 ? M.cwiseAbs().maxCoeff() : 0.0;
  };
  const double floor = 1e-12 * (1.0 + inf(q.g) + (inf(q.H) + inf(q.A) + inf(q.C)) * x_inf);
  const double scale = std::max({floor, hx.lpNorm<Eigen::Infinity>(), q.g.lpNorm<Eigen::Infinity>(),
                                 atmu.lpNorm<Eigen::Infinity>(), ctl.lpNorm<Eigen::Infinity>()});
  r.stationarity = (hx + q.g + atmu + ctl).lpNorm<Eigen::Infinity>() / scale;
  const double xn = x.norm();
  for (int i = 0; i < q.A.rows(); ++i) {
    const double s = 1.0 + std::abs(q.b(i)) + q.A.row(i).norm() * xn;
    r.primal_eq = std::max(r.primal_eq, std::abs(q.A.row(i).dot(x) - q.b(i)) / s);
  }
  const double lmax = 1.0 + (lambda.size() > 0 ? lambda.cwiseAbs().maxCoeff() : 0.0);
  for (int i = 0; i < q.C.rows(); ++i) {
    const double s = 1.0 + std::abs(q.d(i)) + q.C.row(i).norm() * xn;
    const double v = q.C.row(i).dot(x) - q.d(i);
    r.primal_ineq = std::max(r.primal_ineq, std::max(v, 0.0) / s);
    r.dual = std::max(r.dual, std::max(-lambda(i), 0.0) / lmax);
    r.complementarity = std::max(r.complementarity, std::abs(lambda(i) * v) / (lmax * s));
  }
  return r;
}

double objective(const QpProblem& q, const Eigen::VectorXd& x) {
  return 0.5 * x.dot(q.H * x) + q.g.dot(x);
}

}  // namespace quadarm::qp::test
