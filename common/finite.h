// Finiteness checks that do not trip the floating-point traps of the tests: Eigen's
// allFinite() computes x - x, which raises FE_INVALID on inf; std::isfinite does not.
#pragma once

#include <cmath>

#include <Eigen/Core>

namespace common {

/// True if every entry of M is finite.
template <typename Derived>
bool AllFinite(const Eigen::DenseBase<Derived>& M) {
  for (Eigen::Index j = 0; j < M.cols(); ++j)
    for (Eigen::Index i = 0; i < M.rows(); ++i)
      if (!std::isfinite(M(i, j))) return false;
  return true;
}

}  // namespace common
