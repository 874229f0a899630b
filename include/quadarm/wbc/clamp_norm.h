#pragma once
// Scaling a vector down to a bound on its norm, direction kept: the manipulation stack's
// integral anti-windup and the trot's slope speed limit.
#include <Eigen/Core>

namespace quadarm::wbc {

// v scaled down, direction kept, to a norm of at most max_norm (+infinity: unchanged). Takes
// blocks such as x.head<2>() (Eigen's idiom for writable expressions: the const is cast away).
template <typename Derived>
void clampNorm(double max_norm, const Eigen::MatrixBase<Derived>& v_in) {
  Eigen::MatrixBase<Derived>& v = const_cast<Eigen::MatrixBase<Derived>&>(v_in);
  const double norm = v.norm();
  if (norm > max_norm) v *= max_norm / norm;
}

}  // namespace quadarm::wbc
