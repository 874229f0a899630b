#pragma once
// One vectorised pass to check that a matrix holds no NaN or infinity: x * 0 is 0 for every finite
// x and NaN otherwise, and a sum with a NaN is NaN. (Eigen's allFinite() makes two passes.)
#include <Eigen/Core>

namespace quadarm::qp {

template <typename Derived>
bool isFinite(const Eigen::DenseBase<Derived>& m) {
  return (m.derived().array() * 0.0).sum() == 0.0;
}

}  // namespace quadarm::qp
