#pragma once
// KKT conditions of min 1/2 x'Hx + g'x s.t. A x = b, C x <= d, as an oracle independent of the
// solver: every residual is relative to the size of the terms it is made of.
#include <Eigen/Core>

#include "random_problems.h"

namespace quadarm::qp::test {

struct KktResiduals {
  double stationarity = 0.0;     // |Hx + g + A'mu + C'lambda|_inf / largest term (floored)
  double primal_eq = 0.0;        // max |A_i x - b_i| / (1 + |b_i| + |A_i| |x|)
  double primal_ineq = 0.0;      // max (C_i x - d_i)_+ / (1 + |d_i| + |C_i| |x|)
  double dual = 0.0;             // max (-lambda_i)_+ / (1 + |lambda|_inf)
  double complementarity = 0.0;  // max |lambda_i (C_i x - d_i)| / ((1 + |lambda|_inf)(1 + ...))
  double worst() const;
};

KktResiduals kktResiduals(const QpProblem& q, const Eigen::VectorXd& x, const Eigen::VectorXd& mu,
                          const Eigen::VectorXd& lambda);

double objective(const QpProblem& q, const Eigen::VectorXd& x);

}  // namespace quadarm::qp::test
